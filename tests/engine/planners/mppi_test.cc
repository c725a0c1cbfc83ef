// MPPI core (engine/planners/mppi.h): the Catmull-Rom plan, the warm-start shift, the rollout
// costs against a plain double-precision reference, and re-planning on toy problems.
#include "engine/planners/mppi.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

using namespace lemca::planners;

namespace {

Plan Constant(float v, float w, double horizon) {
  Plan plan;
  plan.horizon = horizon;
  for (int k = 0; k < kKnots; ++k) {
    plan.knots[k] = v;
    plan.knots[kKnots + k] = w;
  }
  return plan;
}

// the cost of the five terms (mppi.h, with its departures from the paper), written out step
// by step in double.
double ReferenceCost(const UnicycleModel& m, const PlanningInput& in, const Plan& plan) {
  const int steps = static_cast<int>(std::lround(plan.horizon / m.dt));
  double x = 0, y = 0, th = 0, hit = 0, soft = 0, gmin = 1e300, prog = 0;
  const bool soft_on = std::hypot(in.goal_x, in.goal_y) > kSoftOffGoal;
  for (int t = 0; t < steps; ++t) {
    const double uv = std::clamp(SplineValue(plan.knots.data(), plan.horizon, t * m.dt), -1., 1.);
    const double uw =
        std::clamp(SplineValue(plan.knots.data() + kKnots, plan.horizon, t * m.dt), -1., 1.);
    const double v = m.v_min + 0.5 * (uv + 1) * (m.v_max - m.v_min), w = m.w_max * uw;
    const double mid = th + 0.5 * w * m.dt;
    x += v * m.dt * std::cos(mid);
    y += v * m.dt * std::sin(mid);
    th += w * m.dt;
    const double gd = std::hypot(x - in.goal_x, y - in.goal_y);
    gmin = std::min(gmin, gd);
    prog += std::max(gd - m.goal_tolerance, 0.0);
    if (gd <= m.goal_tolerance) {  // reached: the rollout ends here
      gmin = 0;
      break;
    }
    if (in.obstacles.empty()) continue;
    double clear = 1e300;
    for (const DiskObstacle& o : in.obstacles) {
      const double time = (t + 1) * m.dt;
      const double d = std::hypot(x - (o.x + time * o.vx), y - (o.y + time * o.vy));
      clear = std::min(clear, d - o.radius - m.agent_radius);
    }
    hit += clear < 0 ? 1 : 0;
    if (soft_on) soft += std::exp(-std::pow(std::max(clear, 0.0) / kSoftEta, 2));
  }
  double ctrl = 0;
  for (int k = 0; k < kKnots; ++k) {
    ctrl += std::pow(plan.knots[k] + 1.0, 2) + std::pow(plan.knots[kKnots + k], 2);
  }
  return kWeightHit * hit + kWeightSoft * soft + kWeightGoal * gmin +
         kWeightProgress * prog / steps + kWeightControl * ctrl / kKnots;
}

}  // namespace

TEST_CASE("mppi plans are catmull-rom splines through their knots", "[planners][mppi]") {
  Plan plan;
  plan.horizon = 2.5;
  const float knots[kKnots] = {-1.0f, 0.5f, 0.25f, -0.5f, 1.0f, 0.0f};
  std::copy(knots, knots + kKnots, plan.knots.begin());
  for (int k = 0; k < kKnots; ++k) {
    CHECK(SplineValue(plan.knots.data(), 2.5, k * 2.5 / (kKnots - 1)) ==
          Approx(knots[k]).margin(1e-6));
  }
  CHECK(SplineValue(plan.knots.data(), 2.5, 10.0) == Approx(0.0));  // held after the last knot
  // constant knots give a constant plan (the basis is a partition of unity).
  const Plan flat = Constant(0.3f, -0.7f, 3.0);
  for (double t = 0; t < 3.0; t += 0.05) {
    float a[2];
    PlanAction(flat, t, a);
    CHECK(a[0] == Approx(0.3f).margin(1e-6));
    CHECK(a[1] == Approx(-0.7f).margin(1e-6));
  }
  const std::vector<float> basis = SplineBasis(40, 0.05, 2.0);
  for (int t = 0; t < 40; ++t) {
    double sum = 0;
    for (int k = 0; k < kKnots; ++k) sum += basis[t * kKnots + k];
    CHECK(sum == Approx(1.0).margin(1e-6));
  }
}

