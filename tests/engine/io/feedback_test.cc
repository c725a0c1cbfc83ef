// metrics.h5 /feedback and the per-step variables / δ modes of rollouts.h5.
#include "engine/io/feedback.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "engine/io/artifacts.h"
#include "tests/engine/io/io_test_util.h"

namespace lemca::io {
namespace {

using lemca::testing::ErrorOf;
using lemca::testing::TempDir;

MetricsSummary TwoModeMetrics() {
  MetricsSummary m;
  m.task = "point-to-disk";
  m.cost_structure = "CostlyGPS";
  m.J_mean = 400.0;
  m.J_std = 10.0;
  m.R_per_step_mean = 0.05;
  m.R_per_step_std = 0.0;
  m.R_per_episode_mean = 25.0;
  m.episodes = 4;
  m.mode_names = {"approach", "inside"};
  m.mode_occupancy = {0.25, 0.75};
  return m;
}

Feedback SampleFeedback() {
  Feedback f;
  f.variable_names = {"dist", "speed"};
  f.learned_switching = true;
  f.episodes = 4;
  f.steps_to_first_reward_mean = 12.5;
  f.never_rewarded_fraction = 0.25;
  ModeFeedback a;
  a.name = "approach";
  a.steps = 100;
  a.occupancy = 0.25;
  a.dwell_mean = 25.0;
  a.switches_per_episode = 1.0;
  a.reward_rate = 0.1;
  a.cost_share = 1.0;
  a.reward_lost = 2;
  a.delta_disagreement = 0.03;
  a.quantiles = {0.5, 0.1, 0.8, 0.2, 1.4, 0.3};  // rows q10 q50 q90, columns dist speed
  ModeFeedback b;
  b.name = "inside";
  b.steps = 300;
  b.occupancy = 0.75;
  b.dwell_mean = 100.0;
  b.reward_rate = 0.9;
  b.delta_disagreement = 0.0;
  b.quantiles = {0.0, 0.0, 0.1, 0.05, 0.2, 0.1};
  b.rewarded_range = {0.0, 0.0, 0.01, 0.04};  // rows min max, columns dist speed
  f.modes = {a, b};
  return f;
}

TEST_CASE("metrics.h5 round-trips the feedback group in mode order", "[io][feedback]") {
  TempDir dir("feedback");
  const auto path = dir / "metrics.h5";
  MetricsSummary m = TwoModeMetrics();
  m.feedback = SampleFeedback();
  WriteMetrics(path, m);

  const std::optional<Feedback> f = ReadFeedback(path);
  REQUIRE(f.has_value());
  CHECK(f->variable_names == std::vector<std::string>{"dist", "speed"});
  CHECK(f->learned_switching);
  CHECK(f->episodes == 4);
  CHECK(f->steps_to_first_reward_mean == 12.5);
  CHECK(f->never_rewarded_fraction == 0.25);
  REQUIRE(f->modes.size() == 2);
  const ModeFeedback& a = f->modes[0];
  CHECK(a.name == "approach");
  CHECK(a.steps == 100);
  CHECK(a.dwell_mean == 25.0);
  CHECK(a.switches_per_episode == 1.0);
  CHECK(a.reward_rate == 0.1);
  CHECK(a.cost_share == 1.0);
  CHECK(a.reward_lost == 2);
  CHECK(a.delta_disagreement == 0.03);
  CHECK(a.Quantile(2, 0) == 1.4);  // q90 of dist
  CHECK(a.Quantile(1, 1) == 0.2);  // q50 of speed
  CHECK(f->Mode("inside")->occupancy == 0.75);
  CHECK_FALSE(a.has_rewarded_range());               // a file written before the range existed
  CHECK(f->Mode("inside")->Rewarded(1, 0) == 0.01);  // max of dist where rewarded
  CHECK(f->Mode("brake") == nullptr);
  CHECK(f->VariableIndex("speed") == 1);
  CHECK(ReadMetrics(path).feedback.has_value());
}

TEST_CASE("a metrics.h5 without the feedback group reads as not recorded", "[io][feedback]") {
  TempDir dir("nofeedback");
  const auto path = dir / "metrics.h5";
  WriteMetrics(path, TwoModeMetrics());  // as evaluations before the group wrote it
  CHECK_FALSE(ReadFeedback(path).has_value());
  CHECK_FALSE(ReadMetrics(path).feedback.has_value());
}

TEST_CASE("feedback without variables keeps no quantiles, and bad widths are refused",
          "[io][feedback]") {
  TempDir dir("feedbackvars");
  const auto path = dir / "metrics.h5";
  MetricsSummary m = TwoModeMetrics();
  Feedback f = SampleFeedback();
  f.variable_names.clear();
  for (ModeFeedback& mode : f.modes) {
    mode.quantiles.clear();
    mode.rewarded_range.clear();
  }
  f.modes[1].delta_disagreement = ModeFeedback::kNaN;
  m.feedback = f;
  WriteMetrics(path, m);
  const std::optional<Feedback> r = ReadFeedback(path);
  REQUIRE(r.has_value());
  CHECK(r->variable_names.empty());
  CHECK_FALSE(r->modes[0].has_quantiles());
  CHECK(std::isnan(r->modes[1].delta_disagreement));

  m.feedback = SampleFeedback();
  m.feedback->modes[0].quantiles.pop_back();
  CHECK(ErrorOf([&] { WriteMetrics(path, m); }) ==
        path.string() + ": feedback of mode 'approach' has 5 quantiles, expected 3 x 2");
  m.feedback = SampleFeedback();
  m.feedback->modes[1].rewarded_range.pop_back();
  CHECK(ErrorOf([&] { WriteMetrics(path, m); }) ==
        path.string() +
            ": feedback of mode 'inside' has a rewarded range of 3 values, expected 2 x 2");
}

TEST_CASE("rollouts.h5 keeps per-step variables and delta modes when recorded", "[io][feedback]") {
  TempDir dir("rolloutvars");
  const auto path = dir / "rollouts.h5";
  RolloutsInfo info;
  info.task = "point-to-disk";
  info.mode_names = {"approach", "inside"};
  info.action_dim = 1;
  info.privileged_dim = 1;
  info.variable_names = {"dist", "speed"};
  info.learned_switching = true;
  EpisodeRecord e;
  e.index = 0;
  e.actions = {0.1f, 0.2f, 0.3f};
  e.rewards = {0.0f, 1.0f, 1.0f};
  e.modes = {0, 0, 1};
  e.costs = {0.1f, 0.1f, 0.0f};
  e.privileged = {1.0f, 0.5f, 0.0f};
  e.variables = {1.0f, 0.4f, 0.5f, 0.3f, 0.0f, 0.1f};
  e.delta_modes = {0, 1, -1};
  EpisodeRecord old = e;  // written before the variables were recorded
  old.index = 1;
  old.variables.clear();
  old.delta_modes.clear();
  WriteRollouts(path, info, {e, old});

  const RolloutsReader reader(path);
  CHECK(reader.info().variable_names == info.variable_names);
  CHECK(reader.info().learned_switching);
  CHECK(reader.Read(0).variables == e.variables);
  CHECK(reader.Read(0).delta_modes == e.delta_modes);
  CHECK(reader.Read(1).variables.empty());
  CHECK(reader.Read(1).delta_modes.empty());

  e.delta_modes[0] = 2;
  CHECK(ErrorOf([&] { WriteRollouts(path, info, {e}); }) ==
        path.string() + ": episode 0: delta mode 2 outside [-1, 2)");
  e.delta_modes[0] = 0;
  e.variables.pop_back();
  CHECK(ErrorOf([&] { WriteRollouts(path, info, {e}); }) ==
        path.string() + ": episode 0: variables holds 5 values, expected 3 x 2");
}

}  // namespace
}  // namespace lemca::io
