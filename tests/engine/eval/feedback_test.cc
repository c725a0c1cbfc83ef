// The designers' feedback: exact numbers on hand-built episodes, the per-step variables and
// δ modes RunEpisodes records, and Evaluate's metrics.h5 /feedback recomputed from rollouts.h5.
#include "engine/eval/feedback.h"

#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <vector>

#include "engine/design/validate.h"
#include "engine/eval/episodes.h"
#include "engine/eval/evaluate.h"
#include "engine/sim/batch_env.h"
#include "tests/engine/sim/fake_task.h"

namespace lemca::eval {
namespace {

namespace fs = std::filesystem;

io::EpisodeRecord Episode(int64_t index, std::vector<int32_t> modes, std::vector<float> rewards,
                          std::vector<float> costs, std::vector<float> x,
                          std::vector<int32_t> delta) {
  io::EpisodeRecord e;
  e.index = index;
  e.modes = std::move(modes);
  e.rewards = std::move(rewards);
  e.costs = std::move(costs);
  e.variables = std::move(x);
  e.delta_modes = std::move(delta);
  return e;
}

io::RolloutsInfo TwoModes() {
  io::RolloutsInfo info;
  info.mode_names = {"a", "b"};
  info.variable_names = {"x"};
  info.learned_switching = true;
  return info;
}

// two episodes of 6 and 4 steps; every expected value below is counted by hand.
std::vector<io::EpisodeRecord> HandEpisodes() {
  return {Episode(0, {0, 0, 1, 1, 1, 0}, {0, 1, 1, 0, 1, 0}, {2, 2, 1, 1, 1, 2}, {5, 4, 3, 2, 1, 0},
                  {0, 1, 1, 0, 0, -1}),
          Episode(1, {0, 0, 0, 0}, {0, 0, 0, 0}, {2, 2, 2, 2}, {6, 7, 8, 9}, {0, 1, 0, -1})};
}

TEST_CASE("feedback of hand-built episodes, every number counted by hand", "[eval][feedback]") {
  const io::Feedback f = ComputeFeedback(TwoModes(), HandEpisodes());
  CHECK(f.episodes == 2);
  CHECK(f.learned_switching);
  CHECK(f.variable_names == std::vector<std::string>{"x"});
  CHECK(f.steps_to_first_reward_mean == 2.0);  // episode 0 at its 2nd step; episode 1 never
  CHECK(f.never_rewarded_fraction == 0.5);
  REQUIRE(f.modes.size() == 2);

  const io::ModeFeedback& a = f.modes[0];
  CHECK(a.name == "a");
  CHECK(a.steps == 7);
  CHECK(a.occupancy == 0.7);
  CHECK(a.dwell_mean == Approx(7.0 / 3.0).margin(1e-12));  // stays: 2, 1 and 4 steps
  CHECK(a.switches_per_episode == 0.5);                    // one exit (a -> b) in 2 episodes
  CHECK(a.reward_rate == Approx(1.0 / 7.0).margin(1e-12));
  CHECK(a.cost_share == Approx(14.0 / 17.0).margin(1e-12));
  CHECK(a.reward_lost == 1);                                 // episode 0, last step: 1 -> 0
  CHECK(a.delta_disagreement == Approx(0.2).margin(1e-12));  // 1 of 5: episode 1, step 1
  REQUIRE(a.has_quantiles());
  // x in a: {5, 4, 0, 6, 7, 8, 9}, sorted 0 4 5 6 7 8 9.
  CHECK(a.Quantile(0, 0) == Approx(2.4).margin(1e-12));
  CHECK(a.Quantile(1, 0) == 6.0);
  CHECK(a.Quantile(2, 0) == Approx(8.4).margin(1e-12));
  // states a rewarded step reached (reward at t - 1 > 0): episode 0, steps 2 3 (b) and 5 (a).
  REQUIRE(a.has_rewarded_range());
  CHECK(a.Rewarded(0, 0) == 0.0);
  CHECK(a.Rewarded(1, 0) == 0.0);

  const io::ModeFeedback& b = f.modes[1];
  CHECK(b.steps == 3);
  CHECK(b.occupancy == 0.3);
  CHECK(b.dwell_mean == 3.0);
  CHECK(b.switches_per_episode == 0.5);
  CHECK(b.reward_rate == Approx(2.0 / 3.0).margin(1e-12));
  CHECK(b.cost_share == Approx(3.0 / 17.0).margin(1e-12));
  CHECK(b.reward_lost == 1);                                       // episode 0, step 3
  CHECK(b.delta_disagreement == Approx(1.0 / 3.0).margin(1e-12));  // step 3: b vs δ's a
  CHECK(b.Quantile(0, 0) == Approx(1.2).margin(1e-12));            // x in b: 3 2 1
  CHECK(b.Quantile(1, 0) == 2.0);
  CHECK(b.Quantile(2, 0) == Approx(2.8).margin(1e-12));
  CHECK(b.Rewarded(0, 0) == 2.0);  // steps 2 and 3: x = 3 and 2
  CHECK(b.Rewarded(1, 0) == 3.0);
}

TEST_CASE("feedback of older rollouts, one-mode designs and bad modes", "[eval][feedback]") {
  // rollouts written before variables and δ modes were recorded.
  std::vector<io::EpisodeRecord> old = HandEpisodes();
  for (auto& e : old) {
    e.variables.clear();
    e.delta_modes.clear();
  }
  const io::Feedback f = ComputeFeedback(TwoModes(), old);
  CHECK_FALSE(f.modes[0].has_quantiles());
  CHECK_FALSE(f.modes[0].has_rewarded_range());
  CHECK(std::isnan(f.modes[0].delta_disagreement));
  CHECK(f.modes[0].steps == 7);

  // a mode never entered, a design that costs nothing, one mode: no disagreement.
  io::RolloutsInfo three = TwoModes();
  three.mode_names = {"a", "b", "c"};
  const io::Feedback g = ComputeFeedback(three, HandEpisodes());
  CHECK(g.modes[2].steps == 0);
  CHECK(std::isnan(g.modes[2].dwell_mean));
  CHECK(std::isnan(g.modes[2].reward_rate));
  CHECK(std::isnan(g.modes[2].Quantile(1, 0)));
  CHECK(std::isnan(g.modes[2].Rewarded(0, 0)));
  CHECK(std::isnan(g.modes[2].Rewarded(1, 0)));
  io::RolloutsInfo one = TwoModes();
  one.mode_names = {"only"};
  io::EpisodeRecord e = Episode(0, {0, 0}, {0, 0}, {0, 0}, {1, 2}, {0, -1});
  const io::Feedback h = ComputeFeedback(one, {e});
  CHECK(std::isnan(h.modes[0].delta_disagreement));
  CHECK(h.modes[0].cost_share == 0.0);
  CHECK(std::isnan(h.steps_to_first_reward_mean));
  CHECK(h.never_rewarded_fraction == 1.0);

  e.modes[1] = 1;
  CHECK_THROWS_WITH(ComputeFeedback(one, {e}),
                    "feedback: episode 0 step 1: mode index 1 outside [0, 1)");
}

// a walks to b when its reading passes 0.5 (fake_task.h: reading = the mode's Probe of p).
constexpr const char* kTwoProbes = R"(task: fake-line
name: two-probes
modes:
  a:
    sensors: [{type: Probe, scale: 1.0}]
  b:
    sensors: [{type: Probe, scale: 1.0}, {type: Probe, scale: 2.0}]
transitions:
  - {from: a, to: b, when: "reading > 0.5"}
  - {from: b, to: a, when: "reading < 0.2"}
initial:
  - {mode: a}
)";

Design Load(const TaskInfo& info) {
  const Validation v = ValidateDesignText(
      kTwoProbes, "two-probes.yaml", [&](std::string_view) -> const TaskInfo& { return info; });
  INFO(v.Message());
  REQUIRE(v.ok());
  return v.design;
}

// u = +1 for 8 steps then -1; chooses the next mode itself when `force_a` (always a).
class Walker : public Controller {
 public:
  explicit Walker(bool force_a) : force_a_(force_a) {}
  void Reset(const BatchEnv& env, const uint8_t* mask) override {
    steps_.resize(env.num_envs());
    for (int i = 0; i < env.num_envs(); ++i) {
      if (mask == nullptr || mask[i]) steps_[i] = 0;
    }
  }
  void Act(const BatchEnv& env, float* actions, int32_t* next) override {
    for (int i = 0; i < env.num_envs(); ++i) {
      actions[i] = steps_[i]++ < 8 ? 1.0f : -1.0f;
      next[i] = 0;
    }
  }
  bool switches_modes() const override { return force_a_; }

