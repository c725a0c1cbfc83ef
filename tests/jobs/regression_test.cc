// Results do not drift: generation 0 of the smoke run and a two-mode design (learned
// monitors) at the smoke budget give the J and R measured at 2e453e6, to every digit (the
// engine is deterministic for any thread count). A change that moves them on purpose (new
// training, new dynamics) updates these numbers in the same commit and says why.
//
// The numbers are pinned per kernel level (engine/nn/level.h): the loader picks the copy of
// lemca_nn built for the highest x86-64 level the cpu runs, and each level has its own SIMD
// width and fused multiply-adds, so its trainings end elsewhere in the last bits and, after a
// few thousand updates, in J. On one level they are bit-identical on every cpu. The x86-64-v4
// values are those of 2e453e6 (then -march=native on an AVX-512 host); the x86-64-v3 and
// x86-64 values were measured on that host with the higher levels masked
// (GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX512F and =-AVX512F,-AVX2,-FMA; .ci/run runs all three).
#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>
#include <map>
#include <string>
#include <vector>

#include "engine/io/artifacts.h"
#include "engine/nn/level.h"
#include "jobs/synthesis.h"
#include "tests/jobs/run_util.h"

namespace lemca::jobs {
namespace {

using namespace testing;

struct Expected {
  double J_mean, R_per_step;
};

// what one kernel level gives: generation 0's designs, then the detector-inside design.
struct LevelValues {
  std::map<std::string, Expected> gen0;
  double J_mean, J_std, R_per_step;
  std::vector<double> mode_occupancy;
};

LevelValues ValuesOf(const std::string& level) {
  if (level == "x86-64-v4") {
    return {{{"sector3", {302.3125, 0.04349617660045624}},
             {"sector10_sigma0.2", {388.0, 0.0553940087556839}},
             {"gps_0.01", {332.9375, 0.18287712335586548}}},
            401.61,
            14.922395920226746,
            0.0392613057450019,
            {0.29821, 0.70179}};
  }
  if (level == "x86-64-v3") {
    return {{{"sector3", {308.0, 0.04349617660045624}},
             {"sector10_sigma0.2", {385.6875, 0.0553940087556839}},
             {"gps_0.01", {336.1875, 0.18287712335586548}}},
            408.875,
            12.05982483289040275,
            0.0405568862977065,
            {0.33251, 0.66749}};
  }
  REQUIRE(level == "x86-64");
  return {{{"sector3", {306.5625, 0.04349617660045624}},
           {"sector10_sigma0.2", {388.375, 0.0553940087556839}},
           {"gps_0.01", {336.6875, 0.18287712335586548}}},
          361.47,
          16.3526481035947242,
          0.03734966341927649,
          {0.2476, 0.7524}};
}

TEST_CASE("smoke generation 0 and a two-mode smoke design give the recorded J and R",
          "[jobs][regression][slow]") {
  const fs::path run = ScratchDir("regression") / "run";
  const RunResult r = Lemca({"generation", "--run", run.string(), "--gen", "0", "--config",
                             SmokeConfig().string(), "--no-report"},
                            run.parent_path() / "out.txt");
  INFO(r.output);
  REQUIRE(r.rc == 0);
  // the child loaded the same copy of lemca_nn as this process (same cpu, same environment).
  INFO("kernel level " << nn::KernelLevel());
  const LevelValues want_level = ValuesOf(nn::KernelLevel());
  for (const auto& [id, want] : want_level.gen0) {
    INFO(id);
    const io::MetricsSummary m = io::ReadMetrics(run / "gen_000" / "designs" / id / "metrics.h5");
    CHECK(m.J_mean == want.J_mean);
    CHECK(m.R_per_step_mean == want.R_per_step);
  }

  // detector-inside: stage II distils privileged monitors (the task's declaration) on data
  // aggregated under their own switching, evaluation switches with them. (Before the
  // aggregation and the smoke budget's 8 stage-II batches: J 50.5 with privileged monitors.)
  SynthesisOptions so;
  so.kind = CommandLineOptions("point-to-disk", YAML::Load("{budget: smoke}"), "test");
  so.quiet = true;
  const fs::path dir = run.parent_path() / "detector";
  SynthesizeDesign(SourceDir() / "tasks/point-to-disk/examples/detector-inside.yaml", so, dir);
  eval::EvaluationOptions eo;
  eo.episodes = 200;
  const io::MetricsSummary e = EvaluateDesign(dir, eo);
  CHECK(e.J_mean == want_level.J_mean);
  CHECK(e.J_std == want_level.J_std);
  CHECK(e.R_per_step_mean == want_level.R_per_step);
  CHECK(e.mode_occupancy == want_level.mode_occupancy);
  fs::remove_all(run.parent_path());
}

}  // namespace
}  // namespace lemca::jobs
