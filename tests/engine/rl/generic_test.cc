// MSC-PPO on a task that is not point-to-disk (tests/engine/sim/fake_task.h), through the
// synthesizer seam only: train a two-mode design, load it back as a Controller, evaluate it
// with engine/eval; shaping needs the task's potential. Nothing here names a registered task.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/design/validate.h"
#include "engine/eval/evaluate.h"
#include "engine/io/artifacts.h"
#include "engine/io/checkpoint.h"
#include "engine/rl/msc_checkpoint.h"
#include "engine/rl/msc_synthesizer.h"
#include "tests/engine/sim/fake_task.h"

namespace lemca::rl {
namespace {

namespace fs = std::filesystem;

constexpr const char* kBudget = R"(rollout: {envs: 64, steps: 20, distill_steps: 20, minibatch: 640}
epochs: {critic: 1, actor: 1, monitor: 1}
batches: {stage1: 6, stage2: 2, stage3: 2}
networks:
  actor: {depth: 1, width: 16}
  critic: {depth: 1, width: 16}
  monitor: {depth: 1, width: 16}
  value_bins: 255
  value_support: 20.0
ppo: {gamma: 0.99, gae_lambda: 0.95, clip: 0.2, entropy: 1.0e-3}
optimizer: {lr: 1.0e-3, beta1: 0.9, beta2: 0.999, weight_decay: 1.0e-4, grad_clip: 10.0}
schedule: {actor_warmup: 2, actor_cooldown: 0, critic_warmup: 2, monitor_warmup: 1}
evaluation: {every: 3, episodes: 16}
seeds: 1
shaping_k: SHAPING
)";

// blind near the origin: only a privileged monitor sees the exit from `near`.
constexpr const char* kTwoMode = R"(task: fake-line
name: far-near
modes:
  far:
    sensors: [{type: Probe, scale: 1.0}]
  near:
    sensors: []
transitions:
  - {from: far, to: near, when: "abs(p) < 0.2"}
  - {from: near, to: far, when: "abs(p) >= 0.2"}
initial:
  - {mode: near, when: "abs(p) < 0.2"}
  - {mode: far}
)";

// a task folder with budgets/tiny.yaml (shaping k) under the temp dir.
fs::path TaskFolder(const std::string& name, const std::string& shaping) {
  const fs::path dir = fs::temp_directory_path() / ("lemca_rl_generic_" + name);
  fs::remove_all(dir);
  std::string text = kBudget;
  text.replace(text.find("SHAPING"), 7, shaping);
  WriteFileAtomic(dir / "budgets" / "tiny.yaml", text);
  return dir;
}

// kTwoMode, validated against the fake task.
Design TwoMode(const test::FakeInfo& info) {
  const Validation v = ValidateDesignText(
      kTwoMode, "far-near.yaml", [&](std::string_view) -> const TaskInfo& { return info; });
  INFO(v.Message());
  REQUIRE(v.ok());
  return v.design;
}

// the msc-ppo settings of a run.yaml block, for `task`.
std::shared_ptr<const SynthesizerOptions> Msc(const TaskHandle& task, const std::string& block) {
  return rl::MscSynthesizer().ParseOptions(YAML::Load(block), YAML::Node(), "run.yaml", task);
}

SynthesisOptions Tiny(const TaskHandle& task) {
  SynthesisOptions o;
  o.kind = Msc(task, "{budget: tiny}");
  o.quiet = true;
  return o;
}