 private:
  bool force_a_;
  std::vector<int> steps_;
};

EpisodeRecording Record(bool force_a) {
  const test::FakeInfo info;
  const test::FakeEnv task({.readings = true, .start = 0.0});
  BatchConfig cfg;
  cfg.num_envs = 2;
  cfg.seed = 5;
  BatchEnv env(task, info, Load(info), cfg);
  Walker walker(force_a);
  EpisodeRecording rec;
  RunEpisodes(&env, &walker, "test", &rec);
  return rec;
}

TEST_CASE("episodes record the variables δ reads and δ's choice beside the controller's",
          "[eval][feedback]") {
  // δ switches: its choice is the next step's mode, so it never disagrees.
  const EpisodeRecording by_delta = Record(false);
  CHECK_FALSE(by_delta.learned_switching);
  const io::EpisodeRecord& d = by_delta.episodes[0];
  REQUIRE(d.steps() == 20);
  REQUIRE(d.variables.size() == 20 * 2);
  REQUIRE(d.delta_modes.size() == 20);
  CHECK(d.delta_modes.back() == -1);
  for (int t = 0; t + 1 < 20; ++t) CHECK(d.delta_modes[t] == d.modes[t + 1]);
  CHECK(std::count(d.modes.begin(), d.modes.end(), 1) > 0);  // a's reading passed 0.5
  for (int t = 0; t < 20; ++t) CHECK(d.variables[2 * t] == Approx(d.privileged[t]));
  io::RolloutsInfo info;
  info.mode_names = {"a", "b"};
  info.variable_names = {"p", "reading"};
  const io::Feedback fd = ComputeFeedback(info, by_delta.episodes);
  CHECK(fd.modes[0].delta_disagreement == 0.0);
  CHECK(fd.modes[1].delta_disagreement == 0.0);

  // the controller keeps a: δ (on a's reading of s_{t+1}) asks for b exactly when it passes 0.5.
  const EpisodeRecording forced = Record(true);
  CHECK(forced.learned_switching);
  const io::EpisodeRecord& f = forced.episodes[0];
  int asks = 0;
  for (int t = 0; t + 1 < 20; ++t) {
    CHECK(f.modes[t + 1] == 0);
    CHECK(f.delta_modes[t] == (f.variables[2 * (t + 1) + 1] > 0.5f ? 1 : 0));
    asks += f.delta_modes[t] == 1 ? 1 : 0;
  }
  CHECK(asks > 0);
  const io::Feedback ff = ComputeFeedback(info, forced.episodes);
  CHECK(ff.modes[0].delta_disagreement == Approx(asks / 19.0).margin(1e-12));
}

TEST_CASE("Evaluate writes /feedback, and the rollouts recompute it", "[eval][feedback]") {
  const test::FakeInfo info;
  const test::FakeEnv env({.readings = true});
  const fs::path dir =
      fs::temp_directory_path() / ("lemca_eval_feedback_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "d");
  const TaskHandle task{&info, &env, dir};
  LoadedController loaded;
  loaded.controller = std::make_unique<Walker>(true);
  loaded.design = Load(info);
  loaded.cost_structure = "Unit";
  EvaluationOptions options;
  options.episodes = 6;
  const io::MetricsSummary r = Evaluate(task, &loaded, dir / "d", options, std::nullopt);

  const std::optional<io::Feedback> stored = io::ReadFeedback(dir / "d" / "metrics.h5");
  REQUIRE(stored.has_value());
  CHECK(stored->episodes == 6);
  CHECK(stored->learned_switching);
  CHECK(stored->variable_names == std::vector<std::string>{"p", "reading"});
  CHECK(stored->modes[0].occupancy == r.mode_occupancy[0]);
  const io::Feedback again = FeedbackFromRollouts(dir / "d" / "rollouts.h5");
  REQUIRE(again.modes.size() == 2);
  // equal, NaN (mode b is never entered: the walker keeps a) included.
  auto same = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  for (size_t m = 0; m < 2; ++m) {
    CHECK(again.modes[m].steps == stored->modes[m].steps);
    REQUIRE(again.modes[m].quantiles.size() == 6);
    for (size_t i = 0; i < 6; ++i) {
      CHECK(same(again.modes[m].quantiles[i], stored->modes[m].quantiles[i]));
    }
    CHECK(same(again.modes[m].reward_rate, stored->modes[m].reward_rate));
    CHECK(same(again.modes[m].delta_disagreement, stored->modes[m].delta_disagreement));
  }
  CHECK(stored->modes[1].steps == 0);
  CHECK(stored->modes[0].delta_disagreement > 0.0);  // δ asks for b where a's reading > 0.5
  CHECK(again.steps_to_first_reward_mean == stored->steps_to_first_reward_mean);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lemca::eval
