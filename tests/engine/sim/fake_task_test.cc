// The batch engine on a task that is not point-to-disk (fake_task.h): the horizon comes from
// the static side, variables may read the current mode's sensors, episode metrics are kept
// at the episode end, and any Controller drives evaluation episodes.
#include "tests/engine/sim/fake_task.h"

#include <catch2/catch.hpp>
#include <vector>

#include "engine/design/validate.h"
#include "engine/eval/episodes.h"
#include "engine/sim/batch_env.h"

namespace lemca {
namespace {

// mode a reads p, mode b reads 10 p: the switches below happen at different positions
// depending on whose reading the predicates see.
constexpr const char* kScaled = R"(task: fake-line
name: scaled
modes:
  a:
    sensors: [{type: Probe, scale: 1.0}]
  b:
    sensors: [{type: Probe, scale: 10.0}]
transitions:
  - {from: a, to: b, when: "reading > 0.5"}
  - {from: b, to: a, when: "reading < 0.5"}
initial:
  - {mode: b, when: "reading > 5"}
  - {mode: a}
)";

Design Load(const char* text, const TaskInfo& info) {
  const Validation v = ValidateDesignText(
      text, "scaled.yaml", [&](std::string_view) -> const TaskInfo& { return info; });
  INFO(v.Message());
  REQUIRE(v.ok());
  return v.design;
}

BatchConfig Config(int envs) {
  BatchConfig c;
  c.num_envs = envs;
  c.seed = 3;
  return c;
}

// u = +1 until `turn` steps, then -1: p walks up then down by 0.1 per step.
class UpDown : public Controller {
 public:
  explicit UpDown(int turn) : turn_(turn) {}
  void Reset(const BatchEnv& env, const uint8_t* mask) override {
    steps_.resize(env.num_envs());
    for (int i = 0; i < env.num_envs(); ++i) {
      if (mask == nullptr || mask[i]) {
        steps_[i] = 0;
        ++resets_;
      }
    }
  }
  void Act(const BatchEnv& env, float* actions, int32_t*) override {
    for (int i = 0; i < env.num_envs(); ++i) actions[i] = steps_[i]++ < turn_ ? 1.0f : -1.0f;
  }
  bool switches_modes() const override { return false; }
  int resets_ = 0;

 private:
  int turn_;
  std::vector<int> steps_;
};

TEST_CASE("predicates read the current mode's readings, then the new mode is observed",
          "[sim][generic]") {
  const test::FakeInfo info;
  const test::FakeEnv task({.readings = true, .start = 0.0});
  BatchEnv env(task, info, Load(kScaled, info), Config(2));
  CHECK(env.horizon() == 20);  // declared once, by the static side
  env.Reset();
  CHECK(env.modes()[0] == 0);
  std::vector<int> mode_at;
  std::vector<float> obs_at;
  const std::vector<float> up(2, 1.0f), down(2, -1.0f);
  for (int t = 0; t < 12; ++t) {
    env.Step(t < 7 ? up.data() : down.data());
    mode_at.push_back(env.modes()[0]);
    obs_at.push_back(env.obs()[0]);
  }
  // up: a reads p and leaves at p = 0.6 (> 0.5); down: b reads 10 p and leaves at p = 0.0.
  CHECK(mode_at == std::vector<int>{0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1});
  CHECK(obs_at[4] == Approx(0.5f));
  CHECK(obs_at[5] == Approx(6.0f));  // the new mode's own reading of the same state
  CHECK(obs_at[11] == Approx(2.0f));
  env.Step(down.data());
  CHECK(env.modes()[0] == 1);  // p = 0.1: 10 p = 1.0
  env.Step(down.data());
  CHECK(env.modes()[0] == 0);  // p = 0.0: 10 p < 0.5
  CHECK(env.obs()[0] == Approx(0.0f).margin(1e-6));

  // ν(s_0) reads the first mode's probe: from 0.7, a reads 0.7 (not > 5; b would read 7).
  const test::FakeEnv high({.readings = true, .start = 0.7});
  BatchEnv env2(high, info, Load(kScaled, info), Config(1));
  env2.Reset();
  CHECK(env2.modes()[0] == 0);
  CHECK(env2.obs()[0] == Approx(0.7f));
}

// kScaled with two readings per mode: each mode's fifo runs on while the other is active.
constexpr const char* kScaledHistory = R"(task: fake-line
name: scaled-history
modes:
  a:
    sensors: [{type: Probe, scale: 1.0, history: 2}]
  b:
    sensors: [{type: Probe, scale: 10.0, history: 2}]
transitions:
  - {from: a, to: b, when: "reading > 0.5"}
  - {from: b, to: a, when: "reading < 0.5"}
initial:
  - {mode: a}
)";

TEST_CASE("a mode entered mid-episode resumes its fifo, also when predicates read sensors",
          "[sim][generic]") {
  const test::FakeInfo info;
  const test::FakeEnv task({.readings = true, .start = 0.0});
  BatchEnv env(task, info, Load(kScaledHistory, info), Config(1));
  env.Reset();
  CHECK(env.obs()[0] == Approx(0.0f).margin(1e-6));
  CHECK(env.obs()[1] == Approx(0.0f).margin(1e-6));
  const std::vector<float> up(1, 1.0f), down(1, -1.0f);
  for (int t = 0; t < 5; ++t) env.Step(up.data());  // p = 0.5, still in a
  REQUIRE(env.modes()[0] == 0);
  CHECK(env.obs()[0] == Approx(0.5f));
  CHECK(env.obs()[1] == Approx(0.4f));
  env.Step(up.data());  // p = 0.6: a reads 0.6 > 0.5, b is entered
  REQUIRE(env.modes()[0] == 1);
  CHECK(env.obs()[0] == Approx(6.0f));                // b's reading of this state
  CHECK(env.obs()[1] == Approx(5.0f));                // and of the last, taken while a was active
  for (int t = 0; t < 6; ++t) env.Step(down.data());  // p = 0.0: b reads 0 < 0.5
  REQUIRE(env.modes()[0] == 0);
  CHECK(env.obs()[0] == Approx(0.0f).margin(1e-6));
  CHECK(env.obs()[1] == Approx(0.1f));  // a's fifo ran on while b was active
}

