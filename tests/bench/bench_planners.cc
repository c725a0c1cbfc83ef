// MPPI throughput (engine/planners/mppi.h) in rollout-steps/s (one sample advanced one step
// and scored against every obstacle), against the anchor: nav2's CPU MPPI, 1024 samples x 100
// steps in 3.36 ms on an i9-13900K = 30.5 M/s per core. The problem is a typical clutter-nav
// scan: 20 detected obstacles, 1024 samples, horizon 5 s (100 steps), one iteration.
//   kernel       RolloutCosts alone (the vectorised lanes)
//   replan       Replan: noise draws, rollouts, soft-min weights and the weighted mean
//   replan x E   64 envs re-planning in a tbb::parallel_for at 1 and 2 threads (the
//                controller's layout); scaling_1_to_2 next to core/spin_baseline's tells
//                whether the host had a second core free
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <vector>

#include "engine/core/rng.h"
#include "engine/planners/mppi.h"
#include "tests/bench/bench.h"

namespace lemca::bench {
namespace {

constexpr double kAnchorPerCore = 1024.0 * 100.0 / 3.36e-3;  // rollout-steps/s, nav2 mppi
constexpr int kSamples = 1024;
constexpr double kHorizon = 5.0;
constexpr int kObstacles = 20;
constexpr int kEnvs = 64;

planners::PlanningInput Problem(uint64_t seed) {
  Rng rng(seed);
  planners::PlanningInput input;
  input.goal_x = 11.0f;
  input.goal_y = -3.0f;
  for (int m = 0; m < kObstacles; ++m) {
    const double r = rng.Uniform(1.0, 15.0), az = rng.Uniform(-3.1, 3.1);
    input.obstacles.push_back({float(r * std::cos(az)), float(r * std::sin(az)),
                               float(rng.Uniform(0.3, 2.0)), float(rng.Normal(0, 0.5)),
                               float(rng.Normal(0, 0.5))});
  }
  return input;
}

std::vector<Result> MppiThroughput() {
  const planners::UnicycleModel model;
  const planners::MppiSettings settings{kSamples, 1, kHorizon, 1};
  const int steps = static_cast<int>(std::lround(kHorizon / model.dt));
  const double per_plan = double(kSamples) * steps;
  std::atomic<double> sink{0.0};

  // the kernel alone on one thread.
  planners::MppiWorkspace ws;
  const planners::PlanningInput input = Problem(1);
  std::vector<float> knots(size_t(planners::kPlanDim) * kSamples), costs(kSamples);
  Rng rng(2);
  for (float& k : knots) k = static_cast<float>(std::clamp(rng.Normal(0, 0.5), -1.0, 1.0));
  const int reps = 50;
  const double kernel_s = BestSeconds(3, [&] {
    for (int r = 0; r < reps; ++r) {
      planners::RolloutCosts(model, kHorizon, input, knots.data(), kSamples, &ws, costs.data());
      sink = sink + costs[r % kSamples];
    }
  });
  // whole re-plans on one thread.
  planners::Plan plan;
  const double replan_s = BestSeconds(3, [&] {
    for (int r = 0; r < reps; ++r) {
      planners::Replan(model, settings, input, &rng, &ws, &plan);
      sink = sink + plan.knots[0];
    }
  });

  // E envs re-planning in parallel, as the controller does.
  std::vector<planners::PlanningInput> inputs;
  for (int e = 0; e < kEnvs; ++e) inputs.push_back(Problem(10 + e));
  const auto parallel = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return BestSeconds(3, [&] {
      tbb::parallel_for(0, kEnvs, [&](int e) {
        thread_local planners::MppiWorkspace local;
        planners::Plan p;
        Rng stream(3, e);
        planners::Replan(model, settings, inputs[e], &stream, &local, &p);
        sink = sink + p.knots[0];
      });
    });
  };
  const double t1 = parallel(1), t2 = parallel(2);

  Result r;
  r.metrics["kernel_rollout_steps_per_s"] = reps * per_plan / kernel_s;
  r.metrics["replan_rollout_steps_per_s"] = reps * per_plan / replan_s;
  r.metrics["envs_1_thread_rollout_steps_per_s"] = kEnvs * per_plan / t1;
  r.metrics["envs_2_threads_rollout_steps_per_s"] = kEnvs * per_plan / t2;
  r.metrics["envs_2_threads_per_core"] = kEnvs * per_plan / t2 / 2;
  r.metrics["scaling_1_to_2"] = t1 / t2;
  r.metrics["anchor_per_core"] = kAnchorPerCore;
  r.metrics["replan_vs_anchor"] = (reps * per_plan / replan_s) / kAnchorPerCore;
  r.metrics["kernel_vs_anchor"] = (reps * per_plan / kernel_s) / kAnchorPerCore;
  r.notes["problem"] = "1024 samples x 100 steps, 20 obstacles, 1 iteration";
  r.notes["anchor"] = "nav2 cpu mppi 1024 x 100 in 3.36 ms on an i9-13900K (30.5 M/s/core)";
  return {r};
}

BenchRegistrar mppi("planners/mppi_rollout_steps", MppiThroughput);

}  // namespace
}  // namespace lemca::bench
