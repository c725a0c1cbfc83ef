// A run as a careless user treats it (issue 13), end to end on the smoke budget: moved,
// copied, symlinked or run with an identical copy of the tasks folder it reruns nothing;
// damaged outputs are redone; a full disk stops the run unrecorded (exit 2, the file and
// errno named) and a rerun after space is freed finishes it; `lemca stage` exits 2 when the
// stage failed and never summarizes a half-finished generation or one a driver holds.
#include <sys/statvfs.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <thread>

#include "engine/io/artifacts.h"
#include "engine/io/checkpoint.h"
#include "jobs/cli/thread_limit.h"
#include "jobs/scheduler/file_lock.h"
#include "jobs/tree.h"
#include "tests/jobs/run_util.h"
#include "tests/small_fs.h"

namespace lemca::jobs {
namespace {

using namespace lemca::jobs::testing;
using lemca::testing::SmallFs;

// a child process of `parent` (its first one in /proc), or -1.
pid_t ChildOf(pid_t parent) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string stat = Slurp(e.path() / "stat");
    const size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    char state = 0;
    int ppid = 0;
    if (std::sscanf(stat.c_str() + close + 1, " %c %d", &state, &ppid) == 2 && ppid == parent) {
      return static_cast<pid_t>(std::stoi(e.path().filename().string()));
    }
  }
  return -1;
}

// whether `pid` is a process that is not a zombie.
bool Running(pid_t pid) {
  const std::string stat = Slurp(fs::path("/proc") / std::to_string(pid) / "stat");
  const size_t close = stat.rfind(')');
  return close != std::string::npos && stat.size() > close + 2 && stat[close + 2] != 'Z';
}

// the outcome of a job record ("" when there is none).
std::string OutcomeOf(const fs::path& record) {
  if (!fs::exists(record)) return "";
  return nlohmann::json::parse(Slurp(record)).at("outcome").get<std::string>();
}

}  // namespace

