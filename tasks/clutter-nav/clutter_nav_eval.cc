#include "tasks/clutter-nav/clutter_nav_eval.h"

#include <algorithm>
#include <cmath>

#include "engine/core/check.h"
#include "engine/planners/mppi_controller.h"
#include "tasks/clutter-nav/clutter_nav_env.h"

namespace lemca::nav {

double Percentile90(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double position = 0.9 * (values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(position));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (position - lo) * (values[hi] - values[lo]);
}

NavMetrics Summarize(const std::vector<NavEpisode>& episodes) {
  NavMetrics m;
  m.episodes = static_cast<int>(episodes.size());
  if (episodes.empty()) return m;
  std::vector<double> rates;
  double successes = 0, per_step = 0;
  for (const NavEpisode& e : episodes) {
    rates.push_back(e.collision_rate());
    successes += e.success ? 1 : 0;
    per_step += e.steps > 0 ? e.cost / e.steps : 0.0;
  }
  const double n = m.episodes;
  m.success_rate = successes / n;
  m.R_per_step_mean = per_step / n;
  // wilson score interval at z = 1.96.
  const double z = 1.96, p = m.success_rate;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n);
  m.success_ci95_lo = std::max(0.0, centre - half);
  m.success_ci95_hi = std::min(1.0, centre + half);
  m.cpt90 = Percentile90(rates);
  m.inv_cpt90 = m.cpt90 > 0 ? std::min(1.0 / m.cpt90, kInvCpt90Cap) : kInvCpt90Cap;
  return m;
}

std::vector<NavEpisode> RunNavEpisodes(BatchEnv* env, Controller* controller,
                                       std::vector<NavTrace>* traces, int track) {
  const int E = env->num_envs(), P = env->priv_dim(), V = env->num_vars();
  LEMCA_CHECK(P == kPrivDim && V == kNumVars && env->act_dim() == 2,
              "RunNavEpisodes runs clutter-nav environments");
  auto* mppi = dynamic_cast<planners::MppiController*>(controller);
  env->Reset();
  controller->Reset(*env, nullptr);
  std::vector<NavEpisode> episodes(E);
  std::vector<uint8_t> active(E, 1), done(E, 0);
  for (int e = 0; e < E; ++e) episodes[e].closest_goal_dist = env->priv()[size_t(e) * P + 4];
  if (traces != nullptr) traces->assign(E, {});
  if (mppi != nullptr) mppi->SetIdle(nullptr);
  std::vector<float> actions(size_t(E) * 2);
  std::vector<int32_t> next(E);
  int remaining = E;
  for (int t = 0; t < env->horizon() && remaining > 0; ++t) {
    controller->Act(*env, actions.data(), controller->switches_modes() ? next.data() : nullptr);
    if (traces != nullptr) {
      for (int e = 0; e < E; ++e) {
        if (!active[e]) continue;
        NavTrace& tr = (*traces)[e];
        const float* priv = env->priv().data() + size_t(e) * P;
        tr.pose.insert(tr.pose.end(), {priv[0], priv[1], std::atan2(priv[3], priv[2])});
        tr.commands.insert(tr.commands.end(), {actions[2 * e], actions[2 * e + 1]});
        tr.modes.push_back(env->modes()[e]);
        tr.detections.push_back(static_cast<int32_t>(env->vars()[size_t(e) * V + 1]));
        const auto& s = static_cast<const NavInstance&>(env->instance(e));
        if (t == 0) {
          tr.goal_x = static_cast<float>(s.goal_x);
          tr.goal_y = static_cast<float>(s.goal_y);
        }
        if (e < track) {
          if (t == 0) {
            tr.num_obstacles = static_cast<int>(s.obstacles.size());
            for (const Obstacle& o : s.obstacles) tr.dynamic.push_back(o.dynamic ? 1 : 0);
          }
          for (const Obstacle& o : s.obstacles) {
            tr.obstacles.insert(tr.obstacles.end(), {float(o.x), float(o.y), float(o.radius)});
          }
        }
      }
    }
    env->Step(actions.data(), controller->switches_modes() ? next.data() : nullptr);
    const auto term = env->terminated();
    const auto trunc = env->truncated();
    for (int e = 0; e < E; ++e) {
      done[e] = 0;
      if (!active[e]) continue;
      const float* priv = env->final_priv().data() + size_t(e) * P;
      if (traces != nullptr) {
        NavTrace& tr = (*traces)[e];
        tr.costs.push_back(env->costs()[e]);
        tr.collided.push_back(static_cast<int>(priv[7]) > episodes[e].collision_steps ? 1 : 0);
      }
      episodes[e].collision_steps = static_cast<int>(priv[7]);
      episodes[e].closest_goal_dist = std::min<double>(episodes[e].closest_goal_dist, priv[4]);
      if (term[e] || trunc[e]) {
        NavEpisode& ep = episodes[e];
        ep.success = term[e] != 0;
        ep.steps = static_cast<int>(priv[6]);
        ep.cost = env->final_cost()[e];
        ep.final_goal_dist = priv[4];
        active[e] = 0;
        done[e] = 1;
        --remaining;
      }
    }
    // the engine auto-reset the envs that ended; their next episodes are not counted.
    controller->Reset(*env, done.data());
    if (mppi != nullptr) {
      std::vector<uint8_t> idle(E);
      for (int e = 0; e < E; ++e) idle[e] = active[e] ? 0 : 1;
      mppi->SetIdle(idle.data());
    }
  }
  return episodes;
}

}  // namespace lemca::nav
