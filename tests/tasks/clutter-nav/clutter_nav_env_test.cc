// clutter-nav runtime (tasks/clutter-nav/clutter_nav_env.h): the reset distribution, the
// unicycle step, counted collisions and success, and the world-sampling failure message.
#include "tasks/clutter-nav/clutter_nav_env.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/core/check.h"
#include "tests/tasks/spec_builders.h"

using Catch::Matchers::Contains;
using namespace lemca::nav;

namespace {

NavInstance& Nav(std::unique_ptr<lemca::EnvInstance>& env) {
  return static_cast<NavInstance&>(*env);
}

}  // namespace

TEST_CASE("nav worlds follow the paper's reset distribution", "[tasks][nav][world]") {
  const ClutterNavEnv task;
  auto env = task.NewInstance();
  lemca::Rng rng(1, 2);
  int dynamic_seen = 0;
  for (int episode = 0; episode < 300; ++episode) {
    task.Reset(env.get(), &rng, false);
    const NavInstance& s = Nav(env);
    int n_static = 0, n_dynamic = 0;
    for (const Obstacle& o : s.obstacles) {
      (o.dynamic ? n_dynamic : n_static)++;
      CHECK(o.radius >= 0.3);
      CHECK(o.radius <= 2.0);
      CHECK(std::abs(o.x) <= kHalfWidth);
      CHECK(std::abs(o.y) <= kHalfWidth);
      // the start is collision-free; the goal is clear of static obstacles.
      CHECK(std::hypot(o.x - s.x, o.y - s.y) >= o.radius + kAgentRadius);
      if (!o.dynamic) CHECK(std::hypot(o.x - s.goal_x, o.y - s.goal_y) >= o.radius + kAgentRadius);
    }
    dynamic_seen += n_dynamic;
    CHECK(n_static >= 5);
    CHECK(n_static <= 20);
    CHECK(n_dynamic <= 15);
    CHECK(s.GoalDist() >= 10.0);
    CHECK(s.GoalDist() <= 15.0);
    CHECK(std::abs(s.goal_x) <= kHalfWidth);
    CHECK(std::abs(s.goal_y) <= kHalfWidth);
    CHECK(s.steps == 0);
    CHECK(s.collision_steps == 0);
  }
  CHECK(dynamic_seen > 300 * 5);  // mean 7.5 moving obstacles per world
  // same stream, same world.
  auto a = task.NewInstance(), b = task.NewInstance();
  lemca::Rng ra(9, 0), rb(9, 0);
  task.Reset(a.get(), &ra, false);
  task.Reset(b.get(), &rb, false);
  CHECK(Nav(a).x == Nav(b).x);
  CHECK(Nav(a).obstacles.size() == Nav(b).obstacles.size());
}

TEST_CASE("the nav robot is a noisy unicycle with counted collisions", "[tasks][nav][world]") {
  WorldConfig empty;
  empty.static_min = empty.static_max = 0;
  empty.dynamic_min = empty.dynamic_max = 0;
  const ClutterNavEnv task(empty);
  auto env = task.NewInstance();
  lemca::Rng rng(3);
  task.Reset(env.get(), &rng, false);
  NavInstance& s = Nav(env);
  s.x = 0;
  s.y = 0;
  s.theta = 0;
  s.goal_x = 100;
  s.goal_y = 0;
  // full speed straight ahead: 5 m/s * 0.05 s per step, noise 0.1 * 5 m/s.
  const float ahead[2] = {1.0f, 0.0f};
  double sum = 0, sq = 0;
  const int n = 400;
  for (int t = 0; t < n; ++t) {
    const double x0 = s.x;
    task.Step(env.get(), ahead, &rng);
    const double v = (s.x - x0) / kDt;
    sum += v;
    sq += v * v;
  }
  const double mean = sum / n, sd = std::sqrt(sq / n - mean * mean);
  CHECK(mean == Approx(5.0).margin(0.1));
  CHECK(sd == Approx(0.5).margin(0.08));
  CHECK(s.y == 0.0);
  // stopped (v = 0): no noise at all; turning at 3 rad/s.
  const float turn[2] = {-1.0f, 1.0f};
  const double x0 = s.x, th0 = s.theta;
  task.Step(env.get(), turn, &rng);
  CHECK(s.x == x0);
  CHECK(WrapAngle(s.theta - th0) == Approx(3.0 * kDt).margin(5 * 0.3 * kDt));

  // collisions are counted, never resolved: the robot drives through a disk.
  s.x = 0;
  s.y = 0;
  s.theta = 0;
  s.steps = 0;
  s.collision_steps = 0;
  s.obstacles = {Obstacle{1.5, 0.0, 0.5}};
  for (int t = 0; t < 20; ++t) task.Step(env.get(), ahead, &rng);
  CHECK(s.x > 4.0);               // passed through
  CHECK(s.collision_steps >= 6);  // 2 m of overlap at 0.25 m per step
  CHECK(s.collision_steps <= 10);
  float priv[kPrivDim];
  task.Privileged(*env, priv);
  CHECK(priv[6] == 20.0f);
  CHECK(priv[7] == float(s.collision_steps));

  // reaching the goal ends the episode with reward 1.
  s.obstacles.clear();
  s.goal_x = s.x + 0.2;
  s.goal_y = s.y;
  const float stop[2] = {-1.0f, 0.0f};
  const lemca::StepOut out = task.Step(env.get(), stop, &rng);
  CHECK(out.terminated);
  CHECK(out.reward == 1.0);
}