TEST_CASE("msc-ppo synthesizes, loads and evaluates a design of any task", "[rl][generic][slow]") {
  const test::FakeInfo info;
  const test::FakeEnv env({.potential = true});
  const fs::path dir = TaskFolder("two_mode", "1.0");
  const TaskHandle task{&info, &env, dir};
  const Design design = TwoMode(info);
  const rl::MscSynthesizer msc;
  const fs::path out = dir / "run";
  const SynthesisResult r = msc.Synthesize(task, design, Tiny(task), out);
  CHECK(r.out == out);
  // its outputs and nothing else (the caller keeps the design's copy, synthesizer.h).
  std::vector<std::string> written;
  for (const auto& entry : fs::directory_iterator(out)) {
    written.push_back(entry.path().filename().string());
  }
  std::vector<std::string> outputs = msc.outputs();
  std::sort(written.begin(), written.end());
  std::sort(outputs.begin(), outputs.end());
  CHECK(written == outputs);
  CHECK(msc.outputs().back() == "checkpoint.h5");  // the controller file, published last

  LoadedController loaded = msc.Load(task, design, out);
  REQUIRE(loaded.controller != nullptr);
  CHECK(loaded.controller->switches_modes());  // learned monitors
  CHECK(loaded.cost_structure == "Unit");
  CHECK(loaded.per_seed.size() == 1);
  eval::EvaluationOptions eo;
  eo.episodes = 40;
  const io::MetricsSummary e = eval::Evaluate(task, &loaded, out, eo, std::nullopt);
  CHECK(e.episodes == 40);
  CHECK(e.mode_names == std::vector<std::string>{"far", "near"});
  REQUIRE(e.task_metrics.size() == 1);
  REQUIRE(e.task_metrics.count("inside_rate") == 1);
  // the task metric is in metrics.h5 beside the standard ones.
  const io::MetricsSummary m = io::ReadMetrics(out / "metrics.h5");
  CHECK(m.task == "fake-line");
  CHECK(m.task_metrics == e.task_metrics);
  CHECK(m.J_mean == e.J_mean);
  // one record: what Evaluate returns is what metrics.h5 holds, per-seed rows of the
  // checkpoint included.
  CHECK(io::MetricsDigest(m) == io::MetricsDigest(e));
  REQUIRE(m.per_seed.size() == 1);
  CHECK(m.per_seed == loaded.per_seed);
  CHECK(m.per_seed == e.per_seed);
  CHECK(m.per_seed[0].seed == 1);
  CHECK(m.per_seed[0].best_iter >= 0);

  // train.h5 records the switching quality of stage II and the occupancy drift of stage III.
  const io::TrainLog log = io::ReadTrainLog(out / "train.h5");
  int stage2 = 0, drift = 0;
  for (const io::TrainRow& row : log.rows) {
    if (row.stage == 2) {
      ++stage2;
      CHECK(row.monitor_acc >= 0.0);
      CHECK(row.monitor_acc <= 1.0);
      CHECK(
          (std::isnan(row.monitor_recall) || (row.monitor_recall >= 0 && row.monitor_recall <= 1)));
    }
    if (row.stage == 3 && !std::isnan(row.J_eval)) {
      ++drift;
      CHECK(row.occ_drift >= 0.0);
      CHECK(row.occ_drift <= 1.0);
      CHECK(row.R_eval >= 0.0);
    }
  }
  CHECK(stage2 == 2);
  CHECK(drift >= 2);
  CHECK_THAT(log.config_yaml, Catch::Contains("select: return"));
  // every row carries the process's cpu seconds since training began, never decreasing, so a
  // learning curve can be drawn per cpu-second.
  double cpu = 0.0;
  for (const io::TrainRow& row : log.rows) {
    CHECK(row.cpu_s >= cpu);
    cpu = row.cpu_s;
  }
  CHECK(cpu > 0.0);
  CHECK(cpu < 600.0);
}

TEST_CASE("stage I grows by plateau segments only while its evaluation return improves",
          "[rl][generic][plateau][slow]") {
  const test::FakeInfo info;
  const test::FakeEnv env({.potential = true});
  const fs::path dir = TaskFolder("plateau", "1.0");
  // stage I: 6 batches, then segments of 3 while the best J of the last 3 gains >= 0.5.
  std::string text = kBudget;
  text.replace(text.find("SHAPING"), 7, "1.0");
  text.replace(text.find("seeds: 1"), 8,
               "plateau: {segment: 3, min_gain: 0.5, max_stage1: 30}\nseeds: 1");
  WriteFileAtomic(dir / "budgets" / "tiny.yaml", text);
  const TaskHandle task{&info, &env, dir};
  const rl::MscSynthesizer msc;
  msc.Synthesize(task, TwoMode(info), Tiny(task), dir / "run");
  const io::TrainLog log = io::ReadTrainLog(dir / "run" / "train.h5");
  std::vector<std::pair<int64_t, double>> evals;
  int64_t last = 0;
  for (const io::TrainRow& row : log.rows) {
    if (row.stage != 1) continue;
    last = row.iter;
    if (!std::isnan(row.J_eval)) evals.emplace_back(row.iter, row.J_eval);
  }
  REQUIRE(last >= 6);
  REQUIRE(last <= 30);
  CHECK((last - 6) % 3 == 0);
  // the rule, recomputed from the log at every segment end it passed and the one it stopped at.
  auto gain = [&](int64_t at) {
    double before = -1e300, recent = -1e300;
    for (const auto& [it, j] : evals) {
      if (it > at) break;
      double& slot = it > at - 3 ? recent : before;
      slot = std::max(slot, j);
    }
    return recent - before;
  };
  for (int64_t end = 6; end < last; end += 3) CHECK(gain(end) >= 0.5);
  if (last < 30) CHECK(gain(last) < 0.5);
}