TEST_CASE("a run survives being moved, damaged outputs, a full disk and careless stages",
          "[e2e][faults][slow]") {
  REQUIRE(fs::exists(LemcaBinary()));
  SmallFs disk("run", 64 << 10);  // 64 MiB
  const fs::path logs = ScratchDir("reliability");
  int calls = 0;
  const auto lemca = [&](std::vector<std::string> args) {
    return Lemca(args, logs / ("call_" + std::to_string(calls++) + ".log"));
  };
  const auto generation = [&](const fs::path& run) {
    return lemca({"generation", "--run", run.string(), "--gen", "0", "--quiet", "--no-report"});
  };
  const fs::path run = disk / "run";
  const RunResult first = lemca({"generation", "--run", run.string(), "--gen", "0", "--config",
                                 SmokeConfig().string(), "--quiet", "--no-report"});
  INFO(first.output);
  REQUIRE(first.rc == 0);

  // 1. moved, copied, reached through a symlink, or with an identical tasks folder: no job
  // reruns and no file changes.
  const fs::path moved = disk / "moved";
  fs::rename(run, moved);
  const Snapshot at_move = Snap(moved);
  RunResult r = generation(moved);
  INFO(r.output);
  REQUIRE(r.rc == 0);
  CHECK(Snap(moved) == at_move);
  const fs::path copy = disk / "copy";
  fs::copy(moved, copy, fs::copy_options::recursive);
  const Snapshot copied = Snap(copy);
  r = generation(copy);
  REQUIRE(r.rc == 0);
  CHECK(Snap(copy) == copied);
  fs::create_directory_symlink(copy, disk / "link");
  r = generation(disk / "link");
  REQUIRE(r.rc == 0);
  CHECK(Snap(copy) == copied);
  fs::copy(SourceDir() / "tasks", logs / "tasks", fs::copy_options::recursive);
  ::setenv("LEMCA_TASKS_DIR", (logs / "tasks").c_str(), 1);
  r = generation(copy);
  ::unsetenv("LEMCA_TASKS_DIR");
  REQUIRE(r.rc == 0);
  CHECK(Snap(copy) == copied);

  // 4. a truncated metrics.h5 is re-evaluated (not retrained), a truncated checkpoint.h5
  // retrained; both designs stay in the population.
  const RunTree tree(copy);
  const fs::path sector3 = tree.design(0, "sector3");
  const fs::path gps = tree.design(0, "gps_0.01");
  const io::MetricsSummary good = io::ReadMetrics(sector3 / "metrics.h5");
  fs::resize_file(sector3 / "metrics.h5", fs::file_size(sector3 / "metrics.h5") / 2);
  fs::resize_file(gps / "checkpoint.h5", fs::file_size(gps / "checkpoint.h5") / 2);
  r = generation(copy);
  INFO(r.output);
  REQUIRE(r.rc == 0);
  CHECK(io::ReadMetrics(sector3 / "metrics.h5").J_mean == good.J_mean);
  CHECK(Snap(sector3).at("checkpoint.h5") == copied.at("gen_000/designs/sector3/checkpoint.h5"));
  CHECK(io::ReadCheckpoint(gps / "checkpoint.h5").String("/task") == "point-to-disk");
  CHECK(OutcomeOf(RunTree::Record(gps, "evaluate")) == "ok");
  for (const std::string id : {"sector3", "gps_0.01"}) {
    CHECK(Slurp(tree.population(0)).find(id) != std::string::npos);
  }

  // 2. a full disk is a fault, not a verdict: exit 2 naming errno, nothing recorded failed;
  // with space freed, the same command finishes the generation.
  const fs::path sector10 = tree.design(0, "sector10_sigma0.2");
  fs::remove(sector10 / "metrics.h5");
  fs::remove(sector10 / "rollouts.h5");
  struct statvfs st;
  REQUIRE(::statvfs(disk.path().c_str(), &st) == 0);
  disk.Fill("filler", static_cast<size_t>(st.f_bavail) * st.f_frsize - (96 << 10));
  const RunResult full = generation(copy);
  {
    INFO(full.output);
    CHECK(full.rc == 2);
    CHECK_THAT(full.output, Catch::Contains("No space left on device (errno 28)") &&
                                Catch::Contains("rollouts.h5"));
    CHECK(OutcomeOf(RunTree::Record(sector10, "evaluate")) != "failed");
  }
  fs::remove(disk / "filler");
  r = generation(copy);
  INFO(r.output);
  REQUIRE(r.rc == 0);
  CHECK(OutcomeOf(RunTree::Record(sector10, "evaluate")) == "ok");
  CHECK(Slurp(tree.population(0)).find("sector10_sigma0.2") != std::string::npos);

  // 9. a stage that fails exits 2; summarize refuses a held driver lock and a generation
  // whose designs are not all evaluated.
  fs::resize_file(sector3 / "checkpoint.h5", 100);
  r = lemca({"stage", "evaluate", "--run", copy.string(), "--gen", "0", "--design", "sector3",
             "--quiet"});
  CHECK(r.rc == 2);
  CHECK_THAT(r.output, Catch::Contains("gen 0 sector3 evaluate: failed"));
  {
    const FileLock driver(copy / ".lemca" / "driver.lock", "test driver", 0.0);
    r = lemca({"stage", "summarize", "--run", copy.string(), "--gen", "0"});
    CHECK(r.rc == 2);
    CHECK_THAT(r.output, Catch::Contains("is busy"));
  }
  fs::remove(RunTree::Record(sector3, "evaluate"));
  r = lemca({"stage", "summarize", "--run", copy.string(), "--gen", "0"});
  CHECK(r.rc == 2);
  CHECK_THAT(r.output, Catch::Contains("upstream job has not run"));

  // 10. a hand-edited run.yaml is refused like a conflicting --config; --gen -1 is refused.
  const std::string frozen = Slurp(tree.run_yaml());
  const size_t seed_at = frozen.find("12345");
  REQUIRE(seed_at != std::string::npos);
  std::string edited = frozen;
  edited.replace(seed_at, 5, "54321");
  { std::ofstream(tree.run_yaml()) << edited; }
  r = generation(copy);
  CHECK(r.rc == 2);
  CHECK_THAT(r.output, Catch::Contains("edited since the run started"));
  { std::ofstream(tree.run_yaml()) << frozen; }
  r = lemca({"generation", "--run", copy.string(), "--gen", "-1", "--quiet"});
  CHECK(r.rc == 2);
  // a proposal that produced no design is invalid for the reason it gave.
  { std::ofstream(sector3 / "design.yaml") << "# no design was proposed: the replies failed\n"; }
  r = lemca({"stage", "validate", "--run", copy.string(), "--gen", "0", "--design", "sector3"});
  CHECK(r.rc == 2);
  CHECK_THAT(r.output, Catch::Contains("invalid: no design was proposed: the replies failed"));
  CHECK_THAT(Slurp(sector3 / "validation.txt"),
             Catch::Contains("no design was proposed") && !Catch::Contains("empty design file"));

  // 5 (issue 28). a design file that did not validate is never echoed into the report.
  { std::ofstream(sector3 / "design.yaml") << "root:x:0:0:hunter2:/root:/bin/bash\n"; }
  r = lemca({"stage", "validate", "--run", copy.string(), "--gen", "0", "--design", "sector3"});
  CHECK(r.rc == 2);
  r = lemca({"report", copy.string()});
  INFO(r.output);
  CHECK(r.rc == 0);
  const std::string page = Slurp(tree.report_dir() / "index.html");
  CHECK(page.find("hunter2") == std::string::npos);
  CHECK_THAT(page, Catch::Contains("design.yaml is not shown: it has not validated"));
  CHECK_THAT(page, Catch::Contains("sector10_sigma0.2"));

  // 11 (issue 28). `lemca report RUN --out DIR` writes there, also from a read-only run.
  const fs::path elsewhere = logs / "ro_report";
  disk.SetReadOnly(true);
  r = lemca({"report", copy.string(), "--out", elsewhere.string()});
  disk.SetReadOnly(false);
  {
    INFO(r.output);
    CHECK(r.rc == 0);
    CHECK(r.output == (elsewhere / "index.html").string() + "\n");
    CHECK(fs::is_regular_file(elsewhere / "plane.png"));
  }

  // 7 (issue 28). a killed `lemca report` takes its plot script with it (SIGKILL or SIGTERM),
  // and no plot is ever half-written in the report folder: plots are published by rename.
  const fs::path drawn = logs / "killed_report";
  for (const int sig : {SIGKILL, SIGTERM}) {
    INFO("signal " << sig);
    const Child report =
        Spawn({LemcaBinary().string(), "report", copy.string(), "--out", drawn.string()},
              logs / ("killed_report_" + std::to_string(sig) + ".log"));
    pid_t plotter = -1;
    for (int i = 0; i < 2000 && plotter < 0; ++i) {
      plotter = ChildOf(report.pid);
      if (plotter < 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    REQUIRE(plotter > 0);
    ::kill(report.pid, sig);
    Wait(report);
    bool gone = false;
    for (int i = 0; i < 200 && !gone; ++i) {
      gone = !Running(plotter);
      if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    CHECK(gone);
    if (!gone) ::kill(plotter, SIGKILL);
    std::this_thread::sleep_for(std::chrono::seconds(2));  // a plotter left would draw now
    for (const auto& e : fs::directory_iterator(drawn)) CHECK(e.path().extension() != ".png");
  }
  // the next report clears what the killed ones left and draws every plot.
  r = lemca({"report", copy.string(), "--out", drawn.string()});
  CHECK(r.rc == 0);
  CHECK(fs::is_regular_file(drawn / "plane.png"));
  for (const auto& e : fs::directory_iterator(drawn)) {
    CHECK(e.path().filename().string().rfind(".plots.", 0) == std::string::npos);
  }
  fs::remove_all(logs);
}

TEST_CASE("a second lemca sweep on the same --out is refused while the first runs",
          "[e2e][faults][slow]") {
  const fs::path dir = ScratchDir("sweep_lock");
  {
    // the first row of the paper's sweep, one episode.
    std::ifstream in(SourceDir() / "tasks" / "clutter-nav" / "sweeps" / "monolith768.csv");
    std::ofstream out(dir / "one.csv");
    std::string line;
    for (int data = 0; data < 2 && std::getline(in, line);) {
      out << line << "\n";
      data += !line.empty() && line[0] != '#';
    }
  }
  const std::vector<std::string> sweep = {
      "sweep",  (dir / "one.csv").string(), "--out", (dir / "out").string(), "--episodes", "1",
      "--quiet"};
  fs::create_directories(dir / "out" / ".lemca");
  {
    const FileLock first(dir / "out" / ".lemca" / "driver.lock", "test sweep", 0.0);
    const RunResult second = Lemca(sweep, dir / "second.log");
    INFO(second.output);
    CHECK(second.rc == 2);
    CHECK_THAT(second.output, Catch::Contains("is busy"));
    CHECK_FALSE(fs::exists(dir / "out" / "sweep.h5"));
  }
  const RunResult alone = Lemca(sweep, dir / "alone.log");
  INFO(alone.output);
  CHECK(alone.rc == 0);
  CHECK(fs::is_regular_file(dir / "out" / "sweep.h5"));
  fs::remove_all(dir);
}

TEST_CASE("a copied build reads its own tasks, prompts and scripts, and says which",
          "[e2e][faults][slow]") {
  const fs::path dir = ScratchDir("copied_build");
  const fs::path copy = dir / "copy";
  fs::create_directories(copy / "build");
  fs::copy_file(LemcaBinary(), copy / "build" / "lemca");
  for (const char* sub : {"tasks", "prompts", "scripts", "jobs/report/templates"}) {
    fs::create_directories(copy / sub);
    fs::copy(SourceDir() / sub, copy / sub, fs::copy_options::recursive);
  }
  // the copy's smoke budget is broken: a run from the copy must read it, not the original's.
  const fs::path budget = copy / "tasks" / "point-to-disk" / "budgets" / "smoke.yaml";
  std::string text = Slurp(budget);
  text.replace(text.find("envs: 256"), 9, "envs: -4");
  { std::ofstream(budget) << text; }
  const std::vector<std::string> generation = {
      "generation",
      "--run",
      (dir / "run").string(),
      "--gen",
      "0",
      "--config",
      (copy / "tasks" / "point-to-disk" / "runs" / "smoke.yaml").string(),
      "--quiet"};
  const auto run = [&](const fs::path& binary, const std::vector<std::string>& args,
                       const std::string& log) {
    std::vector<std::string> argv = {binary.string()};
    argv.insert(argv.end(), args.begin(), args.end());
    const Child child = Spawn(argv, dir / log);
    RunResult r;
    r.rc = Wait(child);
    r.output = Slurp(child.output);
    return r;
  };
  RunResult r = run(copy / "build" / "lemca", {"--version"}, "version.log");
  CHECK(r.rc == 0);
  CHECK_THAT(r.output, Catch::Contains("lemca files: " + copy.string() + " (beside the binary " +
                                       (copy / "build" / "lemca").string() + ")"));
  r = run(copy / "build" / "lemca", generation, "copy.log");
  CHECK(r.rc == 2);
  CHECK_THAT(r.output, Catch::Contains(budget.string()) && Catch::Contains("envs"));
  CHECK_FALSE(fs::exists(dir / "run" / "gen_000"));
  // a binary alone reads the working tree it runs in, and without one says where it looked.
  fs::copy_file(LemcaBinary(), dir / "lemca");
  const fs::path cwd = fs::current_path();
  fs::current_path(copy);
  r = run(dir / "lemca", {"--version"}, "alone.log");
  fs::current_path(dir);
  const RunResult lost = run(dir / "lemca", generation, "lost.log");
  fs::current_path(cwd);
  CHECK_THAT(r.output, Catch::Contains("lemca files: " + copy.string() + " (the working tree)"));
  CHECK(lost.rc == 2);
  CHECK_THAT(lost.output, Catch::Contains("cannot find lemca's tasks/") &&
                              Catch::Contains("set LEMCA_TASKS_DIR"));
  fs::remove_all(dir);
}

TEST_CASE("LEMCA_THREADS is read strictly and capped", "[reliability]") {
  CHECK(cli::ParseThreadCount("1") == 1);
  CHECK(cli::ParseThreadCount("16") == 16);
  CHECK(cli::ParseThreadCount("1024") == cli::kMaxThreads);
  for (const char* bad : {"7abc", "1e3", "9999999999999", "1025", " 4", "+4", "0x8", "", "-1"}) {
    CHECK_THROWS_WITH(
        cli::ParseThreadCount(bad),
        "LEMCA_THREADS must be a whole number in [1, 1024], got '" + std::string(bad) + "'");
  }
}

TEST_CASE("lemca commands refuse a LEMCA_THREADS that is not a positive integer",
          "[e2e][faults][slow]") {
  const fs::path dir = ScratchDir("bad_threads");
  const std::string sweep =
      (SourceDir() / "tasks" / "clutter-nav" / "sweeps" / "monolith768.csv").string();
  for (const char* bad : {"0", "-3", "two", "7abc", "1e3", "9999999999999"}) {
    ::setenv("LEMCA_THREADS", bad, 1);
    const RunResult stage =
        Lemca({"stage", "select", "--run", (dir / "run").string(), "--gen", "0"}, dir / "s.log");
    const RunResult rows =
        Lemca({"sweep", sweep, "--out", (dir / "sweep").string(), "--row", "0", "--quiet"},
              dir / "w.log");
    // a command run by hand keeps to it too, before it trains anything.
    const RunResult oracle =
        Lemca({"oracle", "point-to-disk", "--budget", "smoke", "--out", (dir / "oracle").string()},
              dir / "o.log");
    ::unsetenv("LEMCA_THREADS");
    const std::string message =
        std::string("LEMCA_THREADS must be a whole number in [1, 1024], got '") + bad + "'";
    CHECK(stage.rc != 0);
    CHECK_THAT(stage.output, Catch::Contains(message));
    CHECK(rows.rc != 0);
    CHECK_THAT(rows.output, Catch::Contains(message));
    CHECK(!fs::exists(dir / "sweep" / "rows"));
    CHECK(oracle.rc != 0);
    CHECK_THAT(oracle.output, Catch::Contains(message));
    CHECK(!fs::exists(dir / "oracle" / "checkpoint.h5"));
  }
  fs::remove_all(dir);
}

}  // namespace lemca::jobs
