// End-to-end synthesis through the registry (jobs/synthesis.h) at the smoke budget: MSC-PPO on
// a two-mode point-to-disk design and its evaluation, determinism across thread counts, bad
// input, and a learning signal.
#include "jobs/synthesis.h"

#include <tbb/global_control.h>
#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/io/artifacts.h"
#include "engine/rl/msc_checkpoint.h"

namespace fs = std::filesystem;
using Catch::Matchers::WithinAbs;

namespace {

// sector radar far out, gps near the disk.
constexpr const char* kTwoMode = R"(task: point-to-disk
name: radar-then-gps
rationale: |
  Coarse sectors far out, precise GPS near the disk.
modes:
  approach:
    sensors:
      - {type: SectorRadar, sectors: 8, bands: [0.1]}
  near:
    sensors:
      - {type: GPS, sigma_xy: 0.01}
transitions:
  - {from: approach, to: near, when: "r < 0.1"}
  - {from: near, to: approach, when: "r >= 0.15"}
initial:
  - {mode: near, when: "r < 0.1"}
  - {mode: approach}
)";

constexpr const char* kGps = R"(task: point-to-disk
name: gps
modes:
  gps:
    sensors:
      - {type: GPS, sigma_xy: 1.0e-6}
)";

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("lemca_synthesis_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

fs::path WriteDesign(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  lemca::WriteFileAtomic(p, text);
  return p;
}

// the msc-ppo settings of a run.yaml block (point-to-disk).
std::shared_ptr<const lemca::SynthesizerOptions> Msc(const std::string& block) {
  return lemca::jobs::CommandLineOptions("point-to-disk", YAML::Load(block), "test");
}

lemca::SynthesisOptions Smoke() {
  lemca::SynthesisOptions o;
  o.kind = Msc("{budget: smoke}");
  o.quiet = true;
  return o;
}

std::string ErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const lemca::Error& e) {
    return e.what();
  }
  return "";
}

// the two-mode design synthesized once at the smoke budget, shared by the tests below.
const fs::path& TwoModeRun() {
  static const fs::path out = [] {
    const fs::path dir = TempDir("two_mode");
    const fs::path design = WriteDesign(dir, "design_in.yaml", kTwoMode);
    lemca::jobs::SynthesizeDesign(design, Smoke(), dir / "run");
    return dir / "run";
  }();
  return out;
}

}  // namespace

TEST_CASE("smoke synthesis writes design, checkpoint and train log", "[rl][synthesize][slow]") {
  const fs::path run = TwoModeRun();
  REQUIRE(fs::exists(run / "design.yaml"));

  const lemca::io::Checkpoint c = lemca::io::ReadCheckpoint(run / "checkpoint.h5");
  CHECK(c.String("/task") == "point-to-disk");
  CHECK(c.Integer("/stage") == 3);
  CHECK(c.Integer("/num_modes") == 2);
  CHECK(c.String("/budget") == "smoke");
  CHECK(lemca::rl::DesignFingerprintOf(c).size() == 16);
  CHECK(c.Buffer("/modes/approach/actor/params").size() > 0);
  CHECK(c.Buffer("/modes/near/monitor/params").size() > 0);
  CHECK(c.Buffer("/critic/params").size() > 0);
  CHECK(c.DoubleBuffer("/per_seed/J_mean").size() == 1);

  // every stage logged; monitor accuracy is a fraction.
  const lemca::io::TrainLog log = lemca::io::ReadTrainLog(run / "train.h5");
  CHECK(log.mode_names == std::vector<std::string>{"approach", "near"});
  int rows[4] = {0, 0, 0, 0};
  for (const auto& r : log.rows) {
    REQUIRE(r.stage >= 1);
    REQUIRE(r.stage <= 3);
    ++rows[r.stage];
    if (r.stage == 2) {
      CHECK(r.monitor_acc >= 0.0);
      CHECK(r.monitor_acc <= 1.0);
      CHECK(std::isfinite(r.monitor_loss));
    }
    if (r.stage != 2 && r.iter > 0) CHECK(std::isfinite(r.value_loss));
  }
  CHECK(rows[1] == 31);  // iteration 0 + 30 batches
  CHECK(rows[2] == 8);
  CHECK(rows[3] == 5);
}

