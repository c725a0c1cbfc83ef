// The rollout kernel: every sample advanced one step at a time as float lanes (SoA), so the
// compiler vectorises the sample loops (this file is built with -O3 -fno-math-errno, and the
// kernel is cloned for AVX-512, AVX2 and baseline x86-64, picked at load time). The project
// compiles in ISO mode (-ffp-contract=off), so every clone gives bit-identical costs.
#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/planners/mppi.h"

namespace lemca::planners {
namespace {

struct KernelArgs {
  int n, steps, num_obstacles;
  float dt, v_mid, v_half, w_max, goal_x, goal_y, goal_tol;
  bool soft_on;
  const float* basis;      // (steps, kKnots)
  const float* knots;      // (kPlanDim, n)
  const float* obstacles;  // (5, M) x y reach vx vy
  float* lanes;            // (kLanes, n)
  float* costs;            // (n)
};

constexpr int kLanes = 11;

// exp(-q) for q >= 0 without libm: exp(-q / 16) by its degree-8 series, squared four times
// (relative error < 5e-5); 0 beyond q = 16.
inline float ExpNeg(float q) {
  const float y = std::min(q, 16.0f) * (1.0f / 16.0f);
  float e = 1.0f -
            y * (1.0f -
                 y * (1.0f / 2 -
                      y * (1.0f / 6 -
                           y * (1.0f / 24 -
                                y * (1.0f / 120 -
                                     y * (1.0f / 720 - y * (1.0f / 5040 - y * (1.0f / 40320))))))));
  e *= e;
  e *= e;
  e *= e;
  e *= e;
  return q < 16.0f ? e : 0.0f;
}

[[gnu::target_clones("avx512f", "avx2", "default")]] void RolloutKernel(const KernelArgs& a) {
  const int n = a.n;
  float* __restrict x = a.lanes;
  float* __restrict y = x + n;
  float* __restrict hc = y + n;  // heading (cos, sin)
  float* __restrict hs = hc + n;
  float* __restrict gmin = hs + n;
  float* __restrict prog = gmin + n;
  float* __restrict hit = prog + n;
  float* __restrict soft = hit + n;
  float* __restrict mind = soft + n;
  float* __restrict ctrl = mind + n;
  float* __restrict alive = ctrl + n;  // 1 until the rollout reaches the goal, then 0
  const float* __restrict kn = a.knots;
  // members into locals: a store through a lane pointer may not alias them.
  const float dt = a.dt, v_mid = a.v_mid, v_half = a.v_half, half_turn = 0.5f * a.dt * a.w_max;
  const float goal_x = a.goal_x, goal_y = a.goal_y, goal_tol = a.goal_tol;
  const bool soft_on = a.soft_on;
  const float inf = std::numeric_limits<float>::infinity();
#pragma GCC ivdep
  for (int s = 0; s < n; ++s) {
    x[s] = 0;
    y[s] = 0;
    hc[s] = 1;
    hs[s] = 0;
    gmin[s] = inf;
    prog[s] = 0;
    hit[s] = 0;
    soft[s] = 0;
    ctrl[s] = 0;
    alive[s] = 1;
  }
  // knot-space control effort, summed here (the cost takes its mean).
  for (int k = 0; k < kKnots; ++k) {
    const float* __restrict kv = kn + size_t(k) * n;
    const float* __restrict kw = kn + size_t(kKnots + k) * n;
#pragma GCC ivdep
    for (int s = 0; s < n; ++s) ctrl[s] += (kv[s] + 1.0f) * (kv[s] + 1.0f) + kw[s] * kw[s];
  }
  const float* __restrict v0 = kn;
  const float* __restrict v1 = kn + n;
  const float* __restrict v2 = kn + 2 * size_t(n);
  const float* __restrict v3 = kn + 3 * size_t(n);
  const float* __restrict v4 = kn + 4 * size_t(n);
  const float* __restrict v5 = kn + 5 * size_t(n);
  const float* __restrict w0 = kn + 6 * size_t(n);
  const float* __restrict w1 = kn + 7 * size_t(n);
  const float* __restrict w2 = kn + 8 * size_t(n);
  const float* __restrict w3 = kn + 9 * size_t(n);
  const float* __restrict w4 = kn + 10 * size_t(n);
  const float* __restrict w5 = kn + 11 * size_t(n);
  for (int t = 0; t < a.steps; ++t) {
    const float* b = a.basis + size_t(t) * kKnots;
    const float b0 = b[0], b1 = b[1], b2 = b[2], b3 = b[3], b4 = b[4], b5 = b[5];
// controls from the spline, the unicycle step (midpoint heading), the goal terms. A rollout
// that comes within the goal tolerance has reached the goal: C_goal is 0 and the steps after
// it add nothing (reaching ends the episode).
#pragma GCC ivdep
    for (int s = 0; s < n; ++s) {
      const float uv = std::min(
          std::max(b0 * v0[s] + b1 * v1[s] + b2 * v2[s] + b3 * v3[s] + b4 * v4[s] + b5 * v5[s],
                   -1.0f),
          1.0f);
      const float uw = std::min(
          std::max(b0 * w0[s] + b1 * w1[s] + b2 * w2[s] + b3 * w3[s] + b4 * w4[s] + b5 * w5[s],
                   -1.0f),
          1.0f);
      const float v = v_mid + v_half * uv;
      const float h = half_turn * uw;  // half the heading change, |h| <= 0.075
      const float h2 = h * h;
      const float ch = 1.0f - h2 * (0.5f - h2 * (1.0f / 24));
      const float sh = h * (1.0f - h2 * (1.0f / 6 - h2 * (1.0f / 120)));
      const float mc = hc[s] * ch - hs[s] * sh, ms = hs[s] * ch + hc[s] * sh;
      x[s] += v * dt * mc;
      y[s] += v * dt * ms;
      hc[s] = mc * ch - ms * sh;
      hs[s] = ms * ch + mc * sh;
      const float gx = x[s] - goal_x, gy = y[s] - goal_y;
      const float gd = std::sqrt(gx * gx + gy * gy);
      const float live = alive[s];
      const float next = gd <= goal_tol ? 0.0f : live;
      gmin[s] = next == 0.0f ? 0.0f : (gd < gmin[s] ? gd : gmin[s]);
      prog[s] += live * std::max(gd - goal_tol, 0.0f);
      alive[s] = next;
      mind[s] = inf;
    }
    // clearance to every obstacle at its constant-velocity position after this step.
    const float time = (t + 1) * dt;
    const int m_count = a.num_obstacles;
    for (int m = 0; m < m_count; ++m) {
      const float ox = a.obstacles[m] + time * a.obstacles[3 * m_count + m];
      const float oy = a.obstacles[m_count + m] + time * a.obstacles[4 * m_count + m];
      const float reach = a.obstacles[2 * m_count + m];
#pragma GCC ivdep
      for (int s = 0; s < n; ++s) {
        const float dx = x[s] - ox, dy = y[s] - oy;
        mind[s] = std::min(mind[s], std::sqrt(dx * dx + dy * dy) - reach);
      }
    }
    if (m_count > 0) {
#pragma GCC ivdep
      for (int s = 0; s < n; ++s) {
        hit[s] += mind[s] < 0.0f ? alive[s] : 0.0f;
        const float q = std::max(mind[s], 0.0f) * (1.0f / float(kSoftEta));
        soft[s] += soft_on ? alive[s] * ExpNeg(q * q) : 0.0f;
      }
    }
  }
  const float inv_steps = 1.0f / a.steps, inv_knots = 1.0f / kKnots;
#pragma GCC ivdep
  for (int s = 0; s < n; ++s) {
    a.costs[s] = float(kWeightHit) * hit[s] + float(kWeightSoft) * soft[s] +
                 float(kWeightGoal) * gmin[s] + float(kWeightProgress) * prog[s] * inv_steps +
                 float(kWeightControl) * ctrl[s] * inv_knots;
  }
}

}  // namespace

void RolloutCosts(const UnicycleModel& model, double horizon, const PlanningInput& input,
                  const float* knots, int n, MppiWorkspace* ws, float* costs) {
  const int steps = std::max(1, static_cast<int>(std::lround(horizon / model.dt)));
  ws->basis = SplineBasis(steps, model.dt, horizon);
  const int m_count = static_cast<int>(input.obstacles.size());
  ws->obstacles.resize(size_t(5) * m_count);
  for (int m = 0; m < m_count; ++m) {
    const DiskObstacle& o = input.obstacles[m];
    ws->obstacles[m] = o.x;
    ws->obstacles[m_count + m] = o.y;
    ws->obstacles[2 * m_count + m] = static_cast<float>(o.radius + model.agent_radius);
    ws->obstacles[3 * m_count + m] = o.vx;
    ws->obstacles[4 * m_count + m] = o.vy;
  }
  if (ws->lanes.size() < size_t(kLanes) * n) ws->lanes.resize(size_t(kLanes) * n);
  KernelArgs a;
  a.n = n;
  a.steps = steps;
  a.num_obstacles = m_count;
  a.dt = static_cast<float>(model.dt);
  a.v_mid = static_cast<float>(0.5 * (model.v_min + model.v_max));
  a.v_half = static_cast<float>(0.5 * (model.v_max - model.v_min));
  a.w_max = static_cast<float>(model.w_max);
  a.goal_x = input.goal_x;
  a.goal_y = input.goal_y;
  a.goal_tol = static_cast<float>(model.goal_tolerance);
  a.soft_on = std::hypot(input.goal_x, input.goal_y) > kSoftOffGoal;
  a.basis = ws->basis.data();
  a.knots = knots;
  a.obstacles = ws->obstacles.data();
  a.lanes = ws->lanes.data();
  a.costs = costs;
  RolloutKernel(a);
}

}  // namespace lemca::planners
