// Rollouts (paper Algorithm 1, ROLLOUT): S steps of the E environments of a BatchEnv under
// the current policy. At each t: o_t from the mode σ_t, a_t ~ π_σt(o_t), V on the privileged
// state, env step; σ_{t+1} from the design's privileged δ (stages I, II) or from the
// monitors argmax λ_σt(o_t, ā_t) (stage III, and stage II's aggregation rounds), ā_t the
// deterministic action (observation monitors) or nothing (privileged monitors). Episodes run on
// across batches; the environments auto-reset at the horizon.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/rng.h"
#include "engine/rl/policy.h"
#include "engine/sim/batch_env.h"

namespace lemca::rl {

// One batch, time-major. Observations and privileged states are stored normalised with the
// statistics the policy acted on, so the PPO ratio starts at exactly 1.
struct Rollout {
  int steps = 0, envs = 0;
  int obs_dim = 0;  // D, the nets' input width (max(W, 1))
  int raw_dim = 0;  // W, the environment's observation width
  int act_dim = 0, priv_dim = 0;
  std::vector<float> obs;           // (S, E, D) normalised o_t
  std::vector<float> raw_obs;       // (S, E, W) o_t as the env gave it
  std::vector<int32_t> modes;       // (S, E) σ_t
  std::vector<float> priv;          // (S, E, P) normalised privileged s_t
  std::vector<float> raw_priv;      // (S, E, P)
  std::vector<float> monitor_priv;  // (S, E, P) s_t as privileged monitors read it (else empty)
  std::vector<float> u;             // (S, E, A) pre-tanh action samples
  std::vector<float> actions;       // (S, E, A) a_t = tanh(u)
  // (S, E, A) tanh(mean_σt(o_t)): the deterministic action, which observation monitors read
  // in every stage (the deployed controller acts deterministically); empty otherwise.
  std::vector<float> monitor_actions;
  std::vector<float> logp;          // (S, E) log π_σt(a_t | o_t) at collection
  std::vector<float> values;        // (S + 1, E) V(s_t); row S = V(s_S)
  std::vector<float> final_values;  // (S, E) V(final s_{t+1}) where truncated
  std::vector<float> rewards;       // (S, E) training reward (task reward + shaping)
  std::vector<float> costs;         // (S, E) C(Γ(σ_t))
  std::vector<uint8_t> terminated;  // (S, E)
  std::vector<uint8_t> truncated;   // (S, E)
  std::vector<int32_t> next_modes;  // (S, E) σ_{t+1} inside the episode; -1 where it ended
  std::vector<int32_t> delta_next;  // (S, E) δ(σ_t, s_{t+1}) (= next_modes under δ); -1 ditto
  std::vector<float> advantages;    // (S, E) GAE
  std::vector<float> returns;       // (S, E) value targets

  // statistics of the batch.
  double task_reward_sum = 0.0;    // Σ task rewards (no shaping)
  double cost_sum = 0.0;           // Σ costs
  std::vector<double> mode_steps;  // (num_modes) steps spent in each mode
  int64_t rows() const { return static_cast<int64_t>(steps) * envs; }
};

struct RolloutOptions {
  bool monitors = false;  // stage III: σ_{t+1} from the monitors
  bool values = true;     // evaluate the critic and compute GAE (stages I and III)
  double gamma = 0.99;    // for GAE and shaping
  double gae_lambda = 0.95;
  double shaping_k = 0.0;  // Φ(s) = k·TaskEnv::Potential(priv) (point-to-disk: -k |x|)
};

// Collects rollouts from G groups of environments whose episodes are staggered: group g is
// advanced g·H/G steps (zero actions) before the first batch, so a batch of S << H steps mixes
// every phase of an episode instead of showing all E environments at the same step (all
// environments of one BatchEnv reset together and stay in lockstep for a fixed horizon).
// Row e of a batch is environment e of the concatenated groups. Each group's environments
// draw from (StreamKey(config.seed, g), env); actions from one stream per row.
class RolloutCollector {
 public:
  static constexpr int kGroups = 8;

  // `config.num_envs` environments in min(kGroups, num_envs) groups. The task, info and
  // design must outlive the collector.
  RolloutCollector(const TaskEnv& task, const TaskInfo& info, const Design& design,
                   const BatchConfig& config, uint64_t seed);

  // Fills `out` with `steps` steps; throws lemca::Error "NaN in <where> (...)" when an
  // observation, privileged state, reward or value is not finite.
  void Collect(const MscPolicy& policy, int steps, const RolloutOptions& options,
               const std::string& where, Rollout* out);

  int num_envs() const { return num_envs_; }
  int num_groups() const { return static_cast<int>(groups_.size()); }
  const BatchEnv& group(int g) const { return *groups_[g]; }
  int64_t env_steps() const { return env_steps_; }

 private:
  std::vector<std::unique_ptr<BatchEnv>> groups_;
  std::vector<int> first_;  // (G + 1) first row of each group
  int num_envs_ = 0;
  std::vector<Rng> action_rngs_;  // (E)
  int64_t env_steps_ = 0;
};

}  // namespace lemca::rl