TEST_CASE("with the run's target the synthesis records selection by the objective",
          "[rl][generic][selection][slow]") {
  const test::FakeInfo info;
  const test::FakeEnv env({.potential = true});
  const fs::path dir = TaskFolder("objective", "1.0");
  const TaskHandle task{&info, &env, dir};
  const rl::MscSynthesizer msc;
  SynthesisOptions o = Tiny(task);
  o.J_target = 5.0;
  msc.Synthesize(task, TwoMode(info), o, dir / "run");
  const io::TrainLog log = io::ReadTrainLog(dir / "run" / "train.h5");
  CHECK_THAT(log.config_yaml, Catch::Contains("select: objective (J_target 5)"));
}

TEST_CASE("a checkpoint whose network does not fit says which layer differs",
          "[rl][generic][slow]") {
  const test::FakeInfo info;
  const test::FakeEnv env({.potential = true});
  const fs::path dir = TaskFolder("shapes", "1.0");
  const TaskHandle task{&info, &env, dir};
  const rl::MscSynthesizer msc;
  msc.Synthesize(task, TwoMode(info), Tiny(task), dir / "run");
  const io::Checkpoint good = io::ReadCheckpoint(dir / "run" / "checkpoint.h5");
  const std::string actor = rl::ckpt::ActorParams("far");
  const std::vector<int64_t> sizes = good.IntList(rl::ckpt::LayerSizes(actor));
  REQUIRE(sizes.size() == 3);  // in, one hidden layer of 16, out
  REQUIRE(sizes[1] == 16);
  REQUIRE_NOTHROW(rl::FromCheckpoint(good, info));

  // other layer sizes with as many parameters: the message names the layer, not two
  // equal counts ("has 1540 parameters, the budget's network needs 1540").
  io::Checkpoint reshaped = good;
  reshaped.int_lists[rl::ckpt::LayerSizes(actor)][1] = 17;
  const std::string n = std::to_string(good.Buffer(actor).size());
  const std::string shape = std::to_string(sizes[0]) + "-16-" + std::to_string(sizes[2]);
  const std::string other = std::to_string(sizes[0]) + "-17-" + std::to_string(sizes[2]);
  CHECK_THROWS_WITH(rl::FromCheckpoint(reshaped, info),
                    Catch::Contains(actor + " has layer sizes " + other + " (" + n +
                                    " parameters), the network of this budget and design is " +
                                    shape + " (" + n + " parameters) (hidden layer 1 17 vs 16)"));
  // the same sizes with a value missing: a damaged checkpoint, said so.
  io::Checkpoint truncated = good;
  truncated.buffers[actor].pop_back();
  CHECK_THROWS_WITH(
      rl::FromCheckpoint(truncated, info),
      Catch::Contains(actor + " holds " + std::to_string(good.Buffer(actor).size() - 1) +
                      " values, its layer sizes need " + shape + " (" + n +
                      " parameters) (a damaged checkpoint)"));
}

