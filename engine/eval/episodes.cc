#include "engine/eval/episodes.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "engine/core/check.h"

namespace lemca::eval {
namespace {

double Mean(const std::vector<double>& x) {
  return x.empty() ? 0.0 : std::accumulate(x.begin(), x.end(), 0.0) / x.size();
}

double Std(const std::vector<double>& x) {
  if (x.empty()) return 0.0;
  const double m = Mean(x);
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / x.size());
}

std::vector<double> PerStep(const EpisodeStats& s) {
  std::vector<double> r(s.costs.size());
  for (size_t i = 0; i < r.size(); ++i) r[i] = s.lengths[i] > 0 ? s.costs[i] / s.lengths[i] : 0;
  return r;
}

}  // namespace

double EpisodeStats::J_mean() const { return Mean(returns); }
double EpisodeStats::J_std() const { return Std(returns); }
double EpisodeStats::R_per_step_mean() const { return Mean(PerStep(*this)); }
double EpisodeStats::R_per_step_std() const { return Std(PerStep(*this)); }
double EpisodeStats::R_per_episode_mean() const { return Mean(costs); }

std::vector<double> EpisodeStats::occupancy() const {
  const double total = std::accumulate(mode_steps.begin(), mode_steps.end(), 0.0);
  std::vector<double> occ(mode_steps.size(), 0.0);
  for (size_t m = 0; m < occ.size(); ++m) occ[m] = total > 0 ? mode_steps[m] / total : 0.0;
  return occ;
}

void EpisodeStats::Append(const EpisodeStats& other) {
  returns.insert(returns.end(), other.returns.begin(), other.returns.end());
  costs.insert(costs.end(), other.costs.begin(), other.costs.end());
  lengths.insert(lengths.end(), other.lengths.begin(), other.lengths.end());
  metrics.insert(metrics.end(), other.metrics.begin(), other.metrics.end());
  if (mode_steps.size() < other.mode_steps.size()) mode_steps.resize(other.mode_steps.size());
  for (size_t m = 0; m < other.mode_steps.size(); ++m) mode_steps[m] += other.mode_steps[m];
}

EpisodeStats RunEpisodes(BatchEnv* env, Controller* controller, const char* where,
                         EpisodeRecording* recording) {
  const int E = env->num_envs(), W = env->obs_dim(), A = env->act_dim(), P = env->priv_dim(),
            N = env->num_modes();
  const int M = static_cast<int>(env->episode_metric_names().size());
  const int V = env->num_vars();
  env->Reset();
  controller->Reset(*env, nullptr);

  EpisodeStats stats;
  stats.returns.assign(E, 0.0);
  stats.costs.assign(E, 0.0);
  stats.lengths.assign(E, 0.0);
  stats.mode_steps.assign(N, 0.0);
  stats.metrics.assign(static_cast<size_t>(E) * M, 0.0);
  std::vector<uint8_t> active(E, 1);
  if (recording != nullptr) {
    recording->episodes.assign(E, {});
    for (int e = 0; e < E; ++e) {
      auto& ep = recording->episodes[e];
      ep.index = recording->first_index + e;
      ep.seed = recording->seed;
      ep.reset_key = env->reset_key(e);
      ep.actions.reserve(static_cast<size_t>(env->horizon()) * A);
      ep.privileged.reserve(static_cast<size_t>(env->horizon()) * P);
      ep.variables.reserve(static_cast<size_t>(env->horizon()) * V);
    }
    recording->learned_switching = controller->switches_modes();
  }

  std::vector<float> actions(static_cast<size_t>(E) * A);
  std::vector<int32_t> modes(E), next(E);
  std::vector<uint8_t> ended(E);  // envs whose episode ended in this step
  int remaining = E;
  for (int t = 0; t < env->horizon() && remaining > 0; ++t) {
    const auto raw = env->obs();
    const auto priv = env->priv();
    const auto vars = env->vars();
    std::copy(env->modes().begin(), env->modes().end(), modes.begin());
    for (float v : raw) {
      if (!std::isfinite(v)) throw Error(std::string("NaN in ") + where + " (observation)");
    }
    controller->Act(*env, actions.data(), next.data());
    for (float v : actions) {
      if (!std::isfinite(v)) throw Error(std::string("NaN in ") + where + " (action)");
    }

    // record the step's inputs before the env moves on.
    if (recording != nullptr) {
      for (int e = 0; e < E; ++e) {
        if (!active[e]) continue;
        auto& ep = recording->episodes[e];
        ep.actions.insert(ep.actions.end(), actions.begin() + e * A, actions.begin() + (e + 1) * A);
        ep.privileged.insert(ep.privileged.end(), priv.begin() + e * P, priv.begin() + (e + 1) * P);
        ep.modes.push_back(modes[e]);
        for (int v = 0; v < V; ++v) ep.variables.push_back(static_cast<float>(vars[e * V + v]));
        if (e < recording->keep_observations) {
          ep.observations.insert(ep.observations.end(), raw.begin() + e * W,
                                 raw.begin() + (e + 1) * W);
        }
      }
    }

    env->Step(actions.data(), controller->switches_modes() ? next.data() : nullptr);

    const auto rewards = env->rewards();
    const auto costs = env->costs();
    const auto term = env->terminated();
    const auto trunc = env->truncated();
    const auto final_metrics = env->final_metrics();
    const auto delta = env->delta_modes();
    const bool final_obs = recording != nullptr && env->keeps_final_observation();
    std::fill(ended.begin(), ended.end(), 0);
    for (int e = 0; e < E; ++e) {
      if (!active[e]) continue;
      stats.returns[e] += rewards[e];
      stats.costs[e] += costs[e];
      stats.lengths[e] += 1.0;
      stats.mode_steps[modes[e]] += 1.0;
      if (recording != nullptr) {
        auto& ep = recording->episodes[e];
        ep.rewards.push_back(rewards[e]);
        ep.costs.push_back(costs[e]);
        ep.delta_modes.push_back(delta[e]);
      }
      if (term[e] || trunc[e]) {
        active[e] = 0;
        ended[e] = 1;
        --remaining;
        std::copy_n(final_metrics.begin() + static_cast<size_t>(e) * M, M,
                    stats.metrics.begin() + static_cast<size_t>(e) * M);
        if (recording != nullptr) {
          auto& ep = recording->episodes[e];
          ep.terminated = term[e] != 0;
          ep.truncated = trunc[e] != 0 && !term[e];
        }
        if (final_obs) {
          // o_T, σ_T and s_T, built before the auto-reset.
          auto& ep = recording->episodes[e];
          const auto fo = env->final_obs();
          const auto fp = env->final_priv();
          if (e < recording->keep_observations) {
            ep.final_observation.assign(fo.begin() + e * W, fo.begin() + (e + 1) * W);
          }
          ep.final_mode = env->final_modes()[e];
          ep.final_privileged.assign(fp.begin() + e * P, fp.begin() + (e + 1) * P);
        }
      }
    }
    // the auto-reset envs start over; the controller forgets their episode.
    if (remaining > 0) controller->Reset(*env, ended.data());
  }
  if (recording != nullptr) {
    for (int e = 0; e < E; ++e) {
      auto& ep = recording->episodes[e];
      ep.episode_return = stats.returns[e];
      ep.total_cost = stats.costs[e];
    }
  }
  return stats;
}

}  // namespace lemca::eval
