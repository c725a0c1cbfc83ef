// MPPI for a unicycle among moving disks (paper appendix clutter-nav, "MPPI Planner and
// Certainty Equivalence"). A plan is K = 6 Catmull-Rom knots per action dimension (v, omega)
// in [-1, 1], knot k at time k * horizon / (K - 1), held after the last knot; its T =
// round(horizon / dt) step controls are mapped affinely to the model's limits.
//
// One re-plan (Replan), from a warm-started nominal:
//   for i in 0 .. n_iters-1:  sigma_i = 0.8 (0.1 / 0.8)^(i / (n_iters - 1))   (0.8 when 1 iter)
//     knots_s = nominal + sigma_i n_s, n_s ~ N(0, I) (normal_batch.h), s = 1 .. n_samples - 1;
//     sample 0 is the nominal itself; each is rolled out (and its effort priced) clamped into
//     [-1, 1]
//     w_s = exp(-(cost_s - min cost) / lambda), lambda = 10
//     nominal = clamp(sum w_s knots_s / sum w_s, -1, 1)   (the mean of the unclamped knots:
//     a nominal on a limit, e.g. stopped, is not biased off it by the clamp)
// cost(tau) = 50 C_hit + 2 C_soft + 5 C_goal + 3 C_prog + 1 C_ctrl over the rollout
// p_1..p_T from the ego origin (heading 0), obstacles moving at constant velocity, priced up
// to the step t* that first comes within goal_tolerance of g (reaching ends the episode; t* =
// T + 1 when it never does):
//   C_hit  = #{t < t* : min_m d_tm < 0}     d = centre distance - agent radius - obstacle radius
//   C_soft = sum_{t < t*} exp(-(max(min_m d_tm, 0) / 0.1)^2), off when the goal is within 1 m
//   C_goal = min_t |p_t - g|, 0 when reached
//   C_prog = (1 / T) sum_t max(|p_t - g| - goal_tolerance, 0) over t < t*
//   C_ctrl = mean_k (v_k + 1)^2 + omega_k^2 over the knots (knot space)
// The paper prints C_ctrl as the sum over the knots and prices every step; both made stopping
// short of the goal a minimum (README.md, "Departures from the paper's cost").
// Rollouts run over samples as float lanes (mppi_rollout.cc); weights and means in double.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "engine/core/rng.h"
#include "engine/planners/mppi_task.h"

namespace lemca::planners {

inline constexpr int kKnots = 6;             // per action dimension
inline constexpr int kPlanDim = 2 * kKnots;  // v knots, then omega knots
inline constexpr double kSigmaStart = 0.8, kSigmaEnd = 0.1;
inline constexpr double kLambda = 10.0;
inline constexpr double kWeightHit = 50, kWeightSoft = 2, kWeightGoal = 5, kWeightProgress = 3,
                        kWeightControl = 1;
inline constexpr double kSoftEta = 0.1;      // m
inline constexpr double kSoftOffGoal = 1.0;  // m

// One mode's planner budget (the design's planner parameters).
struct MppiSettings {
  int n_samples = 256;
  int n_iters = 1;
  double horizon = 2.0;  // second
  int period = 1;        // control steps between re-plans
};

// A nominal plan: knots[d * kKnots + k] in [-1, 1] over `horizon` seconds.
struct Plan {
  std::array<float, kPlanDim> knots{};
  double horizon = 2.0;
};

// Value of one dimension's knots at time t in [0, inf) of a plan of `horizon` seconds.
double SplineValue(const float* knots, double horizon, double t);

// The plan's action (in [-1, 1]^2) t seconds after it was made.
void PlanAction(const Plan& plan, double t, float* action);

// The warm start: the old plan advanced by `elapsed` seconds, re-knotted over new_horizon.
Plan ShiftPlan(const Plan& old, double elapsed, double new_horizon);

// The per-step basis (T, kKnots) of a plan of T steps of dt: controls = basis * knots.
std::vector<float> SplineBasis(int steps, double dt, double horizon);

// Scratch buffers of rollouts; reusable across plans of any size.
struct MppiWorkspace {
  std::vector<float> basis, knots, noise, costs, lanes;  // noise: unclamped samples
  std::vector<uint64_t> bits;                            // random words of the normals
  std::vector<float> obstacles;                          // (5, M) x y reach vx vy
  std::vector<double> weights;
};

// What one re-plan did (tests and benchmarks).
struct ReplanStats {
  std::vector<double> nominal_cost;  // (n_iters) cost of the nominal entering iteration i
  double final_cost = 0;             // cost of the returned nominal
  int64_t rollout_steps = 0;         // samples x steps rolled out
};

// Scores n plans (knots (kPlanDim, n) dimension-major) of `horizon` seconds; costs (n).
void RolloutCosts(const UnicycleModel& model, double horizon, const PlanningInput& input,
                  const float* knots, int n, MppiWorkspace* ws, float* costs);

// Cost of one plan.
double PlanCost(const UnicycleModel& model, const PlanningInput& input, const Plan& plan,
                MppiWorkspace* ws);

// Refines `plan` (warm start in, new nominal out, horizon set to settings.horizon).
ReplanStats Replan(const UnicycleModel& model, const MppiSettings& settings,
                   const PlanningInput& input, Rng* rng, MppiWorkspace* ws, Plan* plan,
                   bool score_final = false);

}  // namespace lemca::planners