TEST_CASE("shaping needs the task's potential, a missing checkpoint is named", "[rl][generic]") {
  const test::FakeInfo info;
  const test::FakeEnv flat;  // no potential
  const fs::path dir = TaskFolder("shaping", "0.5");
  const TaskHandle task{&info, &flat, dir};
  const Design design = TwoMode(info);
  const rl::MscSynthesizer msc;
  CHECK_THROWS_WITH(msc.Synthesize(task, design, Tiny(task), dir / "run"),
                    Catch::Contains("tiny.yaml: shaping_k needs a shaping potential, and task "
                                    "'fake-line' defines none"));
  CHECK_THROWS_WITH(msc.Load(task, design, dir / "nothing"),
                    Catch::Contains("checkpoint.h5: no such checkpoint"));
}

TEST_CASE(
    "monitors read what the task's defaults or the run's block say, the checkpoint says "
    "which, and an evaluation asking for the other is refused",
    "[rl][generic][monitors][slow]") {
  const test::FakeInfo info;
  const test::FakeEnv env({.potential = true});
  const fs::path dir = TaskFolder("monitor_input", "1.0");
  const TaskHandle task{&info, &env, dir};
  // a task whose registry entry says its monitors read the privileged state.
  TaskHandle privileged = task;
  privileged.synthesizer_defaults = "{monitor_input: privileged}";
  const Design design = TwoMode(info);
  const rl::MscSynthesizer msc;
  struct Case {
    const TaskHandle* task;
    const char* block;
    std::string want;
  };
  int k = 0;
  for (const Case& c :
       {Case{&task, "{budget: tiny}", "observation"},
        Case{&privileged, "{budget: tiny, monitor_input: task}", "privileged"},
        Case{&task, "{budget: tiny, monitor_input: privileged}", "privileged"},
        Case{&privileged, "{budget: tiny, monitor_input: observation}", "observation"}}) {
    INFO(c.block << " want " << c.want);
    SynthesisOptions o;
    o.quiet = true;
    o.kind = Msc(*c.task, c.block);
    const fs::path out = dir / ("run_" + std::to_string(k++));
    msc.Synthesize(*c.task, design, o, out);
    const io::TrainLog log = io::ReadTrainLog(out / "train.h5");
    CHECK_THAT(log.config_yaml, Catch::Contains("monitor_input: " + c.want + "\n"));
    CHECK_NOTHROW(msc.Load(task, design, out, o.kind.get()));
    CHECK_NOTHROW(msc.Load(task, design, out));  // no evaluation options: any input
    const std::string other = c.want == "observation" ? "privileged" : "observation";
    const auto asked = Msc(task, "{budget: tiny, monitor_input: " + other + "}");
    CHECK_THROWS_WITH(
        msc.Load(task, design, out, asked.get()),
        Catch::Contains("checkpoint.h5: its monitors were trained on the " + c.want +
                        " input, but this evaluation asks for " + other + " monitors"));
  }
  CHECK_THROWS_WITH(Msc(task, "{budget: tiny, monitor_input: lidar}"),
                    Catch::StartsWith("run.yaml:1:31: msc-ppo.monitor_input: unknown value "
                                      "'lidar'"));
}

TEST_CASE("MSC-PPO names its checkpoint keys and checks the design a checkpoint is for", "[rl]") {
  CHECK(rl::ckpt::ActorParams("approach") == "/modes/approach/actor/params");
  CHECK(rl::ckpt::LayerSizes(rl::ckpt::ActorParams("approach")) ==
        "/modes/approach/actor/layer_sizes");
  CHECK(rl::ckpt::OptimStep("critic") == "/optim/critic/step");
  CHECK(rl::ckpt::NormalizerCount("far") == "/normalizer/far/count");
  CHECK_THROWS_WITH(rl::ckpt::ActorParams("a/b"), "invalid mode name 'a/b' for a checkpoint path");
  io::Checkpoint c;
  c.source = "x/checkpoint.h5";
  CHECK(rl::DesignFingerprintOf(c).empty());
  c.strings[rl::ckpt::kDesignFingerprint] = "abc123";
  CHECK(rl::DesignFingerprintOf(c) == "abc123");
  CHECK_NOTHROW(rl::RequireDesign(c, "abc123"));
  CHECK_THROWS_WITH(rl::RequireDesign(c, "fff999"),
                    "x/checkpoint.h5: checkpoint was trained for design abc123, not fff999 "
                    "(retrain it, or use it with the design it was trained for)");
}

}  // namespace
}  // namespace lemca::rl
