// clutter-nav evaluation artifacts of a design folder: metrics.h5 (SPEC §7 /summary with
// success_rate and inv_cpt90) and rollouts.h5 in clutter-nav's own layout, which
// scripts/plot_nav_episode.py draws (a PNG per tracked episode):
//   /                      attrs task, design, mode_names, episodes, seed, tracked
//   /episode_<i>/pose      (T, 3) float  x y theta of state t
//   /episode_<i>/commands  (T, 2) float  actions in [-1, 1] (v, omega)
//   /episode_<i>/modes     (T) int32, costs (T) float, collided (T) uint8 (state t+1),
//                detections (T) int32 (n_detections at state t), goal (2) float
//                attrs success, steps, collision_steps, final_goal_dist, closest_goal_dist
//   /episode_<i>/obstacles (T, M, 3) float x y radius, dynamic (M) uint8   (tracked ones)
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/io/h5.h"
#include "engine/sim/controller.h"
#include "tasks/clutter-nav/clutter_nav_env.h"
#include "tasks/clutter-nav/clutter_nav_eval.h"

namespace lemca::nav {

inline const io::h5::Format kNavRolloutsFormat{"lemca-nav-rollouts", 1};

struct NavEvalOptions {
  int episodes = 1000;         // one env each
  uint64_t seed = 1;           // the engine's streams (worlds, actuation, sensing)
  int track = 10;              // episodes whose obstacle tracks are recorded
  std::string cost_structure;  // "" = Default
};

struct NavEvaluation {
  NavMetrics metrics;
  std::vector<NavEpisode> episodes;
  std::vector<NavTrace> traces;
  std::vector<std::string> mode_names;
  std::vector<double> occupancy;  // (num_modes) fraction of steps
  double wall_s = 0;
};

// Runs options.episodes episodes of `design` (validated, defaults applied) under controller.
NavEvaluation EvaluateNav(const ClutterNavEnv& task, const TaskInfo& info, const Design& design,
                          Controller* controller, const NavEvalOptions& options);

// Writes dir/metrics.h5 and dir/rollouts.h5 (published atomically).
void WriteNavArtifacts(const std::filesystem::path& dir, const Design& design,
                       const NavEvalOptions& options, const NavEvaluation& evaluation);

}  // namespace lemca::nav
