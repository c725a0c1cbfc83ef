#include "engine/planners/mppi.h"

#include <algorithm>
#include <cmath>

#include "engine/core/check.h"
#include "engine/planners/normal_batch.h"

namespace lemca::planners {
namespace {

// uniform catmull-rom weights of (p_{j-1}, p_j, p_{j+1}, p_{j+2}) at u in [0, 1].
void CatmullRomWeights(double u, double* w) {
  const double u2 = u * u, u3 = u2 * u;
  w[0] = 0.5 * (-u + 2 * u2 - u3);
  w[1] = 0.5 * (2 - 5 * u2 + 3 * u3);
  w[2] = 0.5 * (u + 4 * u2 - 3 * u3);
  w[3] = 0.5 * (-u2 + u3);
}

// the knot weights (kKnots) at time t of a plan of `horizon` seconds; end knots repeated.
void KnotWeights(double horizon, double t, double* weights) {
  std::fill(weights, weights + kKnots, 0.0);
  const double spacing = horizon / (kKnots - 1);
  const double s = t / spacing;
  if (!(s < kKnots - 1)) {
    weights[kKnots - 1] = 1.0;
    return;
  }
  const int j = std::max(0, static_cast<int>(std::floor(s)));
  double w[4];
  CatmullRomWeights(s - j, w);
  for (int q = 0; q < 4; ++q) {
    const int k = std::clamp(j - 1 + q, 0, kKnots - 1);
    weights[k] += w[q];
  }
}

}  // namespace

double SplineValue(const float* knots, double horizon, double t) {
  double w[kKnots];
  KnotWeights(horizon, t, w);
  double v = 0.0;
  for (int k = 0; k < kKnots; ++k) v += w[k] * knots[k];
  return v;
}

void PlanAction(const Plan& plan, double t, float* action) {
  for (int d = 0; d < 2; ++d) {
    const double v = SplineValue(plan.knots.data() + d * kKnots, plan.horizon, t);
    action[d] = static_cast<float>(std::clamp(v, -1.0, 1.0));
  }
}

Plan ShiftPlan(const Plan& old, double elapsed, double new_horizon) {
  Plan plan;
  plan.horizon = new_horizon;
  for (int d = 0; d < 2; ++d) {
    for (int k = 0; k < kKnots; ++k) {
      const double t = elapsed + k * new_horizon / (kKnots - 1);
      const double v = SplineValue(old.knots.data() + d * kKnots, old.horizon, t);
      plan.knots[d * kKnots + k] = static_cast<float>(std::clamp(v, -1.0, 1.0));
    }
  }
  return plan;
}

std::vector<float> SplineBasis(int steps, double dt, double horizon) {
  std::vector<float> basis(size_t(steps) * kKnots);
  double w[kKnots];
  for (int t = 0; t < steps; ++t) {
    KnotWeights(horizon, t * dt, w);
    for (int k = 0; k < kKnots; ++k) basis[size_t(t) * kKnots + k] = static_cast<float>(w[k]);
  }
  return basis;
}

double PlanCost(const UnicycleModel& model, const PlanningInput& input, const Plan& plan,
                MppiWorkspace* ws) {
  float cost = 0.0f;
  RolloutCosts(model, plan.horizon, input, plan.knots.data(), 1, ws, &cost);
  return cost;
}

ReplanStats Replan(const UnicycleModel& model, const MppiSettings& settings,
                   const PlanningInput& input, Rng* rng, MppiWorkspace* ws, Plan* plan,
                   bool score_final) {
  LEMCA_CHECK(settings.n_samples >= 1 && settings.n_iters >= 1 && settings.horizon > 0,
              "mppi settings out of domain");
  const int n = settings.n_samples;
  const int steps = std::max(1, static_cast<int>(std::lround(settings.horizon / model.dt)));
  plan->horizon = settings.horizon;
  ws->knots.resize(size_t(kPlanDim) * n);
  ws->noise.resize(size_t(kPlanDim) * n);
  ws->costs.resize(n);
  ws->weights.resize(n);
  ReplanStats stats;
  for (int i = 0; i < settings.n_iters; ++i) {
    const double sigma =
        settings.n_iters == 1
            ? kSigmaStart
            : kSigmaStart * std::pow(kSigmaEnd / kSigmaStart, double(i) / (settings.n_iters - 1));
    // sample 0 is the nominal; the others perturb every knot. Rollouts see the knots clamped
    // into [-1, 1]; the mean is taken over the unclamped ones (clamped samples would bias a
    // nominal on a limit, e.g. stopped, away from it).
    FillNormals(rng, kPlanDim * n, &ws->bits, ws->noise.data());
    for (int j = 0; j < kPlanDim; ++j) {
      float* raw = &ws->noise[size_t(j) * n];
      float* clamped = &ws->knots[size_t(j) * n];
      const float nominal = plan->knots[j], scale = static_cast<float>(sigma);
      raw[0] = nominal;
      clamped[0] = nominal;
      for (int s = 1; s < n; ++s) {
        raw[s] = nominal + scale * raw[s];
        clamped[s] = std::clamp(raw[s], -1.0f, 1.0f);
      }
    }
    RolloutCosts(model, settings.horizon, input, ws->knots.data(), n, ws, ws->costs.data());
    stats.nominal_cost.push_back(ws->costs[0]);
    stats.rollout_steps += int64_t(n) * steps;
    // soft-min weights and the weighted mean of the sampled knots.
    double lowest = ws->costs[0];
    for (int s = 0; s < n; ++s) {
      if (!std::isfinite(ws->costs[s])) throw Error("NaN in mppi (rollout cost)");
      lowest = std::min(lowest, double(ws->costs[s]));
    }
    double total = 0.0;
    for (int s = 0; s < n; ++s) {
      ws->weights[s] = std::exp(-(ws->costs[s] - lowest) / kLambda);
      total += ws->weights[s];
    }
    for (int j = 0; j < kPlanDim; ++j) {
      const float* row = &ws->noise[size_t(j) * n];
      double mean = 0.0;
      for (int s = 0; s < n; ++s) mean += ws->weights[s] * row[s];
      plan->knots[j] = static_cast<float>(std::clamp(mean / total, -1.0, 1.0));
    }
  }
  if (score_final) stats.final_cost = PlanCost(model, input, *plan, ws);
  return stats;
}

}  // namespace lemca::planners
