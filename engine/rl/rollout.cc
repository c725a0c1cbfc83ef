#include "engine/rl/rollout.h"

#include <algorithm>
#include <cmath>

#include "engine/core/check.h"
#include "engine/rl/gae.h"

namespace lemca::rl {
namespace {

constexpr uint64_t kActionStream = 0xAC7;

bool AllFinite(const float* x, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) return false;
  }
  return true;
}

template <typename T>
void Resize(std::vector<T>* v, size_t n) {
  v->assign(n, T{});
}

// for the buffers every step writes whole: keeps the old bytes instead of zero-filling them
// (a wide RayScan design's raw_obs is E x S x W = 1024 x 32 x 5760 floats, 755 MB a batch).
template <typename T>
void ResizeForOverwrite(std::vector<T>* v, size_t n) {
  v->resize(n);
}

}  // namespace

RolloutCollector::RolloutCollector(const TaskEnv& task, const TaskInfo& info, const Design& design,
                                   const BatchConfig& config, uint64_t seed) {
  const int E = config.num_envs;
  LEMCA_CHECK(E >= 1, "a rollout needs at least one environment");
  const int G = std::min(kGroups, E);
  first_.push_back(0);
  for (int g = 0; g < G; ++g) {
    BatchConfig c = config;
    c.num_envs = E / G + (g < E % G ? 1 : 0);
    c.seed = StreamKey(config.seed, static_cast<uint64_t>(g));
    groups_.push_back(std::make_unique<BatchEnv>(task, info, design, c));
    first_.push_back(first_.back() + c.num_envs);
  }
  num_envs_ = E;
  action_rngs_.reserve(E);
  for (int i = 0; i < E; ++i) action_rngs_.emplace_back(seed, kActionStream, i);

  // stagger the episodes: group g starts g*H/G steps into its first one.
  for (int g = 0; g < G; ++g) {
    BatchEnv& env = *groups_[g];
    env.Reset();
    const std::vector<float> zero(static_cast<size_t>(env.num_envs()) * env.act_dim(), 0.0f);
    const int skip = static_cast<int>(static_cast<int64_t>(g) * env.horizon() / G);
    for (int k = 0; k < skip; ++k) env.Step(zero.data(), nullptr);
  }
}

