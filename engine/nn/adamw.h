// NAdamW: AdamW with Nesterov momentum (Optax's adamw(nesterov=True)), decoupled weight decay
// on weight matrices only, plain (Nesterov) Adam on biases and LayerNorm scales/shifts, global
// gradient-norm clipping and a warm-up / cosine cool-off learning-rate schedule. One optimizer
// may drive several networks (e.g. every per-mode actor): clipping then uses their joint norm.
// Per step, with t the step count after this update and g the clipped gradient:
//   m ← β1 m + (1 - β1) g          v ← β2 v + (1 - β2) g²
//   m̂ = β1 m / (1 - β1^(t+1)) + (1 - β1) g / (1 - β1^t)     (plain: m̂ = m / (1 - β1^t))
//   v̂ = v / (1 - β2^t)
//   p ← p - lr_s (m̂ / (√v̂ + ε) + λ p)      λ = weight_decay on kWeight slices, else 0
// lr_s = lr · schedule.Factor(s), s the number of steps since the schedule (re)started.
// Moments live in two flat float buffers (all blocks back to back) for checkpoints.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/nn/params.h"

namespace lemca::nn {

struct AdamConfig {
  double lr = 5e-4;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
  double weight_decay = 1e-4;   // on kWeight slices only
  double max_grad_norm = 10.0;  // global-norm clipping; <= 0 turns it off
  bool nesterov = true;
};

// Learning-rate factor at schedule step s (0 for the first update):
//   warm-up   s < W:           (s + 1) / W
//   cool-off  W <= s < W + C:  floor + (1 - floor) · ½ (1 + cos(π (s - W + 1) / C))
//   after:                     floor if C > 0, else 1
// W = 0 skips the warm-up; C = 0 keeps the peak after it. The first update is never 0 (Optax's
// schedules start at 0; this one starts one step in).
struct LrSchedule {
  int64_t warmup_steps = 0;
  int64_t cooloff_steps = 0;
  double floor = 0.0;  // fraction of lr reached at the end of the cool-off
  double Factor(int64_t step) const;
};

struct AdamStats {
  double grad_norm = 0.0;  // global norm before clipping
  double lr = 0.0;         // learning rate used by this step
  bool clipped = false;
};

class AdamW {
 public:
  AdamW() = default;
  // The blocks fix the layout (sizes and slice kinds) every Step must match.
  AdamW(const AdamConfig& config, const LrSchedule& schedule,
        const std::vector<ParamBlock>& blocks);

  // Clips the blocks' gradients in place (when their global norm exceeds max_grad_norm) and
  // updates their parameters. Gradients are left as they are (ZeroGrad is the caller's).
  AdamStats Step(const std::vector<ParamBlock>& blocks);

  // Restarts the learning-rate schedule (a new stage); moments and t are kept.
  void RestartSchedule() { schedule_step_ = 0; }
  // Zeroes the moments and both step counts (a fresh optimizer on the same layout).
  void Reset();

  const AdamConfig& config() const { return config_; }
  const LrSchedule& schedule() const { return schedule_; }
  int64_t num_params() const { return static_cast<int64_t>(m_.size()); }
  // Checkpoint state: first and second moments (num_params) and the two step counts.
  std::span<float> m() { return m_; }
  std::span<float> v() { return v_; }
  std::span<const float> m() const { return m_; }
  std::span<const float> v() const { return v_; }
  int64_t step() const { return step_; }
  int64_t schedule_step() const { return schedule_step_; }
  void set_steps(int64_t step, int64_t schedule_step);

 private:
  void CheckLayout(const std::vector<ParamBlock>& blocks) const;

  AdamConfig config_;
  LrSchedule schedule_;
  std::vector<int64_t> sizes_;  // (blocks) params per block
  std::vector<float> m_;        // (num_params) first moments
  std::vector<float> v_;        // (num_params) second moments
  int64_t step_ = 0;            // t: updates applied (bias correction)
  int64_t schedule_step_ = 0;   // s: updates since the schedule started
};

}  // namespace lemca::nn
