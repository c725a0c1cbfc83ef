// Results do not drift: generation 0 of the smoke run and a two-mode design (learned
// monitors) at the smoke budget give the J and R measured at 2e453e6, to every digit (the
// engine is deterministic for any thread count). A change that moves them on purpose (new
// training, new dynamics) updates these numbers in the same commit and says why.
#include <catch2/catch.hpp>
#include <map>
#include <string>

#include "engine/io/artifacts.h"
#include "jobs/synthesis.h"
#include "tests/jobs/run_util.h"

namespace lemca::jobs {
namespace {

using namespace testing;

struct Expected {
  double J_mean, R_per_step;
};

TEST_CASE("smoke generation 0 and a two-mode smoke design give the recorded J and R",
          "[jobs][regression]") {
  const fs::path run = ScratchDir("regression") / "run";
  const RunResult r = Lemca({"generation", "--run", run.string(), "--gen", "0", "--config",
                             SmokeConfig().string(), "--no-report"},
                            run.parent_path() / "out.txt");
  INFO(r.output);
  REQUIRE(r.rc == 0);
  const std::map<std::string, Expected> gen0 = {
      {"sector3", {302.3125, 0.04349617660045624}},
      {"sector10_sigma0.2", {388.0, 0.0553940087556839}},
      {"gps_0.01", {332.9375, 0.18287712335586548}},
  };
  for (const auto& [id, want] : gen0) {
    INFO(id);
    const io::MetricsSummary m = io::ReadMetrics(run / "gen_000" / "designs" / id / "metrics.h5");
    CHECK(m.J_mean == want.J_mean);
    CHECK(m.R_per_step_mean == want.R_per_step);
  }

  // detector-inside: stage II distils privileged monitors (the task's declaration) on data
  // aggregated under their own switching, evaluation switches with them. (Before the
  // aggregation and the smoke budget's 8 stage-II batches: J 50.5 with privileged monitors.)
  SynthesisOptions so;
  so.budget = "smoke";
  so.quiet = true;
  const fs::path dir = run.parent_path() / "detector";
  SynthesizeDesign(SourceDir() / "tasks/point-to-disk/examples/detector-inside.yaml", so, dir);
  eval::EvaluationOptions eo;
  eo.episodes = 200;
  const eval::EvaluationResult e = EvaluateDesign(dir, eo);
  CHECK(e.J_mean == 401.61);
  CHECK(e.J_std == 14.922395920226746);
  CHECK(e.R_per_step == 0.0392613057450019);
  CHECK(e.mode_occupancy == std::vector<double>{0.29821, 0.70179});
  fs::remove_all(run.parent_path());
}

}  // namespace
}  // namespace lemca::jobs
