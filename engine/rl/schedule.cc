#include "engine/rl/schedule.h"

#include <algorithm>
#include <limits>

namespace lemca::rl {

StagedOptimizer::StagedOptimizer(const nn::AdamConfig& config, int64_t warmup, int64_t cooloff,
                                 const nn::ParamBlock& block)
    : config_(config), warmup_(warmup), cooloff_(cooloff), block_(block) {
  opt_ = nn::AdamW(config_, nn::LrSchedule{warmup_, 0, 0.0}, {block_});
}

void StagedOptimizer::Rebuild(const nn::LrSchedule& schedule) {
  // a fresh optimizer with the new schedule that keeps the moments and the step count.
  nn::AdamW next(config_, schedule, {block_});
  std::copy(opt_.m().begin(), opt_.m().end(), next.m().begin());
  std::copy(opt_.v().begin(), opt_.v().end(), next.v().begin());
  next.set_steps(opt_.step(), 0);
  opt_ = std::move(next);
}

void StagedOptimizer::BeginStage(int64_t total_steps) {
  total_ = total_steps;
  cool_start_ =
      cooloff_ > 0 ? std::max(warmup_, total_ - cooloff_) : std::numeric_limits<int64_t>::max();
  if (cooling_ || opt_.schedule().warmup_steps != warmup_) {
    Rebuild(nn::LrSchedule{warmup_, 0, 0.0});
  }
  cooling_ = false;
  opt_.RestartSchedule();
}

double StagedOptimizer::Factor(int64_t tick) const {
  if (tick < cool_start_) return nn::LrSchedule{warmup_, 0, 0.0}.Factor(tick);
  // the cosine runs one step past the stage so its last update is small but not zero.
  return nn::LrSchedule{0, total_ - cool_start_ + 1, 0.0}.Factor(tick - cool_start_);
}

nn::AdamStats StagedOptimizer::Step(int64_t tick) {
  if (!cooling_ && tick >= cool_start_) {
    Rebuild(nn::LrSchedule{0, total_ - cool_start_ + 1, 0.0});
    cooling_ = true;
  }
  opt_.set_steps(opt_.step(), cooling_ ? tick - cool_start_ : tick);
  return opt_.Step({block_});
}

}  // namespace lemca::rl
