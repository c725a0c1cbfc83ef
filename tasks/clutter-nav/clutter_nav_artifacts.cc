#include "tasks/clutter-nav/clutter_nav_artifacts.h"

#include <chrono>
#include <cmath>

#include "engine/core/check.h"
#include "engine/io/artifacts.h"
#include "engine/sim/batch_env.h"
#include "tasks/clutter-nav/clutter_nav_info.h"

namespace lemca::nav {

NavEvaluation EvaluateNav(const ClutterNavEnv& task, const TaskInfo& info, const Design& design,
                          Controller* controller, const NavEvalOptions& options) {
  if (options.episodes < 1) {
    throw Error("clutter-nav evaluation: episodes must be >= 1, got " +
                std::to_string(options.episodes));
  }
  const auto start = std::chrono::steady_clock::now();
  BatchConfig config;
  config.num_envs = options.episodes;
  config.seed = options.seed;
  config.training = false;
  config.cost_structure = options.cost_structure;
  BatchEnv env(task, info, design, config);
  NavEvaluation out;
  out.episodes = RunNavEpisodes(&env, controller, &out.traces, options.track);
  out.metrics = Summarize(out.episodes);
  out.mode_names = env.mode_names();
  out.occupancy.assign(env.num_modes(), 0.0);
  double steps = 0;
  for (const NavTrace& t : out.traces) {
    for (int32_t m : t.modes) out.occupancy[m] += 1;
    steps += t.modes.size();
  }
  for (double& o : out.occupancy) o = steps > 0 ? o / steps : 0.0;
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

void WriteNavArtifacts(const std::filesystem::path& dir, const Design& design,
                       const NavEvalOptions& options, const NavEvaluation& evaluation) {
  const NavMetrics& m = evaluation.metrics;
  // metrics.h5: J is the success rate (Bernoulli std); 1/cpt90 and success are named.
  io::MetricsSummary summary;
  summary.task = "clutter-nav";
  summary.cost_structure =
      options.cost_structure.empty() ? std::string(kCostStructure) : options.cost_structure;
  summary.J_mean = m.success_rate;
  summary.J_std = std::sqrt(m.success_rate * (1 - m.success_rate));
  summary.R_per_step_mean = m.R_per_step_mean;
  double per_episode = 0, sq = 0;
  for (const NavEpisode& e : evaluation.episodes) {
    const double r = e.steps > 0 ? e.cost / e.steps : 0.0;
    sq += (r - m.R_per_step_mean) * (r - m.R_per_step_mean);
    per_episode += e.cost;
  }
  const double n = std::max<size_t>(evaluation.episodes.size(), 1);
  summary.R_per_step_std = std::sqrt(sq / n);
  summary.R_per_episode_mean = per_episode / n;
  summary.episodes = m.episodes;
  summary.mode_names = evaluation.mode_names;
  summary.mode_occupancy = evaluation.occupancy;
  summary.task_metrics = {
      {"success_rate", m.success_rate}, {"inv_cpt90", m.inv_cpt90}, {"cpt90", m.cpt90}};
  io::WriteMetrics(dir / "metrics.h5", summary);

  io::h5::File::Publish(dir / "rollouts.h5", kNavRolloutsFormat, [&](io::h5::Group& root) {
    root.SetString("task", "clutter-nav");
    root.SetString("design", design.name);
    root.SetStrings("mode_names", evaluation.mode_names);
    root.SetInt("episodes", m.episodes);
    root.SetInt("seed", static_cast<int64_t>(options.seed));
    root.SetInt("tracked", options.track);
    for (size_t i = 0; i < evaluation.traces.size(); ++i) {
      const NavTrace& t = evaluation.traces[i];
      const NavEpisode& e = evaluation.episodes[i];
      const int64_t steps = static_cast<int64_t>(t.modes.size());
      io::h5::Group g = root.CreateGroup("/episode_" + std::to_string(i));
      g.Write("pose", t.pose, {steps, 3});
      g.Write("commands", t.commands, {steps, 2});
      g.Write("modes", t.modes);
      g.Write("costs", t.costs);
      g.Write("collided", t.collided);
      g.Write("detections", t.detections);
      g.Write("goal", std::vector<float>{t.goal_x, t.goal_y});
      g.SetInt("success", e.success ? 1 : 0);
      g.SetInt("steps", e.steps);
      g.SetInt("collision_steps", e.collision_steps);
      g.SetDouble("final_goal_dist", e.final_goal_dist);
      g.SetDouble("closest_goal_dist", e.closest_goal_dist);
      if (t.num_obstacles > 0) {
        g.Write("obstacles", t.obstacles, {steps, t.num_obstacles, 3});
        g.Write("dynamic", t.dynamic);
      }
    }
  });
}

}  // namespace lemca::nav
