// End to end with real processes on the three RF-DMC tasks (smoke budget, offline designer):
// `lemca generation --gen 1` trains the MuJoCo seeds and an offspring through MSC-PPO, writes
// every artifact of SPEC §7 and the report, as `make generation G=1` does at `cpu`.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "engine/io/artifacts.h"
#include "jobs/tree.h"
#include "tests/jobs/run_util.h"

namespace lemca::jobs {
namespace {

using namespace lemca::jobs::testing;

// the task's own run config at the smoke budget: two narrow seeds, one offspring.
fs::path SmokeRfDmcConfig(const fs::path& dir, const std::string& task, int target) {
  const fs::path path = dir / (task + ".yaml");
  std::ofstream(path) << "task: " << task << "\n"
                      << "cost_structure: RayScan\n"
                      << "target: " << target << "\n"
                      << "designer: offline\n"
                      << "variant: ga+log\n"
                      << "budget: smoke\n"
                      << "generations: 1\n"
                      << "seed: 3\n"
                      << "ga: {population: 20, offspring: 1, tournament: 5, inspirations: 3,\n"
                      << "     explore: 0.2, validation_retries: 1}\n"
                      << "evaluation: {episodes: 4, seed: 12345}\n"
                      << "seeds: [seeds/C_h4_n4.yaml, seeds/F_h4_n3.yaml]\n"
                      << "executor: {kind: local, max_parallel: 0}\n";
  return path;
}

}  // namespace

TEST_CASE("lemca generation --gen 1 runs end to end on each RF-DMC task", "[e2e][rf-dmc][slow]") {
  REQUIRE(fs::exists(LemcaBinary()));
  const fs::path dir = ScratchDir("rf_dmc_generation");
  const std::vector<std::pair<std::string, int>> tasks = {
      {"cartpole-swingup", 650}, {"cup-catch", 700}, {"finger-spin", 750}};
  for (const auto& [task, target] : tasks) {
    INFO(task);
    const fs::path run = dir / task;
    const RunResult r = Lemca({"generation", "--run", run.string(), "--gen", "1", "--config",
                               SmokeRfDmcConfig(dir, task, target).string(), "--quiet"},
                              dir / (task + ".log"));
    INFO(r.output);
    REQUIRE(r.rc == 0);
    WARN(task << ": smoke generation 0+1 wall time " << r.wall_s << " s");

    // generation 0 holds both seeds, trained, evaluated and costed by RayScan.
    const RunTree tree(run);
    for (const std::string id : {"C_h4_n4", "F_h4_n3"}) {
      INFO(id);
      const fs::path d = tree.design(0, id);
      for (const char* f :
           {"design.yaml", "checkpoint.h5", "train.h5", "rollouts.h5", "metrics.h5"})
        CHECK(fs::is_regular_file(d / f));
      const io::MetricsSummary m = io::ReadMetrics(d / "metrics.h5");
      CHECK(m.task == task);
      CHECK(m.cost_structure == "RayScan");
      CHECK(m.episodes == 4);
      CHECK(std::isfinite(m.J_mean));
      // the paper's RayScan price of each seed (as measured at cpu on cartpole: 34.48, 6.0).
      CHECK(m.R_per_step_mean == Approx(id == "C_h4_n4" ? 34.48 : 6.0).epsilon(1e-4));
    }

    // generation 1 bred one offspring from them and trained it; the report was written.
    CHECK(fs::is_regular_file(tree.population(1)));
    int offspring = 0;
    for (const auto& e : fs::directory_iterator(tree.designs(1)))
      offspring += fs::is_regular_file(e.path() / "metrics.h5");
    CHECK(offspring == 1);
    CHECK(fs::is_regular_file(tree.report_dir() / "index.html"));
  }
}

}  // namespace lemca::jobs