TEST_CASE("state variables ignore the readings", "[sim][generic]") {
  const test::FakeInfo info;
  const test::FakeEnv task({.readings = false, .start = 0.0});
  BatchEnv env(task, info, Load(kScaled, info), Config(1));
  env.Reset();
  const std::vector<float> up(1, 1.0f);
  for (int t = 0; t < 10; ++t) env.Step(up.data());
  CHECK(env.vars()[1] == -1.0);  // the state source never fills `reading`
  CHECK(env.modes()[0] == 0);
}

TEST_CASE("episode metrics are kept at the episode end and summarised by the task",
          "[sim][eval][generic]") {
  const test::FakeInfo info;
  const test::FakeEnv task({.readings = true, .start = -0.35});
  BatchEnv env(task, info, Load(kScaled, info), Config(3));
  CHECK(env.episode_metric_names() == std::vector<std::string>{"inside_steps"});
  // up for 7 steps: p = -0.35 -> 0.35, inside (|p| < 0.1) at -0.05 and 0.05; then down
  // through 0.05 and -0.05 again: 4 inside steps of 20.
  UpDown controller(7);
  const eval::EpisodeStats stats = eval::RunEpisodes(&env, &controller, "test");
  REQUIRE(stats.episodes() == 3);
  CHECK(controller.resets_ == 3);  // every env once at the start; none ended before the last step
  REQUIRE(stats.metrics.size() == 3);
  for (int e = 0; e < 3; ++e) {
    CHECK(stats.metrics[e] == stats.returns[e]);  // one reward per inside step
    CHECK(stats.lengths[e] == 20.0);
  }
  CHECK(stats.metrics[0] == 4.0);
  const auto summary = task.SummarizeEpisodes(stats.metrics, stats.lengths);
  REQUIRE(summary.size() == 1);
  CHECK(summary[0].first == "inside_rate");
  CHECK(summary[0].second == Approx(stats.metrics[0] / 20.0));
  // R: mode a and b each carry one probe.
  CHECK(stats.R_per_step_mean() == Approx(1.0));
}

// every buffer of a 1-env batch after each of `steps` steps of u = +1.
std::vector<std::vector<double>> Walk(BatchEnv* env, int steps) {
  std::vector<std::vector<double>> trace;
  const std::vector<float> up(1, 1.0f);
  env->Reset();
  for (int t = 0; t < steps; ++t) {
    env->Step(up.data());
    std::vector<double> row;
    for (float v : env->obs()) row.push_back(v);
    for (float v : env->priv()) row.push_back(v);
    for (double v : env->vars()) row.push_back(v);
    row.push_back(env->modes()[0]);
    row.push_back(env->delta_modes()[0]);
    row.push_back(env->rewards()[0]);
    row.push_back(env->truncated()[0]);
    trace.push_back(row);
  }
  return trace;
}

TEST_CASE("the final observation is o_T of the state the episode ended in, and changes nothing",
          "[sim][generic]") {
  const test::FakeInfo info;
  const Design design = Load(kScaledHistory, info);
  // from p = -1.4 up by 0.1: the horizon (20 steps) ends the episode at p = 0.6, where a reads
  // 0.6 > 0.5 and b would be entered, resuming its fifo (10 x 0.5 of the step before).
  const test::FakeEnv task({.readings = true, .start = -1.4});
  BatchConfig config = Config(1);
  config.final_observation = true;
  BatchEnv env(task, info, design, config);
  REQUIRE(env.keeps_final_observation());
  env.Reset();
  const std::vector<float> up(1, 1.0f);
  for (int t = 1; t < 20; ++t) {
    env.Step(up.data());
    REQUIRE(env.modes()[0] == 0);
    // no episode ended: the final buffers are the live ones.
    CHECK(std::vector<float>(env.final_obs().begin(), env.final_obs().end()) ==
          std::vector<float>(env.obs().begin(), env.obs().end()));
    CHECK(env.final_modes()[0] == env.modes()[0]);
  }
  env.Step(up.data());
  REQUIRE(env.truncated()[0] == 1);
  CHECK(env.final_priv()[0] == Approx(0.6f));
  CHECK(env.final_modes()[0] == 1);
  CHECK(env.final_obs()[0] == Approx(6.0f));
  CHECK(env.final_obs()[1] == Approx(5.0f));
  // the env itself has started over in mode a at p = -1.4.
  CHECK(env.modes()[0] == 0);
  CHECK(env.obs()[0] == Approx(-1.4f));
  CHECK(env.obs()[1] == Approx(-1.4f));

  // with and without the option, every buffer of three episodes is the same.
  BatchConfig off = Config(1);
  BatchEnv with(task, info, design, config), without(task, info, design, off);
  CHECK_FALSE(without.keeps_final_observation());
  CHECK(without.final_obs().empty());
  CHECK(Walk(&with, 60) == Walk(&without, 60));
}

}  // namespace
}  // namespace lemca
