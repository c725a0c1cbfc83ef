// One network's optimizer across the MSC-PPO stages: NAdamW (engine/nn/adamw.h) driven by a
// stage clock. Each stage restarts the learning-rate schedule:
//   linear warm-up over the first `warmup` steps, the peak rate, and (when cooloff > 0) a
//   cosine cool-off to 0 over the last `cooloff` steps of the stage.
// The clock is the stage's optimizer-step counter of the net's kind (one tick per minibatch),
// so every per-mode actor follows the same schedule even when its mode had no rows in some
// minibatches (it then takes no step). Moments persist across stages.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/nn/adamw.h"
#include "engine/nn/params.h"

namespace lemca::rl {

class StagedOptimizer {
 public:
  StagedOptimizer() = default;
  StagedOptimizer(const nn::AdamConfig& config, int64_t warmup, int64_t cooloff,
                  const nn::ParamBlock& block);

  // Starts a stage of `total_steps` clock ticks (restarts the schedule).
  void BeginStage(int64_t total_steps);
  // One update at stage clock `tick` (0-based) with the block's current gradients.
  nn::AdamStats Step(int64_t tick);
  // The learning-rate factor the schedule gives at `tick` of the current stage.
  double Factor(int64_t tick) const;

 private:
  void Rebuild(const nn::LrSchedule& schedule);

  nn::AdamConfig config_;
  int64_t warmup_ = 0, cooloff_ = 0;
  nn::ParamBlock block_;
  nn::AdamW opt_;
  int64_t total_ = 0;
  int64_t cool_start_ = 0;  // first tick of the cool-off (int64 max when none)
  bool cooling_ = false;
};

}  // namespace lemca::rl
