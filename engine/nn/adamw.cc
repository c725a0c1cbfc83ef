// NAdamW step, global-norm clipping and the learning-rate schedule (formulas in adamw.h).
#include "engine/nn/adamw.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "engine/core/check.h"

namespace lemca::nn {

double LrSchedule::Factor(int64_t step) const {
  if (step < warmup_steps) return static_cast<double>(step + 1) / static_cast<double>(warmup_steps);
  if (cooloff_steps <= 0) return 1.0;
  const int64_t into = step - warmup_steps + 1;
  if (into >= cooloff_steps) return floor;
  const double progress = static_cast<double>(into) / static_cast<double>(cooloff_steps);
  return floor + (1.0 - floor) * 0.5 * (1.0 + std::cos(std::numbers::pi * progress));
}

AdamW::AdamW(const AdamConfig& config, const LrSchedule& schedule,
             const std::vector<ParamBlock>& blocks)
    : config_(config), schedule_(schedule) {
  if (!(config.lr >= 0.0) || !(config.beta1 >= 0.0 && config.beta1 < 1.0) ||
      !(config.beta2 >= 0.0 && config.beta2 < 1.0) || !(config.eps > 0.0) ||
      !(config.weight_decay >= 0.0)) {
    throw Error("adamw config: need lr >= 0, 0 <= beta1, beta2 < 1, eps > 0, weight_decay >= 0");
  }
  if (schedule.warmup_steps < 0 || schedule.cooloff_steps < 0 ||
      !(schedule.floor >= 0.0 && schedule.floor <= 1.0)) {
    throw Error("lr schedule: need warmup_steps, cooloff_steps >= 0 and 0 <= floor <= 1");
  }
  int64_t total = 0;
  for (const ParamBlock& b : blocks) {
    int64_t tiled = 0;
    for (const ParamSlice& s : b.slices) {
      LEMCA_CHECK(s.offset == tiled, "slice " + s.name + " does not follow the previous slice");
      tiled += s.size();
    }
    LEMCA_CHECK(tiled == static_cast<int64_t>(b.params.size()) && b.grads.size() == b.params.size(),
                "a parameter block's slices, params and grads differ in size");
    sizes_.push_back(tiled);
    total += tiled;
  }
  m_.assign(total, 0.0f);
  v_.assign(total, 0.0f);
}

void AdamW::CheckLayout(const std::vector<ParamBlock>& blocks) const {
  bool ok = blocks.size() == sizes_.size();
  for (size_t i = 0; ok && i < blocks.size(); ++i) {
    ok = static_cast<int64_t>(blocks[i].params.size()) == sizes_[i] &&
         blocks[i].grads.size() == blocks[i].params.size();
  }
  if (!ok) throw Error("adamw: Step got blocks that differ from the layout it was built with");
}

AdamStats AdamW::Step(const std::vector<ParamBlock>& blocks) {
  CheckLayout(blocks);
  AdamStats stats;

  // global norm over every block, in double.
  double sq = 0.0;
  for (const ParamBlock& b : blocks)
    for (float g : b.grads) sq += static_cast<double>(g) * g;
  stats.grad_norm = std::sqrt(sq);
  if (!std::isfinite(stats.grad_norm)) {
    throw Error("adamw: the gradient is not finite (norm " + std::to_string(stats.grad_norm) +
                ") at step " + std::to_string(step_));
  }
  if (config_.max_grad_norm > 0.0 && stats.grad_norm > config_.max_grad_norm) {
    const float scale = static_cast<float>(config_.max_grad_norm / stats.grad_norm);
    for (const ParamBlock& b : blocks)
      for (float& g : b.grads) g *= scale;
    stats.clipped = true;
  }

  // bias corrections and the scheduled rate for this step.
  const double t = static_cast<double>(step_ + 1);
  const double b1 = config_.beta1, b2 = config_.beta2;
  const double bc1 = 1.0 - std::pow(b1, t);
  const double bc1_next = 1.0 - std::pow(b1, t + 1.0);
  const double bc2 = 1.0 - std::pow(b2, t);
  stats.lr = config_.lr * schedule_.Factor(schedule_step_);
  // m̂ = cm m + cg g (nesterov) or cm m (plain).
  const float cm = static_cast<float>(config_.nesterov ? b1 / bc1_next : 1.0 / bc1);
  const float cg = static_cast<float>(config_.nesterov ? (1.0 - b1) / bc1 : 0.0);
  const float inv_bc2 = static_cast<float>(1.0 / bc2);
  // 1 - β in double first: 1.0f - 0.999f is 4.7e-5 off in relative terms.
  const float fb1 = static_cast<float>(b1), fb2 = static_cast<float>(b2);
  const float gb1 = static_cast<float>(1.0 - b1), gb2 = static_cast<float>(1.0 - b2);
  const float eps = static_cast<float>(config_.eps), lr = static_cast<float>(stats.lr);

  int64_t base = 0;
  for (const ParamBlock& b : blocks) {
    for (const ParamSlice& s : b.slices) {
      const float wd = Decays(s.kind) ? static_cast<float>(config_.weight_decay) : 0.0f;
      float* p = b.params.data() + s.offset;
      const float* g = b.grads.data() + s.offset;
      float* m = m_.data() + base + s.offset;
      float* v = v_.data() + base + s.offset;
      const int64_t n = s.size();
      for (int64_t i = 0; i < n; ++i) {
        m[i] = fb1 * m[i] + gb1 * g[i];
        v[i] = fb2 * v[i] + gb2 * g[i] * g[i];
        const float m_hat = cm * m[i] + cg * g[i];
        const float v_hat = v[i] * inv_bc2;
        p[i] -= lr * (m_hat / (std::sqrt(v_hat) + eps) + wd * p[i]);
      }
    }
    base += static_cast<int64_t>(b.params.size());
  }
  ++step_;
  ++schedule_step_;
  return stats;
}

void AdamW::Reset() {
  std::fill(m_.begin(), m_.end(), 0.0f);
  std::fill(v_.begin(), v_.end(), 0.0f);
  step_ = 0;
  schedule_step_ = 0;
}

void AdamW::set_steps(int64_t step, int64_t schedule_step) {
  LEMCA_CHECK(step >= 0 && schedule_step >= 0, "negative optimizer step");
  step_ = step;
  schedule_step_ = schedule_step;
}

}  // namespace lemca::nn
