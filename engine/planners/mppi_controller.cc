#include "engine/planners/mppi_controller.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <string>

#include "engine/core/check.h"
#include "engine/sim/batch_env.h"

namespace lemca::planners {
namespace {

constexpr uint64_t kPlannerStream = 3;  // after the engine's dynamics, sensor, reset streams

}  // namespace

MppiController::MppiController(const Design& design, std::vector<MppiSettings> settings,
                               uint64_t seed)
    : design_(design), settings_(std::move(settings)), seed_(seed) {
  if (settings_.size() != design.modes.size()) {
    throw Error("mppi controller: " + std::to_string(settings_.size()) + " planner settings for " +
                std::to_string(design.modes.size()) + " modes");
  }
  // a planner that samples nothing or looks no time ahead cannot plan (the design's domain
  // is narrower; this guards settings built in code).
  for (size_t m = 0; m < settings_.size(); ++m) {
    const MppiSettings& s = settings_[m];
    if (s.n_samples < 1 || s.n_iters < 1 || !(s.horizon > 0) || s.period < 1) {
      throw Error(fmt::format(
          "mppi controller: mode '{}' has n_samples {}, n_iters {}, horizon {:g} s, period {}; "
          "each must be positive",
          design.modes[m].name, s.n_samples, s.n_iters, s.horizon, s.period));
    }
  }
}

MppiController::MppiController(const MppiTask& task, const Design& design,
                               std::vector<MppiSettings> settings, uint64_t seed)
    : MppiController(design, std::move(settings), seed) {
  Bind(task);
}

void MppiController::Bind(const MppiTask& task) {
  model_ = task.model();
  decoders_.clear();
  for (const Mode& mode : design_.modes) decoders_.push_back(task.MakeDecoder(mode));
}

void MppiController::Reset(const BatchEnv& env, const uint8_t* mask) {
  if (decoders_.empty()) {
    const auto* task = dynamic_cast<const MppiTask*>(&env.task());
    if (task == nullptr) {
      throw Error("task '" + std::string(env.task().name()) +
                  "' has no MPPI planning model; an mppi controller cannot drive it");
    }
    Bind(*task);
  }
  if (state_.size() != size_t(env.num_envs())) {
    state_.assign(env.num_envs(), EnvState{});
    idle_.assign(env.num_envs(), 0);
  }
  for (int i = 0; i < env.num_envs(); ++i) {
    if (mask != nullptr && mask[i] == 0) continue;
    EnvState& s = state_[i];
    s.plan = Plan{};
    s.mode = -1;
    s.since = 0;
    s.planned = false;
    s.rng = Rng(seed_, i, kPlannerStream, s.episode++);
  }
}

void MppiController::SetIdle(const uint8_t* idle) {
  for (size_t i = 0; i < idle_.size(); ++i) idle_[i] = idle != nullptr ? idle[i] : 0;
}

void MppiController::Act(const BatchEnv& env, float* actions, int32_t* next_modes) {
  LEMCA_CHECK(state_.size() == size_t(env.num_envs()), "MppiController::Act before Reset");
  LEMCA_CHECK(env.act_dim() == 2, "the mppi controller drives two actions (v, omega)");
  LEMCA_CHECK(env.num_modes() == static_cast<int>(settings_.size()),
              "the env runs another design than the controller's");
  tbb::parallel_for(tbb::blocked_range<int>(0, env.num_envs()),
                    [&](const tbb::blocked_range<int>& r) {
                      Scratch& scratch = scratch_.local();
                      for (int i = r.begin(); i < r.end(); ++i)
                        ActOne(env, i, &scratch, actions + 2 * size_t(i));
                    });
}

void MppiController::ActOne(const BatchEnv& env, int i, Scratch* scratch, float* action) {
  if (idle_[i]) {
    action[0] = -1.0f;
    action[1] = 0.0f;
    return;
  }
  EnvState& s = state_[i];
  const int mode = env.modes()[i];
  const MppiSettings& settings = settings_[mode];
  if (!s.planned || s.mode != mode || s.since >= settings.period) {
    const int width = env.obs_dim();
    const float* row = env.obs().data() + size_t(i) * width;
    const double* vars = env.vars().data() + size_t(i) * env.num_vars();
    for (int k = 0; k < width; ++k) {
      if (!std::isfinite(row[k])) {
        throw Error("NaN in mppi controller (observation of env " + std::to_string(i) + ")");
      }
    }
    decoders_[mode]->Decode(row, vars, &scratch->input);
    // warm start: the running plan shifted by the steps it was followed.
    Plan warm = s.planned ? ShiftPlan(s.plan, s.since * model_.dt, settings.horizon) : Plan{};
    warm.horizon = settings.horizon;
    const ReplanStats stats = Replan(model_, settings, scratch->input, &s.rng, &scratch->ws, &warm);
    s.plan = warm;
    s.mode = mode;
    s.since = 0;
    s.planned = true;
    rollout_steps_ += stats.rollout_steps;
  }
  PlanAction(s.plan, s.since * model_.dt, action);
  ++s.since;
}

}  // namespace lemca::planners
