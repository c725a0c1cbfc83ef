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

}  // namespace

RolloutCollector::RolloutCollector(BatchEnv* env, uint64_t seed) : env_(env) {
  action_rngs_.reserve(env->num_envs());
  for (int i = 0; i < env->num_envs(); ++i) action_rngs_.emplace_back(seed, kActionStream, i);
  env_->Reset();
}

void RolloutCollector::Collect(const MscPolicy& policy, int steps, const RolloutOptions& options,
                               const std::string& where, Rollout* out) {
  const int E = env_->num_envs(), W = env_->obs_dim(), A = env_->act_dim(), P = env_->priv_dim(),
            N = env_->num_modes();
  const int D = policy.net_obs_dim();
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
  Resize(&r.obs, SE * D);
  Resize(&r.raw_obs, SE * W);
  Resize(&r.modes, SE);
  Resize(&r.priv, SE * P);
  Resize(&r.raw_priv, SE * P);
  Resize(&r.u, SE * A);
  Resize(&r.actions, SE * A);
  Resize(&r.logp, SE);
  Resize(&r.values, SE + E);
  Resize(&r.final_values, SE);
  Resize(&r.rewards, SE);
  Resize(&r.costs, SE);
  Resize(&r.terminated, SE);
  Resize(&r.truncated, SE);
  Resize(&r.next_modes, SE);
  r.task_reward_sum = 0.0;
  r.cost_sum = 0.0;
  r.mode_steps.assign(N, 0.0);

  std::vector<int32_t> next(E);
  std::vector<int32_t> trunc_rows;
  std::vector<float> trunc_priv, trunc_values;
  const float k = static_cast<float>(options.shaping_k);
  const float gamma = static_cast<float>(options.gamma);

  for (int t = 0; t < steps; ++t) {
    const size_t row0 = static_cast<size_t>(t) * E;
    float* obs = r.obs.data() + row0 * D;
    float* priv = r.priv.data() + row0 * P;
    int32_t* modes = r.modes.data() + row0;
    float* actions = r.actions.data() + row0 * A;

    // o_t, σ_t and s_t as the environment holds them.
    std::copy(env_->obs().begin(), env_->obs().end(), r.raw_obs.begin() + row0 * W);
    std::copy(env_->modes().begin(), env_->modes().end(), modes);
    std::copy(env_->priv().begin(), env_->priv().end(), r.raw_priv.begin() + row0 * P);
    if (!AllFinite(r.raw_obs.data() + row0 * W, static_cast<size_t>(E) * W)) {
      throw Error("NaN in " + where + " (observation)");
    }
    if (!AllFinite(r.raw_priv.data() + row0 * P, static_cast<size_t>(E) * P)) {
      throw Error("NaN in " + where + " (privileged state)");
    }
    policy.NormalizeObs(r.raw_obs.data() + row0 * W, modes, E, obs);
    policy.NormalizePriv(r.raw_priv.data() + row0 * P, E, priv);

    // a_t ~ π_σt(o_t), V(s_t), and σ_{t+1} from the monitors in stage III.
    policy.Act(obs, modes, E, action_rngs_.data(), r.u.data() + row0 * A, actions,
               r.logp.data() + row0);
    if (options.values) policy.Values(priv, E, r.values.data() + row0);
    if (options.monitors) {
      policy.NextModes(obs, actions, modes, E, next.data());
      env_->Step(actions, next.data());
    } else {
      env_->Step(actions, nullptr);
    }
    env_steps_ += E;

    // rewards (with training-only potential shaping), costs, episode ends.
    const auto rewards = env_->rewards();
    const auto costs = env_->costs();
    const auto term = env_->terminated();
    const auto trunc = env_->truncated();
    const auto new_priv = env_->priv();
    const auto final_priv = env_->final_priv();
    trunc_rows.clear();
    for (int e = 0; e < E; ++e) {
      const size_t i = row0 + e;
      const bool done = term[e] || trunc[e];
      float reward = rewards[e];
      if (k != 0.0f) {
        const float phi = -k * r.raw_priv[i * P];
        const float phi_next = term[e] ? 0.0f : -k * (done ? final_priv[e * P] : new_priv[e * P]);
        reward += gamma * phi_next - phi;
      }
      r.rewards[i] = reward;
      r.costs[i] = costs[e];
      r.terminated[i] = term[e];
      r.truncated[i] = trunc[e];
      r.next_modes[i] = done ? -1 : env_->modes()[e];
      r.task_reward_sum += rewards[e];
      r.cost_sum += costs[e];
      r.mode_steps[modes[e]] += 1.0;
      if (trunc[e] && !term[e]) trunc_rows.push_back(e);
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
  std::vector<float> last_priv(env_->priv().begin(), env_->priv().end());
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
