#include "engine/sim/batch_env.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/core/check.h"
#include "engine/design/mode_machine.h"
#include "engine/sim/mode_observation.h"

namespace lemca {
namespace {

// stream index of each per-env generator (the third StreamKey coordinate).
constexpr uint64_t kDynamicsStream = 0;
constexpr uint64_t kSensorStream = 1;
constexpr uint64_t kResetStream = 2;
constexpr uint64_t kHistoryStream = 3;

}  // namespace

BatchEnv::BatchEnv(const TaskEnv& task, const TaskInfo& info, const Design& design,
                   const BatchConfig& config)
    : task_(task),
      num_envs_(config.num_envs),
      chunk_size_(config.chunk_size),
      act_dim_(task.act_dim()),
      priv_dim_(task.priv_dim()),
      num_vars_(static_cast<int>(info.variables().size())),
      horizon_(info.horizon()),
      seed_(config.seed),
      training_(config.training),
      full_state_(config.full_state_obs),
      final_observation_(config.final_observation),
      reading_vars_(task.variable_source() == VariableSource::kReadings && !full_state_),
      metric_names_(task.episode_metric_names()) {
  num_metrics_ = static_cast<int>(metric_names_.size());
  if (num_envs_ < 1)
    throw Error("BatchEnv: num_envs must be >= 1, got " + std::to_string(num_envs_));
  if (chunk_size_ < 1) {
    throw Error("BatchEnv: chunk_size must be >= 1, got " + std::to_string(chunk_size_));
  }
  if (task.name() != info.name()) {
    throw Error("BatchEnv: runtime task '" + std::string(task.name()) +
                "' does not match task info '" + std::string(info.name()) + "'");
  }
  if (horizon_ < 1) throw Error("BatchEnv: task '" + std::string(info.name()) + "' has no horizon");
  num_chunks_ = (num_envs_ + chunk_size_ - 1) / chunk_size_;
  cost_structure_ = ResolveCostStructure(info, config.cost_structure);

  // modes: the oracle's single full-state mode, or the design's modes with sensors resolved.
  if (full_state_) {
    mode_costs_ = {0.0};
    mode_widths_ = {priv_dim_};
    mode_names_ = {"full_state"};
    obs_dim_ = priv_dim_;
  } else {
    if (!design.task.empty() && design.task != info.name()) {
      throw Error(design.path + ": design is for task '" + design.task + "', not '" +
                  std::string(info.name()) + "'");
    }
    if (design.modes.empty()) throw Error(design.path + ": design has no modes");
    for (const Mode& mode : design.modes) {
      mode_obs_.push_back(std::make_unique<ModeObservation>(task, info, mode, design.path));
      mode_costs_.push_back(info.ModeCost(mode, cost_structure_));
      mode_widths_.push_back(mode_obs_.back()->width());
      mode_names_.push_back(mode.name);
      obs_dim_ = std::max(obs_dim_, mode_widths_.back());
    }
    // one mode machine per chunk: a muparser instance is not safe to share across threads.
    modes_spec_ = design.modes;
    ModeMachine prototype(design, info);
    LEMCA_CHECK(prototype.num_modes() == num_modes(), "mode machine and design disagree");
    for (int c = 0; c < num_chunks_; ++c)
      machines_.push_back(std::make_unique<ModeMachine>(prototype));
  }

  // per-env state and streams.
  const size_t e = num_envs_;
  for (int i = 0; i < num_envs_; ++i) {
    envs_.push_back(task.NewInstance());
    dyn_rng_.emplace_back(config.seed, i, kDynamicsStream);
    sensor_rng_.emplace_back(config.seed, i, kSensorStream);
    reset_rng_.emplace_back(config.seed, i, kResetStream);
    history_rng_.emplace_back(config.seed, i, kHistoryStream);
  }
  hist_.resize(num_modes());
  if (mode_obs_.size() > 1) {
    for (size_t m = 0; m < mode_obs_.size(); ++m) {
      if (mode_obs_[m]->keeps_history()) hist_[m].assign(e * mode_widths_[m], 0.0f);
    }
  }
  action_scratch_.assign(size_t(num_chunks_) * act_dim_, 0.0f);
  obs_.assign(e * obs_dim_, 0.0f);
  priv_.assign(e * priv_dim_, 0.0f);
  final_priv_.assign(e * priv_dim_, 0.0f);
  rewards_.assign(e, 0.0f);
  costs_.assign(e, 0.0f);
  modes_.assign(e, 0);
  delta_modes_.assign(e, -1);
  episode_step_.assign(e, 0);
  terminated_.assign(e, 0);
  truncated_.assign(e, 0);
  vars_.assign(e * num_vars_, 0.0);
  episode_return_.assign(e, 0.0);
  episode_cost_.assign(e, 0.0);
  final_return_.assign(e, 0.0);
  final_cost_.assign(e, 0.0);
  final_metrics_.assign(e * num_metrics_, 0.0);
  if (final_observation_) {
    final_obs_.assign(e * obs_dim_, 0.0f);
    final_modes_.assign(e, 0);
  }
}

BatchEnv::~BatchEnv() = default;

uint64_t BatchEnv::reset_key(int i) const { return StreamKey(seed_, i, kResetStream); }

void BatchEnv::Reset() {
  tbb::parallel_for(0, num_chunks_, [&](int c) {
    ModeMachine* machine = full_state_ ? nullptr : machines_[c].get();
    const int end = std::min(num_envs_, (c + 1) * chunk_size_);
    for (int i = c * chunk_size_; i < end; ++i) {
      rewards_[i] = 0.0f;
      costs_[i] = 0.0f;
      terminated_[i] = 0;
      truncated_[i] = 0;
      final_return_[i] = 0.0;
      final_cost_[i] = 0.0;
      delta_modes_[i] = -1;
      ResetEnv(i, machine);
      std::copy_n(&priv_[size_t(i) * priv_dim_], priv_dim_, &final_priv_[size_t(i) * priv_dim_]);
      if (final_observation_) CopyFinal(i);
    }
  });
}

void BatchEnv::Step(const float* actions, const int32_t* next_modes) {
  // external transitions are checked up front so a bad mode never half-applies a step.
  if (next_modes != nullptr) {
    const int n = num_modes();
    for (int i = 0; i < num_envs_; ++i) {
      if (next_modes[i] < 0 || next_modes[i] >= n) {
        throw Error("BatchEnv::Step: next_modes[" + std::to_string(i) +
                    "] = " + std::to_string(next_modes[i]) + " is not a mode index in [0, " +
                    std::to_string(n) + ")");
      }
    }
  }
  for (size_t k = 0, n = size_t(num_envs_) * act_dim_; k < n; ++k) {
    if (!std::isfinite(actions[k])) {
      throw Error("BatchEnv::Step: action of env " + std::to_string(k / act_dim_) + " (index " +
                  std::to_string(k % act_dim_) + ") is not finite");
    }
  }
  tbb::parallel_for(0, num_chunks_, [&](int c) { StepChunk(c, actions, next_modes); });
}

void BatchEnv::StepChunk(int chunk, const float* actions, const int32_t* next_modes) {
  ModeMachine* machine = full_state_ ? nullptr : machines_[chunk].get();
  const int end = std::min(num_envs_, (chunk + 1) * chunk_size_);
  float* a = &action_scratch_[size_t(chunk) * act_dim_];
  for (int i = chunk * chunk_size_; i < end; ++i) {
    EnvInstance* env = envs_[i].get();
    const int mode = modes_[i];

    // act: clamp into the action box, step the dynamics, price the active mode.
    for (int j = 0; j < act_dim_; ++j) {
      a[j] = std::clamp(actions[size_t(i) * act_dim_ + j], -1.0f, 1.0f);
    }
    // a task error mid-episode (a MuJoCo instability) stops the run naming env and step.
    StepOut out;
    try {
      out = task_.Step(env, a, &dyn_rng_[i]);
    } catch (const Error& e) {
      throw Error("env " + std::to_string(i) + ", episode step " +
                  std::to_string(episode_step_[i] + 1) + ": " + e.what());
    }
    const double cost = mode_costs_[mode];
    rewards_[i] = static_cast<float>(out.reward);
    costs_[i] = static_cast<float>(cost);
    episode_return_[i] += out.reward;
    episode_cost_[i] += cost;
    ++episode_step_[i];
    terminated_[i] = out.terminated ? 1 : 0;
    truncated_[i] = (!out.terminated && episode_step_[i] >= horizon_) ? 1 : 0;

    task_.Privileged(*env, &final_priv_[size_t(i) * priv_dim_]);

    // episode end: keep the totals, metrics and s_{t+1}, then start the next episode in place.
    if (terminated_[i] || truncated_[i]) {
      if (num_metrics_ > 0) task_.EpisodeMetrics(*env, &final_metrics_[size_t(i) * num_metrics_]);
      final_return_[i] = episode_return_[i];
      final_cost_[i] = episode_cost_[i];
      if (final_observation_) FinalObservation(i, mode, machine, next_modes);
      delta_modes_[i] = -1;
      ResetEnv(i, machine);
      continue;
    }
    Transition(i, mode, machine, next_modes);
    if (final_observation_) CopyFinal(i);
  }
}

void BatchEnv::Transition(int i, int mode, ModeMachine* machine, const int32_t* next_modes) {
  // transition and observe s_{t+1} through the (new) mode; a task whose variables read the
  // sensors is observed through σ_t first.
  double* vars = &vars_[size_t(i) * num_vars_];
  std::copy_n(&final_priv_[size_t(i) * priv_dim_], priv_dim_, &priv_[size_t(i) * priv_dim_]);
  if (reading_vars_) {
    Observe(i, mode, false);
    ReadingVariables(i, mode);
  } else {
    task_.Variables(*envs_[i], vars);
  }
  // δ is evaluated even when the caller picks the next mode, so learned switching can be
  // labelled by the rule it imitates.
  const int delta = full_state_ ? mode : machine->Next(mode, vars);
  delta_modes_[i] = delta;
  const int next = next_modes != nullptr && !full_state_ ? next_modes[i] : delta;
  if (next < 0 || next >= num_modes()) {
    throw Error("BatchEnv::Step: transition from mode " + std::to_string(mode) + " returned " +
                std::to_string(next));
  }
  modes_[i] = next;
  ObserveStep(i, mode, next);
}

void BatchEnv::FinalObservation(int i, int mode, ModeMachine* machine, const int32_t* next_modes) {
  // the transition draws sensor and fifo noise: it reads copies of env i's two streams. What
  // else it writes (the rows of env i, its fifos, its mode) the reset that follows rewrites,
  // except the new active mode's fifo, which is overwritten before it is read again.
  const Rng sensor = sensor_rng_[i], history = history_rng_[i];
  Transition(i, mode, machine, next_modes);
  CopyFinal(i);
  sensor_rng_[i] = sensor;
  history_rng_[i] = history;
}

void BatchEnv::CopyFinal(int i) {
  std::copy_n(&obs_[size_t(i) * obs_dim_], obs_dim_, &final_obs_[size_t(i) * obs_dim_]);
  final_modes_[i] = modes_[i];
}

void BatchEnv::ObserveStep(int i, int mode, int next) {
  // a task whose variables read the sensors has pushed σ_t's reading of s_{t+1} already.
  if (next == mode && !reading_vars_) Observe(i, next, false);
  for (int m = 0; m < num_modes(); ++m) {
    if (m == next || hist_[m].empty()) continue;
    float* fifo = History(i, m);
    if (m == mode) {
      // σ_t was left: its FIFO moves out of the observation row.
      std::copy_n(&obs_[size_t(i) * obs_dim_], mode_widths_[m], fifo);
      if (reading_vars_) continue;
    }
    mode_obs_[m]->Push(*envs_[i], &history_rng_[i], fifo);
  }
  if (next == mode) return;
  if (hist_[next].empty()) {
    Observe(i, next, true);
    return;
  }
  // σ_{t+1} resumes its FIFO (readings up to s_t) and reads s_{t+1} as the active mode.
  float* row = &obs_[size_t(i) * obs_dim_];
  std::fill_n(row, obs_dim_, 0.0f);
  std::copy_n(History(i, next), mode_widths_[next], row);
  mode_obs_[next]->Push(*envs_[i], &sensor_rng_[i], row);
}

void BatchEnv::FillHistories(int i, int active) {
  for (int m = 0; m < static_cast<int>(hist_.size()); ++m) {
    if (m == active || hist_[m].empty()) continue;
    mode_obs_[m]->Enter(*envs_[i], &history_rng_[i], History(i, m), mode_widths_[m]);
  }
}

void BatchEnv::ReadingVariables(int i, int mode) {
  task_.ReadingVariables(*envs_[i], modes_spec_[mode], obs_.data() + size_t(i) * obs_dim_,
                         &vars_[size_t(i) * num_vars_]);
}

void BatchEnv::ResetEnv(int i, ModeMachine* machine) {
  EnvInstance* env = envs_[i].get();
  task_.Reset(env, &reset_rng_[i], training_);
  episode_step_[i] = 0;
  episode_return_[i] = 0.0;
  episode_cost_[i] = 0.0;
  task_.Privileged(*env, &priv_[size_t(i) * priv_dim_]);
  double* vars = &vars_[size_t(i) * num_vars_];
  if (reading_vars_) {
    // ν(s_0) reads the variables through the first mode's sensors.
    Observe(i, 0, true);
    ReadingVariables(i, 0);
  } else {
    task_.Variables(*env, vars);
  }
  int mode = 0;
  if (machine != nullptr) {
    mode = machine->Initial(vars);  // throws naming the state when no rule holds
  }
  modes_[i] = mode;
  if (!reading_vars_ || mode != 0) Observe(i, mode, true);
  FillHistories(i, mode);
}

void BatchEnv::Observe(int i, int mode, bool entered) {
  if (obs_dim_ == 0) return;
  float* row = &obs_[size_t(i) * obs_dim_];
  if (full_state_) {
    std::copy_n(&priv_[size_t(i) * priv_dim_], priv_dim_, row);
    return;
  }
  const ModeObservation& mo = *mode_obs_[mode];
  if (entered) {
    mo.Enter(*envs_[i], &sensor_rng_[i], row, obs_dim_);
  } else {
    mo.Push(*envs_[i], &sensor_rng_[i], row);
  }
}

}  // namespace lemca
