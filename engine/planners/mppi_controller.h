// The MPPI controller (engine/sim/controller.h): one MPPI planner per mode (engine/planners/
// mppi.h), the design's privileged transitions switch modes (switches_modes() = false).
//
// Per env and step: the current mode's decoder turns the env's observation row (the mode's
// latest Radar reading) and its variables (the compass) into the ego-frame problem; the env
// re-plans when its episode just started, its mode changed, or `period` steps of the mode
// have passed since the last plan. A re-plan warm-starts from the running plan shifted by the
// steps elapsed (also across a mode switch: the plan is the env's, not the mode's) and runs
// the mode's n_iters iterations; between re-plans the env follows its plan open loop.
//
// Reproducibility: env i's perturbations come from Rng(seed, i, 3, episode of env i), so the
// actions are the same whatever the thread count and the scheduling of envs.
#pragma once

#include <tbb/enumerable_thread_specific.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "engine/planners/mppi.h"
#include "engine/planners/mppi_task.h"
#include "engine/sim/controller.h"

namespace lemca::planners {

class MppiController : public Controller {
 public:
  // settings (num_modes) in the design's mode order; the decoders from task.MakeDecoder.
  MppiController(const MppiTask& task, const Design& design, std::vector<MppiSettings> settings,
                 uint64_t seed);
  // binds to the BatchEnv's task at the first Reset (it must implement MppiTask).
  MppiController(const Design& design, std::vector<MppiSettings> settings, uint64_t seed);

  void Reset(const BatchEnv& env, const uint8_t* mask) override;
  void Act(const BatchEnv& env, float* actions, int32_t* next_modes) override;
  bool switches_modes() const override { return false; }

  // Envs with idle[i] != 0 get the stop action (v = 0, omega = 0) without planning until the
  // next call (an evaluation whose episode of env i is over); nullptr = none idle.
  void SetIdle(const uint8_t* idle);

  const std::vector<MppiSettings>& settings() const { return settings_; }
  uint64_t seed() const { return seed_; }
  int64_t rollout_steps() const { return rollout_steps_.load(); }  // since construction

 private:
  struct EnvState {
    Plan plan;
    int mode = -1;  // mode of the last plan
    int since = 0;  // steps followed since the last plan
    bool planned = false;
    int64_t episode = 0;  // episodes started by this env
    Rng rng = Rng(0);
  };
  struct Scratch {
    MppiWorkspace ws;
    PlanningInput input;
  };
  void ActOne(const BatchEnv& env, int i, Scratch* scratch, float* action);
  void Bind(const MppiTask& task);

  Design design_;

  UnicycleModel model_;
  std::vector<MppiSettings> settings_;
  std::vector<std::unique_ptr<PlanningDecoder>> decoders_;  // (num_modes)
  uint64_t seed_;
  std::vector<EnvState> state_;
  std::vector<uint8_t> idle_;  // (E)
  tbb::enumerable_thread_specific<Scratch> scratch_;
  std::atomic<int64_t> rollout_steps_{0};
};

}  // namespace lemca::planners
