// The networks of one mode-switching controller (paper, MSC-PPO Architecture):
//   actor_σ    normalised obs (W)          -> tanh-Gaussian over [-1, 1]^A   (per mode)
//   monitor_σ  normalised obs (W) ⊕ a (A)  -> logits over the N modes        (per mode, N > 1)
//              or the normalised privileged state (P), per the task's MonitorInput
//   critic     normalised privileged (P)   -> two-hot logits, symlog support (shared)
// Observations are zero-padded to the design's widest mode W; each mode has its own running
// normaliser, the critic one for the privileged state; privileged monitors read it through
// their own copy of the critic's statistics, frozen when stage II starts. Batched inference groups
// rows by mode and runs each mode's net on fixed row chunks in parallel, so results never depend on
// the thread count.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/rng.h"
#include "engine/nn/mlp.h"
#include "engine/nn/running_norm.h"
#include "engine/nn/tanh_gaussian.h"
#include "engine/nn/two_hot.h"
#include "engine/rl/budget.h"
#include "engine/sim/task_env.h"

namespace lemca::rl {

// What the learned monitors of an MSC read (the paper's per-task setup; checkpoints record it;
// a task's default is its registry entry's msc-ppo `monitor_input`).
enum class MonitorInput {
  kObservation,  // the mode's normalised observation ⊕ the action (RF-DMC: rangefinder-based)
  kPrivileged,   // the normalised privileged state (point-to-disk: the polar state)
};

struct PolicyShape {
  int num_modes = 1;
  int obs_dim = 0;   // W (0 when every mode is blind; the nets then read one zero column)
  int act_dim = 1;   // A
  int priv_dim = 1;  // P
  MonitorInput monitor_input = MonitorInput::kObservation;
};

// "observation" / "privileged", and back; an unknown name throws lemca::Error listing both.
const char* MonitorInputName(MonitorInput input);
MonitorInput ParseMonitorInput(std::string_view name);

// Rows of each mode, ascending: groups[σ] lists the row indices whose mode is σ.
void GroupByMode(const int32_t* modes, int rows, int num_modes,
                 std::vector<std::vector<int32_t>>* groups);

class MscPolicy {
 public:
  MscPolicy() = default;
  // Fresh networks for `shape` sized by the budget, initialised from streams of `seed`.
  MscPolicy(const PolicyShape& shape, const Budget& budget, uint64_t seed);

  const PolicyShape& shape() const { return shape_; }
  int net_obs_dim() const { return net_obs_dim_; }  // max(W, 1): the actors' input width
  bool has_monitors() const { return !monitors_.empty(); }
  bool privileged_monitors() const { return shape_.monitor_input == MonitorInput::kPrivileged; }
  int monitor_in_dim() const;  // W' + A (observation) or P (privileged)

  // normalised copies: obs (rows, W) of rows in `modes` -> out (rows, net_obs_dim) with each
  // row normalised by its mode's statistics; priv (rows, P) -> out (rows, P).
  void NormalizeObs(const float* obs, const int32_t* modes, int rows, float* out) const;
  void NormalizePriv(const float* priv, int rows, float* out) const;
  // folds raw rows into the running statistics (each row into its mode's normaliser).
  void UpdateObsStats(const float* obs, const int32_t* modes, int rows);
  void UpdatePrivStats(const float* priv, int rows);
  // privileged monitors: priv (rows, P) -> out (rows, P) with the frozen monitor statistics,
  // which FreezeMonitorNorm copies from the critic's (at the start of stage II).
  void NormalizeMonitorPriv(const float* priv, int rows, float* out) const;
  void FreezeMonitorNorm() { monitor_norm_ = priv_norm_; }

  // Actions for normalised obs (rows, net_obs_dim) in `modes`. Stochastic: u (rows, A) the
  // pre-tanh sample, a = tanh(u), logp (rows); row i draws from rngs[i]. Deterministic
  // (rngs == nullptr): a = tanh(mean), u and logp untouched (may be null). `mean_a` (rows, A),
  // when given with rngs, also receives tanh(mean): what observation monitors read.
  void Act(const float* obs, const int32_t* modes, int rows, Rng* rngs, float* u, float* a,
           float* logp, float* mean_a = nullptr) const;
  // Critic values (rows) of normalised privileged rows (rows, P).
  void Values(const float* priv, int rows, float* values) const;
  // Monitor decisions: next (rows) = argmax λ_σ(x) for rows in mode σ, x = obs ⊕ a
  // (observation monitors) or mpriv (privileged: rows of NormalizeMonitorPriv).
  void NextModes(const float* obs, const float* actions, const float* mpriv, const int32_t* modes,
                 int rows, int32_t* next) const;
  // the input row (monitor_in_dim) of one row's monitor.
  void MonitorRow(const float* obs, const float* action, const float* mpriv, float* row) const;

  // the networks and statistics, for the updates and checkpoints.
  std::vector<nn::Mlp>& actors() { return actors_; }
  std::vector<nn::Mlp>& monitors() { return monitors_; }
  nn::Mlp& critic() { return critic_; }
  const std::vector<nn::Mlp>& actors() const { return actors_; }
  const std::vector<nn::Mlp>& monitors() const { return monitors_; }
  const nn::Mlp& critic() const { return critic_; }
  std::vector<nn::RunningNorm>& obs_norms() { return obs_norms_; }
  const std::vector<nn::RunningNorm>& obs_norms() const { return obs_norms_; }
  nn::RunningNorm& priv_norm() { return priv_norm_; }
  const nn::RunningNorm& priv_norm() const { return priv_norm_; }
  nn::RunningNorm& monitor_norm() { return monitor_norm_; }
  const nn::RunningNorm& monitor_norm() const { return monitor_norm_; }
  const nn::TanhGaussian& head() const { return head_; }
  const nn::TwoHot& two_hot() const { return two_hot_; }
  // width of an actor's output row: the head's 2A, then aux_dim() predicted privileged values.
  int actor_out_dim() const { return head_.out_dim() + aux_dim_; }
  // privileged values each actor also predicts (budget aux.state > 0: P; else 0).
  int aux_dim() const { return aux_dim_; }

  // True when every parameter and statistic is finite.
  bool AllFinite() const;

  // Copies another policy's weights and statistics into this one's buffers in place (the
  // optimizers bound to this policy stay valid). Shapes must match.
  void CopyWeightsFrom(const MscPolicy& other);

 private:
  PolicyShape shape_;
  int net_obs_dim_ = 1;
  nn::TanhGaussian head_;
  nn::TwoHot two_hot_;
  int aux_dim_ = 0;
  std::vector<nn::Mlp> actors_;             // (num_modes) net_obs_dim -> 2A (+ P auxiliary)
  std::vector<nn::Mlp> monitors_;           // (num_modes) net_obs_dim + A -> N; empty when N = 1
  nn::Mlp critic_;                          // P -> bins
  std::vector<nn::RunningNorm> obs_norms_;  // (num_modes) over W features
  nn::RunningNorm priv_norm_;               // over P features
  nn::RunningNorm monitor_norm_;            // over P features, frozen (privileged monitors)
};

// Initial log-std of the actors' Gaussian (before the tanh): std 0.6 in pre-tanh units.
inline constexpr double kInitialLogStd = -0.5;

}  // namespace lemca::rl
