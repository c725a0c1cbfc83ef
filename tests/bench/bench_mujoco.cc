// the mujoco tasks (cartpole-swingup, cup-catch, finger-spin) in the batch engine:
//   sim/mujoco_batch_engine  engine env-steps/s (a blind design: no rays; and a 60-ray design)
//                            vs a raw loop of frame_skip x mj_step per env on the same model,
//                            chunks and thread count (1 and 2), uniform random actions; the
//                            engine also runs mj_step1 after the step (kinematics of the new
//                            state), reward, privileged state, variables and the mode machine
//   sim/rayscan_rays         rays/s of the analytic scene fan vs mj_ray (360 rays from the
//                            rangefinder site over 64 random states), one thread
//   sim/mujoco_memory        bytes per environment (mjData buffer + stack), 4096 envs in MB
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "engine/core/check.h"
#include "engine/design/design_yaml.h"
#include "engine/design/validate.h"
#include "engine/sim/batch_env.h"
#include "tasks/rf-dmc/rf_dmc_env.h"
#include "tasks/task_registry.h"
#include "tests/bench/bench.h"

namespace lemca::bench {
namespace {

constexpr int kEnvs = 1024;
constexpr int kSteps = 100;  // per timed run: no episode ends inside it
constexpr int kChunk = 64;
const char* const kTasks[] = {"cartpole-swingup", "cup-catch", "finger-spin"};

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Design LoadDesign(const std::string& task, const std::string& text) {
  const TaskInfo& info = GetTaskInfo(task);
  Design design = ParseDesign("task: " + task + "\n" + text, "<bench>");
  ApplyDefaults(&design, info);
  const auto diagnostics = ValidateDesign(design, info);
  if (!diagnostics.empty()) throw Error(diagnostics.front().ToString());
  return design;
}

// uniform random actions for every step, drawn before any timing.
std::vector<float> Actions(int act_dim) {
  std::vector<float> actions(size_t(kSteps) * kEnvs * act_dim);
  Rng rng(5, 0);
  for (float& a : actions) a = static_cast<float>(rng.Uniform(-1.0, 1.0));
  return actions;
}

// seconds inside BatchEnv::Step for kSteps steps (one run).
double EngineSeconds(const TaskEnv& task, const std::string& name, const Design& design,
                     const std::vector<float>& actions) {
  BatchConfig config;
  config.num_envs = kEnvs;
  config.seed = 1;
  config.chunk_size = kChunk;
  BatchEnv env(task, GetTaskInfo(name), design, config);
  env.Reset();
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < kSteps; ++s) env.Step(&actions[size_t(s) * kEnvs * task.act_dim()]);
  return Seconds(t0);
}

// the raw loop: ctrl = action, frame_skip x mj_step, over the same chunks (one run).
double RawSeconds(const mj::MujocoTaskEnv& task, const std::vector<float>& actions) {
  const mjModel* m = task.model();
  std::vector<std::unique_ptr<EnvInstance>> envs;
  Rng rng(1, 0);
  for (int i = 0; i < kEnvs; ++i) {
    envs.push_back(task.NewInstance());
    task.Reset(envs.back().get(), &rng, true);
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < kSteps; ++s) {
    const float* a = &actions[size_t(s) * kEnvs * m->nu];
    tbb::parallel_for(0, kEnvs / kChunk, [&](int c) {
      for (int i = c * kChunk; i < (c + 1) * kChunk; ++i) {
        mjData* d = static_cast<mj::MujocoInstance*>(envs[i].get())->data;
        for (int j = 0; j < m->nu; ++j) d->ctrl[j] = a[size_t(i) * m->nu + j];
        for (int k = 0; k < task.frame_skip(); ++k) mj_step(m, d);
      }
    });
  }
  return Seconds(t0);
}

std::vector<Result> EngineVsRaw() {
  std::vector<Result> results;
  for (const char* name : kTasks) {
    const auto task = MakeTaskEnv(name);
    const auto& mt = dynamic_cast<const mj::MujocoTaskEnv&>(*task);
    const Design blind = LoadDesign(name, R"(name: blind
modes:
  dark: {sensors: []}
transitions: []
initial: [{mode: dark}]
)");
    const Design rays = LoadDesign(name, R"(name: rays60
modes:
  scan: {sensors: [{type: RayScan, quality: C, nrays: 60, history: 4}]}
transitions: []
initial: [{mode: scan}]
)");
    const std::vector<float> actions = Actions(task->act_dim());
    std::map<int, double> rate;
    for (int threads : {1, 2}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      // interleaved, best of 3 each: a shared host's load drifts between runs.
      double engine_s = 1e300, rays_s = 1e300, raw_s = 1e300;
      for (int rep = 0; rep < 3; ++rep) {
        raw_s = std::min(raw_s, RawSeconds(mt, actions));
        engine_s = std::min(engine_s, EngineSeconds(*task, name, blind, actions));
        rays_s = std::min(rays_s, EngineSeconds(*task, name, rays, actions));
      }
      const double steps = double(kEnvs) * kSteps;
      const double engine = steps / engine_s, with_rays = steps / rays_s, raw = steps / raw_s;
      rate[threads] = engine;
      Result r;
      r.notes["task"] = name;
      r.metrics["threads"] = threads;
      r.metrics["num_envs"] = kEnvs;
      r.metrics["engine_env_steps_per_s"] = engine;
      r.metrics["engine_60_rays_env_steps_per_s"] = with_rays;
      r.metrics["raw_mj_step_env_steps_per_s"] = raw;
      r.metrics["ratio_engine_vs_raw"] = engine / raw;
      r.metrics["ratio_engine_60_rays_vs_raw"] = with_rays / raw;
      results.push_back(r);
    }
    Result scaling;
    scaling.notes["task"] = name;
    scaling.metrics["engine_scaling_1_to_2"] = rate[2] / rate[1];
    results.push_back(scaling);
  }
  return results;
}

std::vector<Result> Rays() {
  std::vector<Result> results;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
  for (const char* name : kTasks) {
    const auto task = MakeTaskEnv(name);
    const auto& rf = dynamic_cast<const rfdmc::RfDmcEnv&>(*task);
    // 64 random states: resets followed by 30 random steps each.
    std::vector<std::unique_ptr<EnvInstance>> states;
    Rng rng(3, 0);
    std::vector<float> action(task->act_dim());
    for (int i = 0; i < 64; ++i) {
      states.push_back(task->NewInstance());
      task->Reset(states.back().get(), &rng, false);
      for (int t = 0; t < 30; ++t) {
        for (float& a : action) a = static_cast<float>(rng.Uniform(-1.0, 1.0));
        task->Step(states.back().get(), action.data(), &rng);
      }
    }
    std::vector<double> ranges(360);
    double sink = 0.0;
    auto time = [&](rfdmc::RayMethod method) {
      const auto scan = rf.MakeRayScan(rfdmc::kRayScanGrades[0], 360, 0.0, method);
      return BestSeconds(3, [&] {
        for (int pass = 0; pass < 20; ++pass) {
          for (const auto& s : states) {
            scan->TrueRanges(static_cast<const mj::MujocoInstance&>(*s), ranges.data());
            sink += ranges[pass % 360];
          }
        }
      });
    };
    const double rays = 20.0 * 64 * 360;
    const double analytic = rays / time(rfdmc::RayMethod::kAnalytic);
    const double ray = rays / time(rfdmc::RayMethod::kMujoco);
    Result r;
    r.notes["task"] = name;
    r.metrics["analytic_rays_per_s"] = analytic;
    r.metrics["mj_ray_rays_per_s"] = ray;
    r.metrics["ratio_analytic_vs_mj_ray"] = analytic / ray;
    r.metrics["static_geoms"] = rf.caster().num_static();
    r.metrics["posed_geoms"] = rf.caster().num_posed();
    r.metrics["checksum"] = sink;
    results.push_back(r);
  }
  return results;
}

std::vector<Result> Memory() {
  std::vector<Result> results;
  for (const char* name : kTasks) {
    const auto task = MakeTaskEnv(name);
    const auto& mt = dynamic_cast<const mj::MujocoTaskEnv&>(*task);
    Result r;
    r.notes["task"] = name;
    r.metrics["bytes_per_env"] = static_cast<double>(mt.BytesPerEnv());
    r.metrics["mb_for_4096_envs"] = 4096.0 * mt.BytesPerEnv() / (1 << 20);
    r.metrics["nstack"] = mt.model()->nstack;
    r.metrics["njmax"] = mt.model()->njmax;
    r.metrics["nconmax"] = mt.model()->nconmax;
    results.push_back(r);
  }
  return results;
}

BenchRegistrar engine_vs_raw("sim/mujoco_batch_engine", EngineVsRaw);
BenchRegistrar rays("sim/rayscan_rays", Rays);
BenchRegistrar memory("sim/mujoco_memory", Memory);

}  // namespace
}  // namespace lemca::bench
