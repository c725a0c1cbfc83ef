// batch engine throughput on point-to-disk (E = 4096, a SectorRadar mode far out and a GPS
// mode near the disk) against loops without the engine, at 1 and 2 threads:
//   raw dynamics     the bare StepPoint loop over SoA positions (one rng per env)
//   hand-coded       the same design written out by hand: dynamics, both sensors, the r
//                    threshold, zero-padded obs (what the engine's generality costs)
// Actions come from a noisy proportional controller computed outside the timed region.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "engine/core/check.h"
#include "engine/design/design_yaml.h"
#include "engine/design/validate.h"
#include "engine/sim/batch_env.h"
#include "tasks/point-to-disk/point_to_disk_env.h"
#include "tasks/point-to-disk/point_to_disk_sensors.h"
#include "tasks/task_registry.h"
#include "tests/bench/bench.h"

namespace lemca::bench {
namespace {

constexpr int kEnvs = 4096;
constexpr int kSteps = 250;  // per timed run
constexpr int kChunk = 64;

constexpr const char* kDesign = R"(task: point-to-disk
name: bench-two-mode
modes:
  far:
    sensors:
      - {type: SectorRadar, sectors: 8, bands: [0.1, 0.5], sigma_theta: 0.2}
  near:
    sensors:
      - {type: GPS, sigma_xy: 0.01, history: 2}
transitions:
  - {from: far, to: near, when: "r < 0.3"}
  - {from: near, to: far, when: "r >= 0.3"}
initial:
  - {mode: near, when: "r < 0.3"}
  - {mode: far}
)";

// u = clamp(-3 x + 0.3 n) per env, written into actions (E, 2).
void Policy(const double* x, const double* y, int stride, Rng* rng, float* actions) {
  for (int i = 0; i < kEnvs; ++i) {
    actions[2 * i] =
        static_cast<float>(std::clamp(-3.0 * x[i * stride] + 0.3 * rng->Normal(), -1.0, 1.0));
    actions[2 * i + 1] =
        static_cast<float>(std::clamp(-3.0 * y[i * stride] + 0.3 * rng->Normal(), -1.0, 1.0));
  }
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// seconds spent inside BatchEnv::Step for kSteps steps (best of 3 runs).
double EngineSeconds(const TaskEnv& task, const TaskInfo& info, const Design& design) {
  double best = 1e300;
  for (int rep = 0; rep < 3; ++rep) {
    BatchConfig config;
    config.num_envs = kEnvs;
    config.seed = 1;
    config.chunk_size = kChunk;
    BatchEnv env(task, info, design, config);
    env.Reset();
    Rng rng(5, rep);
    std::vector<float> actions(2 * kEnvs);
    double t = 0.0;
    for (int s = 0; s < kSteps; ++s) {
      Policy(&env.vars()[0], &env.vars()[1], env.num_vars(), &rng, actions.data());
      const auto t0 = std::chrono::steady_clock::now();
      env.Step(actions.data());
      t += Seconds(t0);
    }
    best = std::min(best, t);
  }
  return best;
}

// the raw dynamics loop, or (hand_coded) the design written out by hand.
double LoopSeconds(bool hand_coded) {
  double best = 1e300;
  const double two_pi = 2.0 * std::numbers::pi;
  const int horizon = PointToDiskInfo().horizon();
  for (int rep = 0; rep < 3; ++rep) {
    std::vector<double> x(kEnvs), y(kEnvs);
    std::vector<float> reward(kEnvs), obs(6 * kEnvs);
    std::vector<int32_t> mode(kEnvs), steps(kEnvs, 0);
    std::vector<Rng> dyn, sensor, reset;
    for (int i = 0; i < kEnvs; ++i) {
      dyn.emplace_back(1, i, 0);
      sensor.emplace_back(1, i, 1);
      reset.emplace_back(1, i, 2);
      const double a = two_pi * reset[i].Uniform();
      x[i] = std::cos(a);
      y[i] = std::sin(a);
    }
    const p2d::SectorRadarReader radar(8, 0.0, {0.1, 0.5}, 0.2, 0.0);
    const p2d::GpsReader gps(0.01);
    Rng rng(5, rep);
    std::vector<float> actions(2 * kEnvs);
    double t = 0.0;
    for (int s = 0; s < kSteps; ++s) {
      Policy(x.data(), y.data(), 1, &rng, actions.data());
      const auto t0 = std::chrono::steady_clock::now();
      tbb::parallel_for(0, kEnvs / kChunk, [&](int c) {
        p2d::PointInstance p;
        for (int i = c * kChunk; i < (c + 1) * kChunk; ++i) {
          reward[i] = static_cast<float>(
              p2d::StepPoint(actions[2 * i], actions[2 * i + 1], &dyn[i], &x[i], &y[i]));
          if (!hand_coded) continue;
          if (++steps[i] == horizon) {
            const double a = two_pi * reset[i].Uniform();
            x[i] = std::cos(a);
            y[i] = std::sin(a);
            steps[i] = 0;
          }
          const int next = std::hypot(x[i], y[i]) < 0.3 ? 1 : 0;
          p.x = x[i];
          p.y = y[i];
          float* row = &obs[6 * i];
          if (next == 1) {
            if (mode[i] == 1) std::copy_n(row, 2, row + 2);
            gps.Read(p, &sensor[i], row);
            if (mode[i] != 1) std::copy_n(row, 2, row + 2);
            std::fill_n(row + 4, 2, 0.0f);
          } else {
            radar.Read(p, &sensor[i], row);
          }
          mode[i] = next;
        }
      });
      t += Seconds(t0);
    }
    best = std::min(best, t);
  }
  return best;
}

std::vector<Result> EngineVsRaw() {
  const auto task = MakeTaskEnv("point-to-disk");
  const TaskInfo& info = GetTaskInfo("point-to-disk");
  Design design = ParseDesign(kDesign, "<bench>");
  ApplyDefaults(&design, info);
  const auto diagnostics = ValidateDesign(design, info);
  if (!diagnostics.empty()) throw Error(diagnostics.front().ToString());

  std::vector<Result> results;
  std::map<int, double> engine_rate;
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const double steps = double(kEnvs) * kSteps;
    const double engine = steps / EngineSeconds(*task, info, design);
    const double raw = steps / LoopSeconds(false);
    const double hand = steps / LoopSeconds(true);
    engine_rate[threads] = engine;
    Result r;
    r.metrics["threads"] = threads;
    r.metrics["num_envs"] = kEnvs;
    r.metrics["engine_env_steps_per_s"] = engine;
    r.metrics["raw_dynamics_env_steps_per_s"] = raw;
    r.metrics["hand_coded_env_steps_per_s"] = hand;
    r.metrics["ratio_engine_vs_raw"] = engine / raw;
    r.metrics["ratio_engine_vs_hand_coded"] = engine / hand;
    r.notes["design"] = "SectorRadar(8, bands 0.1 0.5, sigma_theta 0.2) far / GPS(0.01, h2) near";
    results.push_back(r);
  }
  Result scaling;
  scaling.metrics["engine_scaling_1_to_2"] = engine_rate[2] / engine_rate[1];
  results.push_back(scaling);
  return results;
}

BenchRegistrar engine_vs_raw("sim/p2d_batch_engine", EngineVsRaw);

}  // namespace
}  // namespace lemca::bench