TEST_CASE("the warm start shifts the plan in time, also onto another horizon", "[planners][mppi]") {
  Plan plan;
  plan.horizon = 2.0;
  for (int k = 0; k < kPlanDim; ++k) plan.knots[k] = std::sin(0.7 * k);
  const Plan same = ShiftPlan(plan, 0.0, 2.0);
  for (int k = 0; k < kPlanDim; ++k) CHECK(same.knots[k] == Approx(plan.knots[k]).margin(1e-6));
  // shifted by 0.4 s onto a 5 s horizon: the new plan at time t is the old one at t + 0.4.
  const Plan shifted = ShiftPlan(plan, 0.4, 5.0);
  CHECK(shifted.horizon == 5.0);
  for (int k = 0; k < kKnots; ++k) {
    const double t = k * 5.0 / (kKnots - 1);
    CHECK(shifted.knots[k] == Approx(SplineValue(plan.knots.data(), 2.0, t + 0.4)).margin(1e-6));
  }
}

TEST_CASE("rollout costs match a double-precision reference of the five terms",
          "[planners][mppi]") {
  const UnicycleModel model;
  PlanningInput input;
  input.goal_x = 6.0f;
  input.goal_y = 2.0f;
  input.obstacles = {{3.0f, 0.4f, 0.8f, 0.0f, 0.0f},
                     {4.0f, 3.0f, 0.5f, 0.0f, -1.0f},
                     {-2.0f, 0.0f, 1.5f, 0.5f, 0.0f}};
  MppiWorkspace ws;
  lemca::Rng rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    Plan plan;
    plan.horizon = trial % 2 ? 2.0 : 3.35;
    for (float& k : plan.knots) k = static_cast<float>(rng.Uniform(-1.0, 1.0));
    const double expected = ReferenceCost(model, input, plan);
    CHECK(PlanCost(model, input, plan, &ws) == Approx(expected).epsilon(2e-3));
  }
  // driving straight through an obstacle is charged 50 per step inside it.
  PlanningInput wall;
  wall.goal_x = 10.0f;
  wall.obstacles = {{5.0f, 0.0f, 1.0f, 0.0f, 0.0f}};
  const Plan straight = Constant(1.0f, 0.0f, 2.0);
  const double through = PlanCost(model, wall, straight, &ws);
  wall.obstacles.clear();
  CHECK(through - PlanCost(model, wall, straight, &ws) > kWeightHit * 10);
}

TEST_CASE("mppi lowers the cost of its nominal plan on a toy problem", "[planners][mppi]") {
  // an obstacle between the robot and the goal (a little to the left): the nominal drives into
  // it. One iteration averages samples passing on both sides (lambda = 10 is wide against
  // their cost spread), so it takes a few warm-started re-plans; three iterations do it at once.
  const UnicycleModel model;
  PlanningInput input;
  input.goal_x = 8.0f;
  input.obstacles = {{4.0f, 0.4f, 1.0f, 0.0f, 0.0f}};
  MppiWorkspace ws;
  const Plan start = Constant(0.0f, 0.0f, 3.0);
  const double before = PlanCost(model, input, start, &ws);
  for (int iters : {1, 3, 5}) {
    Plan plan = start;
    lemca::Rng rng(11, iters);
    const MppiSettings settings{256, iters, 3.0, 1};
    const ReplanStats stats = Replan(model, settings, input, &rng, &ws, &plan, true);
    CHECK(stats.nominal_cost.size() == size_t(iters));
    CHECK(stats.nominal_cost.front() == Approx(before).epsilon(1e-6));
    CHECK(stats.rollout_steps == int64_t(256) * iters * 60);
    if (iters > 1) CHECK(stats.final_cost < 0.1 * before);
    for (float k : plan.knots) CHECK(std::abs(k) <= 1.0f);
  }
  // one iteration per re-plan, warm-started from its own output.
  Plan plan = start;
  lemca::Rng rng(3);
  const MppiSettings settings{256, 1, 3.0, 1};
  double last = before;
  for (int round = 0; round < 6; ++round)
    last = Replan(model, settings, input, &rng, &ws, &plan, true).final_cost;
  CHECK(last < 0.1 * before);
  // the refined plan passes the obstacle: no step in collision.
  const double hit_free = ReferenceCost(model, input, plan);
  CHECK(hit_free < kWeightHit);
}