TEST_CASE("nav variables read the mode's own reading and the exact compass",
          "[tasks][nav][world]") {
  const ClutterNavEnv task;
  CHECK(task.variable_source() == lemca::VariableSource::kReadings);
  auto env = task.NewInstance();
  lemca::Rng rng(4);
  task.Reset(env.get(), &rng, false);
  NavInstance& s = Nav(env);
  s.x = 1;
  s.y = 1;
  s.theta = std::numbers::pi / 2;  // facing +y
  s.goal_x = 1;
  s.goal_y = 6;
  lemca::Mode mode;
  mode.name = "m";
  mode.sensors = {lemca::testing::Sensor("Radar", {{"R0", 8}, {"max_range", 12}, {"fov", 1.2}})};
  std::vector<float> row(4 * 69, 0.0f);  // 69 one-degree bins; one detection in bin 30
  const float hit[4] = {3.5f, 0.25f, 1.0f, -1.5f};
  std::copy(hit, hit + 4, &row[4 * 30]);
  double vars[kNumVars];
  task.ReadingVariables(*env, mode, row.data(), vars);
  CHECK(vars[0] == 3.5);
  CHECK(vars[1] == 1);
  CHECK(vars[2] == 0.25f);
  CHECK(vars[3] == 1.5);  // closing speed
  CHECK(vars[4] == Approx(5.0));
  CHECK(vars[5] == Approx(0.0).margin(1e-12));  // straight ahead
  s.goal_x = -4;
  s.goal_y = 1;
  std::fill(row.begin(), row.end(), 0.0f);
  task.ReadingVariables(*env, mode, row.data(), vars);
  CHECK(vars[0] == 12);  // nothing detected: this mode's max_range
  CHECK(vars[1] == 0);
  CHECK(vars[5] == Approx(std::numbers::pi / 2));  // to the left

  // per-episode metrics and their summary.
  CHECK(task.episode_metric_names() == std::vector<std::string>{"success", "collision_steps"});
  s.success = true;
  s.collision_steps = 4;
  double metrics[2];
  task.EpisodeMetrics(*env, metrics);
  CHECK(metrics[0] == 1);
  CHECK(metrics[1] == 4);
  const auto summary = task.SummarizeEpisodes({1, 0, 0, 10, 1, 5}, {100, 500, 50});
  REQUIRE(summary.size() == 3);
  CHECK(summary[0].first == "success_rate");
  CHECK(summary[0].second == Approx(2.0 / 3));
  CHECK(summary[2].first == "cpt90");
  CHECK(summary[2].second == Approx(0.02 + 0.8 * (0.1 - 0.02)));  // rates 0, 0.02, 0.1
  CHECK(summary[1].second == Approx(1 / summary[2].second));
}

TEST_CASE("a world that cannot be sampled collision-free is a clear error", "[tasks][nav][world]") {
  WorldConfig packed;
  packed.static_min = packed.static_max = 60;
  packed.radius_min = packed.radius_max = 6.0;
  packed.max_tries = 25;
  const ClutterNavEnv task(packed);
  auto env = task.NewInstance();
  lemca::Rng rng(1);
  CHECK_THROWS_WITH(task.Reset(env.get(), &rng, false),
                    Contains("clutter-nav: no collision-free start in 25 sampled worlds") &&
                        Contains("60-60 static") && Contains("radius 6-6 m"));
  WorldConfig inverted;
  inverted.radius_max = 0.1;
  CHECK_THROWS_WITH(ClutterNavEnv(inverted), Contains("inconsistent world configuration"));
}
