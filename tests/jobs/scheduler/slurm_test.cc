// The Slurm executor against a real single-node Slurm that the test starts and stops itself
// (scripts/slurm_local.sh, state under a scratch folder): the smoke run gives the same
// metrics as the local executor, and `lemca sweep --executor slurm` (one array task per row
// not done) gives the local sweep's table. Run it alone with `ctest -R slurm` or
// `build/tests/test_jobs "[slurm]"`. Needs root and slurm-wlm + munge (scripts/install-deps.sh):
// without them it fails.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>

#include "engine/core/atomic_file.h"
#include "engine/io/artifacts.h"
#include "jobs/tree.h"
#include "tests/jobs/run_util.h"

namespace lemca::jobs {
namespace {

using namespace lemca::jobs::testing;

struct LocalSlurm {
  explicit LocalSlurm(const fs::path& base) : base_(base) {
    ::setenv("SLURM_BASE", base.c_str(), 1);
    ::setenv("SLURM_CONF", (base / "etc" / "slurm.conf").c_str(), 1);
    ::setenv("SLURM_FRESH", "1", 1);
    script_ = (SourceDir() / "scripts" / "slurm_local.sh").string();
    up_ = std::system(("bash " + script_ + " up > " +
                       (base.parent_path() / "slurm_up.log").string() + " 2>&1")
                          .c_str()) == 0;
  }
  ~LocalSlurm() {
    std::system(("bash " + script_ + " down > " +
                 (base_.parent_path() / "slurm_down.log").string() + " 2>&1")
                    .c_str());
  }
  bool up_ = false;
  fs::path base_;
  std::string script_;
};

// `lemca sweep --executor slurm` against the running local slurm: one array task per row not
// done, the local executor's table, a lost row is the only task of the next array.
void CheckSweepOnSlurm(const fs::path& dir) {
  // three cheap monolith rows (few samples, one iteration), three episodes each.
  WriteFileAtomic(dir / "s.csv",
                  "R0,max_range,fov,n_samples,n_iters,horizon,period\n"
                  "2,10,1.0471975511965976,256,1,2,10\n"
                  "8,10,6.283185307179586,256,1,2,8\n"
                  "10,15,6.283185307179586,256,1,2,10\n");
  auto sweep = [&](const fs::path& out, const char* executor) {
    return std::vector<std::string>{"sweep",      (dir / "s.csv").string(),
                                    "--out",      out.string(),
                                    "--episodes", "3",
                                    "--executor", executor,
                                    "--quiet"};
  };
  const RunResult on_slurm = Lemca(sweep(dir / "slurm_out", "slurm"), dir / "slurm_out.log");
  INFO(on_slurm.output);
  REQUIRE(on_slurm.rc == 0);
  const fs::path logs = dir / "slurm_out" / "logs" / "slurm";
  const std::string tasks = Slurp(logs / "sweep.tasks");
  CHECK(std::count(tasks.begin(), tasks.end(), '\n') == 3);
  CHECK(tasks.find("'sweep' '" + (dir / "s.csv").string() + "' '--out'") != std::string::npos);
  CHECK(tasks.find("'--row' '2'") != std::string::npos);
  const RunResult local = Lemca(sweep(dir / "local_out", "local"), dir / "local_out.log");
  INFO(local.output);
  REQUIRE(local.rc == 0);

  // the same table whichever executor ran the rows.
  const auto a = io::ReadArchive(dir / "slurm_out" / "sweep.h5");
  const auto b = io::ReadArchive(dir / "local_out" / "sweep.h5");
  REQUIRE(a.size() == 3);
  REQUIRE(b.size() == 3);
  for (size_t i = 0; i < a.size(); ++i) {
    INFO(a[i].design_id);
    CHECK(a[i].design_id == b[i].design_id);
    CHECK(a[i].R_per_step == b[i].R_per_step);
    CHECK(a[i].extra.at("success_rate") == b[i].extra.at("success_rate"));
    CHECK(a[i].extra.at("inv_cpt90") == b[i].extra.at("inv_cpt90"));
  }
  CHECK(Slurp(dir / "slurm_out" / "frontier.yaml") == Slurp(dir / "local_out" / "frontier.yaml"));

  // a lost row is the only task of the next array; the others are kept as they are.
  const std::string row0 = Slurp(dir / "slurm_out" / "rows" / "row_0.yaml");
  fs::remove(dir / "slurm_out" / "rows" / "row_1.yaml");
  const RunResult resumed = Lemca(sweep(dir / "slurm_out", "slurm"), dir / "resumed.log");
  INFO(resumed.output);
  REQUIRE(resumed.rc == 0);
  const std::string again = Slurp(logs / "sweep.tasks");
  CHECK(std::count(again.begin(), again.end(), '\n') == 1);
  CHECK(again.find("'--row' '1'\n") != std::string::npos);
  CHECK(Slurp(dir / "slurm_out" / "rows" / "row_0.yaml") == row0);
  CHECK(io::ReadArchive(dir / "slurm_out" / "sweep.h5")[1].extra.at("inv_cpt90") ==
        b[1].extra.at("inv_cpt90"));
  fs::remove_all(dir / "slurm_out");
  fs::remove_all(dir / "local_out");
}

}  // namespace

TEST_CASE("slurm executor: job arrays with afterok give the local results, also for bo and a sweep",
          "[slurm][e2e][slow]") {
  // CI runs as root with every package installed: a missing one fails, naming it.
  if (::geteuid() != 0) FAIL("the slurm test starts slurmctld and munged and must run as root");
  if (!fs::exists("/usr/sbin/slurmctld")) FAIL("no /usr/sbin/slurmctld: install slurm-wlm");
  if (!fs::exists("/usr/sbin/munged")) FAIL("no /usr/sbin/munged: install munge");
  REQUIRE(fs::exists(LemcaBinary()));
  const fs::path dir = ScratchDir("slurm");
  const auto start = std::chrono::steady_clock::now();
  LocalSlurm slurm(dir / "slurm");
  INFO(Slurp(dir / "slurm_up.log"));
  REQUIRE(slurm.up_);
  const double up_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  auto args = [&](const fs::path& run, const char* executor) {
    return std::vector<std::string>{"generation", "--run",    run.string(),           "--gen",
                                    "1",          "--config", SmokeConfig().string(), "--executor",
                                    executor,     "--quiet",  "--no-report"};
  };
  // a failed array task is reported with its log, the chain behind it is not run, and the
  // next call resumes: cancel a running training task of generation 0.
  {
    auto gen0 = args(dir / "slurm_run", "slurm");
    gen0[4] = "0";
    std::vector<std::string> argv = {LemcaBinary().string()};
    argv.insert(argv.end(), gen0.begin(), gen0.end());
    const Child driver = Spawn(argv, dir / "cancelled.log");
    bool cancelled = false;
    for (int i = 0; i < 600 && !cancelled; ++i) {
      FILE* q = ::popen("squeue -h -r -t R -n lemca-gen_000-synthesize -o %i 2>/dev/null", "r");
      char id[64] = {0};
      if (q && std::fgets(id, sizeof(id), q)) {
        std::string task(id);
        task.erase(task.find_last_not_of(" \n") + 1);
        cancelled = std::system(("scancel " + task).c_str()) == 0;
      }
      if (q) ::pclose(q);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    REQUIRE(cancelled);
    const int rc = Wait(driver);
    const std::string out = Slurp(driver.output);
    INFO(out);
    CHECK(rc == 2);
    CHECK(out.find("synthesize: slurm task ") != std::string::npos);
    CHECK(out.find(" ended CANCELLED (exit code") != std::string::npos);
    CHECK(out.find("log: " + (RunTree(dir / "slurm_run").logs(0) / "slurm").string()) !=
          std::string::npos);
    CHECK(out.find("not run by slurm (an earlier job of the chain failed)") != std::string::npos);
  }

  const RunResult on_slurm = Lemca(args(dir / "slurm_run", "slurm"), dir / "slurm_run.log");
  INFO(on_slurm.output);
  REQUIRE(on_slurm.rc == 0);
  const RunResult local = Lemca(args(dir / "local_run", "local"), dir / "local_run.log");
  INFO(local.output);
  REQUIRE(local.rc == 0);
  WARN("slurm bring-up " << up_s << " s; smoke G=1 on slurm " << on_slurm.wall_s << " s, local "
                         << local.wall_s << " s");

  // the same designs with the same numbers, whichever executor ran them.
  const auto a = io::ReadArchive(RunTree(dir / "slurm_run").archive());
  const auto b = io::ReadArchive(RunTree(dir / "local_run").archive());
  REQUIRE(a.size() == 5);
  REQUIRE(b.size() == a.size());
  for (size_t i = 0; i < a.size(); ++i) {
    INFO(a[i].design_id);
    CHECK(a[i].design_id == b[i].design_id);
    CHECK(a[i].parent_id == b[i].parent_id);
    CHECK(a[i].J_mean == b[i].J_mean);
    CHECK(a[i].R_per_step == b[i].R_per_step);
    CHECK(a[i].status == b[i].status);
  }
  // each array task logged under the run; the task file maps index -> design.
  const fs::path logs = RunTree(dir / "slurm_run").logs(0) / "slurm";
  CHECK(fs::exists(logs / "synthesize.tasks"));
  CHECK(Slurp(logs / "synthesize.tasks").find("'stage' 'synthesize' '--run'") != std::string::npos);
  int task_logs = 0;
  for (const auto& e : fs::directory_iterator(logs)) {
    task_logs += e.path().filename().string().rfind("synthesize_", 0) == 0;
  }
  CHECK(task_logs >= 3);  // the cancelled submission's tasks, then the resumed ones
  fs::remove_all(dir / "slurm_run");
  fs::remove_all(dir / "local_run");

  // BO-MSC goes through the same executors: one round of two candidates on slurm gives the
  // local numbers.
  auto bo = [&](const fs::path& run, const char* executor) {
    return std::vector<std::string>{"bo",
                                    "--template",
                                    "T1",
                                    "--target",
                                    "300",
                                    "--rounds",
                                    "1",
                                    "--per-round",
                                    "2",
                                    "--budget",
                                    "smoke",
                                    "--config",
                                    SmokeConfig().string(),
                                    "--executor",
                                    executor,
                                    "--out",
                                    run.string(),
                                    "--quiet"};
  };
  const RunResult bo_slurm = Lemca(bo(dir / "bo_slurm", "slurm"), dir / "bo_slurm.log");
  INFO(bo_slurm.output);
  REQUIRE(bo_slurm.rc == 0);
  const RunResult bo_local = Lemca(bo(dir / "bo_local", "local"), dir / "bo_local.log");
  INFO(bo_local.output);
  REQUIRE(bo_local.rc == 0);
  CHECK(fs::exists(RunTree(dir / "bo_slurm").logs(0) / "slurm" / "synthesize.tasks"));
  for (const char* id : {"r000_c0", "r000_c1"}) {
    const auto on_slurm = io::ReadMetrics(RunTree(dir / "bo_slurm").design(0, id) / "metrics.h5");
    const auto on_local = io::ReadMetrics(RunTree(dir / "bo_local").design(0, id) / "metrics.h5");
    CHECK(on_slurm.J_mean == on_local.J_mean);
    CHECK(on_slurm.R_per_step_mean == on_local.R_per_step_mean);
  }
  fs::remove_all(dir / "bo_slurm");
  fs::remove_all(dir / "bo_local");

  // the sweep goes through the same executor (one slurm per test binary: ports are fixed).
  CheckSweepOnSlurm(dir);
}

}  // namespace lemca::jobs