TEST_CASE("smoke evaluation writes rollouts and metrics with sane values", "[rl][evaluate][slow]") {
  const fs::path run = TwoModeRun();
  lemca::eval::EvaluationOptions o;
  o.episodes = 40;
  o.keep_observations = 3;
  const lemca::io::MetricsSummary r = lemca::jobs::EvaluateDesign(run, o);
  CHECK(r.episodes == 40);
  CHECK(r.J_mean >= 0.0);
  CHECK(r.J_mean <= 500.0);
  CHECK(r.mode_names == std::vector<std::string>{"approach", "near"});
  CHECK_THAT(r.mode_occupancy[0] + r.mode_occupancy[1], WithinAbs(1.0, 1e-9));
  CHECK(r.cost_structure == "CostlyGPS");

  // J_oracle from tasks/point-to-disk/oracle.yaml.
  const auto oracle =
      lemca::eval::LoadOracleReference(lemca::GetTask("point-to-disk").oracle_file());
  REQUIRE(oracle);
  CHECK(oracle->budget == "cpu");
  REQUIRE(r.J_oracle_ratio);
  CHECK(*r.J_oracle_ratio == Approx(r.J_mean / oracle->J_mean));

  // metrics.h5: the SPEC §7 summary.
  const lemca::io::MetricsSummary m = lemca::io::ReadMetrics(run / "metrics.h5");
  CHECK(m.episodes == 40);
  CHECK(m.J_mean == r.J_mean);
  CHECK(m.cost_structure == "CostlyGPS");
  CHECK(m.mode_names == r.mode_names);
  CHECK(m.per_seed.size() == 1);
  REQUIRE(m.J_oracle_ratio);
  CHECK(*m.J_oracle_ratio == *r.J_oracle_ratio);

  // rollouts.h5: every episode is a full horizon; costs follow the visited modes.
  const lemca::io::RolloutsReader rollouts(run / "rollouts.h5");
  REQUIRE(rollouts.count() == 40);
  std::vector<double> mode_cost(2, -1.0);
  double cost_sum = 0.0, steps = 0.0;
  for (int64_t i : rollouts.indices()) {
    const lemca::io::EpisodeRecord ep = rollouts.Read(i);
    REQUIRE(ep.steps() == 500);
    CHECK(ep.truncated);
    CHECK(ep.actions.size() == 1000);
    CHECK(ep.privileged.size() == 1500);
    CHECK(ep.observations.empty() == (i >= 3));
    for (float a : ep.actions) CHECK(std::abs(a) <= 1.0f);
    for (int t = 0; t < ep.steps(); ++t) {
      const int mode = ep.modes[t];
      REQUIRE((mode == 0 || mode == 1));
      // one price per mode.
      if (mode_cost[mode] < 0) mode_cost[mode] = ep.costs[t];
      CHECK(ep.costs[t] == Approx(mode_cost[mode]));
    }
    cost_sum += ep.total_cost;
    steps += ep.steps();
  }
  CHECK(r.R_per_episode_mean == Approx(cost_sum / 40));
  CHECK(r.R_per_step_mean == Approx(cost_sum / steps));

  // another cost structure reprices the same controller.
  o.cost_structure = "CheapGPS";
  const lemca::io::MetricsSummary cheap = lemca::jobs::EvaluateDesign(run, o);
  CHECK(cheap.cost_structure == "CheapGPS");
  CHECK(cheap.J_mean == r.J_mean);
  CHECK(cheap.R_per_step_mean != r.R_per_step_mean);
}

namespace {

// every buffer of two checkpoints, and their J, bit for bit.
void CheckSameCheckpoint(const fs::path& one, const fs::path& two) {
  const auto a = lemca::io::ReadCheckpoint(one);
  const auto b = lemca::io::ReadCheckpoint(two);
  REQUIRE(a.buffers.size() == b.buffers.size());
  for (const auto& [key, values] : a.buffers) {
    INFO(key);
    CHECK(values == b.Buffer(key));
  }
  for (const auto& [key, values] : a.double_buffers) {
    INFO(key);
    CHECK(values == b.DoubleBuffer(key));
  }
  CHECK(a.Number("/J_eval") == b.Number("/J_eval"));
}

}  // namespace

TEST_CASE("synthesis is bit-identical on 1 and 2 threads", "[rl][determinism][slow]") {
  const fs::path dir = TempDir("threads");
  const fs::path design = WriteDesign(dir, "d.yaml", kTwoMode);
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    lemca::jobs::SynthesizeDesign(design, Smoke(), dir / "one");
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    lemca::jobs::SynthesizeDesign(design, Smoke(), dir / "two");
  }
  CheckSameCheckpoint(dir / "one" / "checkpoint.h5", dir / "two" / "checkpoint.h5");
}

TEST_CASE("two seeds side by side on 2 threads train what one thread trains in turn",
          "[rl][determinism][slow]") {
  const fs::path dir = TempDir("side_by_side");
  const fs::path design = WriteDesign(dir, "d.yaml", kTwoMode);
  lemca::SynthesisOptions o = Smoke();
  o.kind = Msc("{budget: smoke, seeds: 2}");
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    lemca::jobs::SynthesizeDesign(design, o, dir / "one");
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    lemca::jobs::SynthesizeDesign(design, o, dir / "two");
  }
  CheckSameCheckpoint(dir / "one" / "checkpoint.h5", dir / "two" / "checkpoint.h5");
  // the log holds seed 1's rows, then seed 2's, as when trained in turn.
  const auto la = lemca::io::ReadTrainLog(dir / "one" / "train.h5");
  const auto lb = lemca::io::ReadTrainLog(dir / "two" / "train.h5");
  REQUIRE(la.rows.size() == lb.rows.size());
  for (size_t r = 0; r < la.rows.size(); ++r) {
    INFO(r);
    CHECK(la.rows[r].seed == lb.rows[r].seed);
    CHECK(la.rows[r].iter == lb.rows[r].iter);
    CHECK(la.rows[r].env_steps == lb.rows[r].env_steps);
    CHECK((la.rows[r].J_eval == lb.rows[r].J_eval ||
           (std::isnan(la.rows[r].J_eval) && std::isnan(lb.rows[r].J_eval))));
    CHECK((la.rows[r].policy_loss == lb.rows[r].policy_loss ||
           (std::isnan(la.rows[r].policy_loss) && std::isnan(lb.rows[r].policy_loss))));
  }
  CHECK(la.rows.front().seed == 1);
  CHECK(la.rows.back().seed == 2);
}