TEST_CASE("mppi re-plans are reproducible from the stream", "[planners][mppi]") {
  const UnicycleModel model;
  PlanningInput input;
  input.goal_x = 3.0f;
  input.goal_y = -4.0f;
  input.obstacles = {{2.0f, -1.0f, 0.7f, 0.3f, 0.0f}};
  MppiWorkspace ws_a, ws_b;
  Plan a = Constant(0.1f, 0.2f, 2.0), b = a;
  lemca::Rng rng_a(5, 1), rng_b(5, 1);
  const MppiSettings settings{1024, 2, 2.0, 1};
  Replan(model, settings, input, &rng_a, &ws_a, &a);
  Replan(model, settings, input, &rng_b, &ws_b, &b);
  CHECK(a.knots == b.knots);
}

namespace {

// drives the unicycle of `model` without noise from the origin (heading 0) towards a fixed goal,
// re-planning every step from the shifted plan; returns the closest approach within `steps`.
double ClosedLoopClosest(const UnicycleModel& model, const MppiSettings& settings, float goal_x,
                         float goal_y, Plan plan, uint64_t seed, int steps) {
  MppiWorkspace ws;
  lemca::Rng rng(seed);
  double x = 0, y = 0, th = 0, closest = std::hypot(goal_x, goal_y);
  for (int t = 0; t < steps && closest > model.goal_tolerance; ++t) {
    PlanningInput input;  // the goal in the ego frame
    const double dx = goal_x - x, dy = goal_y - y;
    input.goal_x = static_cast<float>(std::cos(th) * dx + std::sin(th) * dy);
    input.goal_y = static_cast<float>(-std::sin(th) * dx + std::cos(th) * dy);
    if (t > 0) plan = ShiftPlan(plan, model.dt, settings.horizon);
    Replan(model, settings, input, &rng, &ws, &plan);
    float a[2];
    PlanAction(plan, 0.0, a);
    const double v = model.v_min + 0.5 * (a[0] + 1) * (model.v_max - model.v_min);
    const double w = model.w_max * a[1];
    x += v * model.dt * std::cos(th + 0.5 * w * model.dt);
    y += v * model.dt * std::sin(th + 0.5 * w * model.dt);
    th += w * model.dt;
    closest = std::min(closest, std::hypot(goal_x - x, goal_y - y));
  }
  return closest;
}

}  // namespace

TEST_CASE("a rollout ends where it reaches the goal", "[planners][mppi]") {
  // straight at 5 m/s through a goal 3.1 m ahead and on into an obstacle behind it: what the
  // plan does after reaching the goal costs nothing, as the episode ends there.
  const UnicycleModel model;
  PlanningInput input;
  input.goal_x = 3.1f;
  MppiWorkspace ws;
  const Plan straight = Constant(1.0f, 0.0f, 2.0);
  const double clear = PlanCost(model, input, straight, &ws);
  input.obstacles = {{6.0f, 0.0f, 1.0f, 0.0f, 0.0f}};
  CHECK(PlanCost(model, input, straight, &ws) == clear);
  // C_goal is 0 and C_prog counts the 11 steps before reaching (step 12 is 0.1 m from the
  // goal); C_ctrl is 4 per knot.
  double prog = 0;
  for (int t = 1; t <= 11; ++t) prog += std::max(3.1 - 0.25 * t - model.goal_tolerance, 0.0);
  CHECK(clear == Approx(kWeightProgress * prog / 40 + kWeightControl * 4.0).epsilon(1e-5));
  // a plan stopping short of the goal pays its distance.
  input.goal_x = 12.0f;
  CHECK(PlanCost(model, input, straight, &ws) > kWeightGoal * 2.0);
}

TEST_CASE("mppi reaches a goal just behind the stopped robot", "[planners][mppi]") {
  // the issue-29 scene: the robot has passed the goal and stands with it 0.43 m behind. Under
  // the paper's printed cost (effort summed over the knots, every step priced) standing still
  // was cheaper than every sampled plan; the planner must turn and reach it.
  const UnicycleModel model;
  const Plan stopped = Constant(-1.0f, 0.0f, 2.0);
  for (const MppiSettings& settings :
       {MppiSettings{256, 1, 5.0, 1}, MppiSettings{256, 3, 5.0, 1}, MppiSettings{256, 1, 2.0, 1}}) {
    for (uint64_t seed : {1, 2, 3}) {
      for (const auto& [gx, gy] : {std::pair{-0.43f, 0.0f}, std::pair{-0.3f, -0.32f}}) {
        INFO("n_iters " << settings.n_iters << " horizon " << settings.horizon << " seed " << seed
                        << " goal " << gx << " " << gy);
        CHECK(ClosedLoopClosest(model, settings, gx, gy, stopped, seed, 100) <=
              model.goal_tolerance);
      }
    }
  }
}