void RolloutCollector::Collect(const MscPolicy& policy, int steps, const RolloutOptions& options,
                               const std::string& where, Rollout* out) {
  const BatchEnv& env0 = *groups_[0];
  const int E = num_envs_, W = env0.obs_dim(), A = env0.act_dim(), P = env0.priv_dim(),
            N = env0.num_modes();
  const int D = policy.net_obs_dim();
  const int G = num_groups();
  LEMCA_CHECK(policy.shape().obs_dim == W && policy.shape().act_dim == A &&
                  policy.shape().priv_dim == P && policy.shape().num_modes == N,
              "policy shape does not match the environment");
  const size_t SE = static_cast<size_t>(steps) * E;
  Rollout& r = *out;
  r.steps = steps;
  r.envs = E;
  r.obs_dim = D;
  r.raw_dim = W;
  r.act_dim = A;
  r.priv_dim = P;
  ResizeForOverwrite(&r.obs, SE * D);
  ResizeForOverwrite(&r.raw_obs, SE * W);
  Resize(&r.modes, SE);
  ResizeForOverwrite(&r.priv, SE * P);
  ResizeForOverwrite(&r.raw_priv, SE * P);
  const bool mpriv = policy.privileged_monitors();
  Resize(&r.monitor_priv, mpriv ? SE * P : 0);
  ResizeForOverwrite(&r.u, SE * A);
  ResizeForOverwrite(&r.actions, SE * A);
  const bool mact = policy.has_monitors() && !mpriv;
  Resize(&r.monitor_actions, mact ? SE * A : 0);
  Resize(&r.logp, SE);
  Resize(&r.values, SE + E);
  Resize(&r.final_values, SE);
  Resize(&r.rewards, SE);
  Resize(&r.costs, SE);
  Resize(&r.terminated, SE);
  Resize(&r.truncated, SE);
  Resize(&r.next_modes, SE);
  Resize(&r.delta_next, SE);
  r.task_reward_sum = 0.0;
  r.cost_sum = 0.0;
  r.mode_steps.assign(N, 0.0);

  std::vector<int32_t> next(E);
  std::vector<int32_t> trunc_rows;
  std::vector<float> trunc_priv, trunc_values, final_priv(static_cast<size_t>(E) * P);
  const float k = static_cast<float>(options.shaping_k);
  const TaskEnv& task = env0.task();
  LEMCA_CHECK(k == 0.0f || task.has_potential(), "shaping needs a task potential");
  const float gamma = static_cast<float>(options.gamma);

  for (int t = 0; t < steps; ++t) {
    const size_t row0 = static_cast<size_t>(t) * E;
    float* obs = r.obs.data() + row0 * D;
    float* priv = r.priv.data() + row0 * P;
    int32_t* modes = r.modes.data() + row0;
    float* actions = r.actions.data() + row0 * A;
    float* raw_obs = r.raw_obs.data() + row0 * W;
    float* raw_priv = r.raw_priv.data() + row0 * P;

    // o_t, σ_t and s_t as the environments hold them.
    for (int g = 0; g < G; ++g) {
      const BatchEnv& env = *groups_[g];
      std::copy(env.obs().begin(), env.obs().end(), raw_obs + static_cast<size_t>(first_[g]) * W);
      std::copy(env.modes().begin(), env.modes().end(), modes + first_[g]);
      std::copy(env.priv().begin(), env.priv().end(),
                raw_priv + static_cast<size_t>(first_[g]) * P);
    }
    if (!AllFinite(raw_obs, static_cast<size_t>(E) * W)) {
      throw Error("NaN in " + where + " (observation)");
    }
    if (!AllFinite(raw_priv, static_cast<size_t>(E) * P)) {
      throw Error("NaN in " + where + " (privileged state)");
    }
    policy.NormalizeObs(raw_obs, modes, E, obs);
    policy.NormalizePriv(raw_priv, E, priv);
    float* monitor_priv = mpriv ? r.monitor_priv.data() + row0 * P : nullptr;
    if (mpriv) policy.NormalizeMonitorPriv(raw_priv, E, monitor_priv);

    // a_t ~ π_σt(o_t), V(s_t), and σ_{t+1} from the monitors in stage III.
    float* monitor_actions = mact ? r.monitor_actions.data() + row0 * A : nullptr;
    policy.Act(obs, modes, E, action_rngs_.data(), r.u.data() + row0 * A, actions,
               r.logp.data() + row0, monitor_actions);
    if (options.values) policy.Values(priv, E, r.values.data() + row0);
    if (options.monitors) {
      policy.NextModes(obs, monitor_actions, monitor_priv, modes, E, next.data());
    }
    for (int g = 0; g < G; ++g) {
      groups_[g]->Step(actions + static_cast<size_t>(first_[g]) * A,
                       options.monitors ? next.data() + first_[g] : nullptr);
    }
    env_steps_ += E;

    // rewards (with training-only potential shaping), costs, episode ends.
    trunc_rows.clear();
    for (int g = 0; g < G; ++g) {
      const BatchEnv& env = *groups_[g];
      const auto rewards = env.rewards();
      const auto costs = env.costs();
      const auto term = env.terminated();
      const auto trunc = env.truncated();
      const auto new_priv = env.priv();
      const auto fin = env.final_priv();
      const auto new_modes = env.modes();
      const auto delta = env.delta_modes();
      std::copy(fin.begin(), fin.end(), final_priv.begin() + static_cast<size_t>(first_[g]) * P);
      for (int j = 0; j < env.num_envs(); ++j) {
        const int e = first_[g] + j;
        const size_t i = row0 + e;
        const bool done = term[j] || trunc[j];
        float reward = rewards[j];
        if (k != 0.0f) {
          const float phi = k * task.Potential(raw_priv + static_cast<size_t>(e) * P);
          const float phi_next = term[j]
                                     ? 0.0f
                                     : k * task.Potential((done ? fin.data() : new_priv.data()) +
                                                          static_cast<size_t>(j) * P);
          reward += gamma * phi_next - phi;
        }
        r.rewards[i] = reward;
        r.costs[i] = costs[j];
        r.terminated[i] = term[j];
        r.truncated[i] = trunc[j];
        r.next_modes[i] = done ? -1 : new_modes[j];
        r.delta_next[i] = done ? -1 : delta[j];
        r.task_reward_sum += rewards[j];
        r.cost_sum += costs[j];
        r.mode_steps[modes[e]] += 1.0;
        if (trunc[j] && !term[j]) trunc_rows.push_back(e);
      }
    }
    if (!AllFinite(r.rewards.data() + row0, E)) throw Error("NaN in " + where + " (reward)");

    // V(final s_{t+1}) of truncated episodes, the bootstrap of their last step.
    if (options.values && !trunc_rows.empty()) {
      const int n = static_cast<int>(trunc_rows.size());
      trunc_priv.resize(static_cast<size_t>(n) * P);
      trunc_values.resize(n);
      for (int j = 0; j < n; ++j) {
        std::copy_n(final_priv.data() + static_cast<size_t>(trunc_rows[j]) * P, P,
                    trunc_priv.data() + static_cast<size_t>(j) * P);
      }
      policy.NormalizePriv(trunc_priv.data(), n, trunc_priv.data());
      policy.Values(trunc_priv.data(), n, trunc_values.data());
      for (int j = 0; j < n; ++j) r.final_values[row0 + trunc_rows[j]] = trunc_values[j];
    }
  }

  if (!options.values) return;

  // V(s_S) after the last step, then advantages.
  std::vector<float> last_priv(static_cast<size_t>(E) * P);
  for (int g = 0; g < G; ++g) {
    const auto p = groups_[g]->priv();
    std::copy(p.begin(), p.end(), last_priv.begin() + static_cast<size_t>(first_[g]) * P);
  }
  policy.NormalizePriv(last_priv.data(), E, last_priv.data());
  policy.Values(last_priv.data(), E, r.values.data() + SE);
  if (!AllFinite(r.values.data(), r.values.size())) throw Error("NaN in " + where + " (value)");

  GaeInputs in;
  in.steps = steps;
  in.envs = E;
  in.gamma = options.gamma;
  in.lambda = options.gae_lambda;
  in.rewards = r.rewards.data();
  in.values = r.values.data();
  in.final_values = r.final_values.data();
  in.terminated = r.terminated.data();
  in.truncated = r.truncated.data();
  Resize(&r.advantages, SE);
  Resize(&r.returns, SE);
  ComputeGae(in, r.advantages.data(), r.returns.data());
}

}  // namespace lemca::rl
