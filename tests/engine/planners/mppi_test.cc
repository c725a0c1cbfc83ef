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

// the cost of the paper's five terms, written out step by step in double.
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
         kWeightProgress * prog / steps + kWeightControl * ctrl;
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