TEST_CASE("evaluate refuses a foreign design or a broken checkpoint", "[rl][evaluate][slow]") {
  const fs::path dir = TempDir("bad");
  const fs::path gps = WriteDesign(dir, "gps.yaml", kGps);
  lemca::jobs::SynthesizeDesign(gps, Smoke(), dir / "run");
  const fs::path run = dir / "run";
  const std::string good_design = lemca::ReadFile(run / "design.yaml");
  const std::string good_ckpt = lemca::ReadFile(run / "checkpoint.h5");
  lemca::eval::EvaluationOptions o;
  o.episodes = 4;

  // a design of another task.
  lemca::WriteFileAtomic(run / "design.yaml",
                         "task: cartpole-swingup\nname: x\nmodes:\n  m:\n    sensors: []\n");
  CHECK(ErrorOf([&] { lemca::jobs::EvaluateDesign(run, o); }) ==
        (run / "design.yaml").string() + ": design is for task 'cartpole-swingup', but " +
            (run / "checkpoint.h5").string() + " was trained for task 'point-to-disk'");

  // another point-to-disk design: fingerprint mismatch.
  lemca::WriteFileAtomic(run / "design.yaml", kTwoMode);
  CHECK_THAT(ErrorOf([&] { lemca::jobs::EvaluateDesign(run, o); }),
             Catch::Contains("checkpoint was trained for design"));
  lemca::WriteFileAtomic(run / "design.yaml", good_design);

  // not a checkpoint (another lemca format), truncated, garbage.
  fs::copy_file(run / "train.h5", run / "checkpoint.h5", fs::copy_options::overwrite_existing);
  CHECK_THAT(ErrorOf([&] { lemca::jobs::EvaluateDesign(run, o); }),
             Catch::Contains("not a lemca checkpoint"));
  lemca::WriteFileAtomic(run / "checkpoint.h5", good_ckpt.substr(0, good_ckpt.size() / 2));
  CHECK_THAT(ErrorOf([&] { lemca::jobs::EvaluateDesign(run, o); }),
             Catch::Contains("corrupt or truncated HDF5 file"));
  lemca::WriteFileAtomic(run / "checkpoint.h5", std::string(4096, 'x'));
  CHECK_THAT(ErrorOf([&] { lemca::jobs::EvaluateDesign(run, o); }),
             Catch::Contains("corrupt or truncated HDF5 file"));
  fs::remove(run / "checkpoint.h5");
  CHECK_THAT(ErrorOf([&] { lemca::jobs::EvaluateDesign(run, o); }),
             Catch::Contains("no such checkpoint"));

  // an unknown cost structure and budget.
  lemca::WriteFileAtomic(run / "checkpoint.h5", good_ckpt);
  o.cost_structure = "FreeGPS";
  CHECK(ErrorOf([&] { lemca::jobs::EvaluateDesign(run, o); }) ==
        "unknown cost structure 'FreeGPS' for task 'point-to-disk'; known: CostlyGPS, CheapGPS");
  CHECK_THAT(ErrorOf([&] { Msc("{budget: huge}"); }),
             Catch::Contains("test:1:10: msc-ppo.budget: unknown budget 'huge'"));

  // an invalid design: nothing is written.
  const fs::path invalid = WriteDesign(dir, "invalid.yaml", std::string(kGps) + "colour: red\n");
  CHECK_THAT(ErrorOf([&] { lemca::jobs::SynthesizeDesign(invalid, Smoke(), dir / "inv"); }),
             Catch::Contains("invalid.yaml:7:1"));
  CHECK(!fs::exists(dir / "inv"));
}

TEST_CASE("the smoke budget learns to reach the disk from GPS", "[rl][learning][slow]") {
  // 30 batches of 256x32 steps with potential shaping: the untrained policy (iteration 0)
  // never reaches the disk, the trained one dwells in it for most of the episode.
  const fs::path dir = TempDir("learn");
  const fs::path gps = WriteDesign(dir, "gps.yaml", kGps);
  lemca::jobs::SynthesizeDesign(gps, Smoke(), dir / "run");
  const auto log = lemca::io::ReadTrainLog(dir / "run" / "train.h5");
  REQUIRE(log.rows.front().iter == 0);
  const double untrained = log.rows.front().J_eval;
  lemca::eval::EvaluationOptions eo;
  eo.episodes = 64;
  const auto r = lemca::jobs::EvaluateDesign(dir / "run", eo);
  CHECK(untrained < 5.0);
  CHECK(r.J_mean > 200.0);
}
