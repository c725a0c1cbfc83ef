// clutter-nav evaluation: every environment of a BatchEnv runs one episode under a controller
// (the MPPI planners of the design's modes), and the episodes give the paper's metrics:
//   success rate   fraction of episodes that reach the goal (within 0.25 m) before H = 500
//   cpt90          90th percentile over episodes of collision steps / steps (linear
//                  interpolation between order statistics, numpy's default)
//   1/cpt90        the performance J[1]; cpt90 = 0 reads as kInvCpt90Cap (finite in tables)
// Feasible at a target when success >= 80 % and 1/cpt90 >= target.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/sim/batch_env.h"
#include "engine/sim/controller.h"

namespace lemca::nav {

inline constexpr double kInvCpt90Cap = 1000.0;  // above every target the paper uses
inline constexpr double kSuccessBar = 0.8;

struct NavEpisode {
  bool success = false;
  int steps = 0;
  int collision_steps = 0;
  double cost = 0;               // summed per-step resource cost
  double final_goal_dist = 0;    // m, at the last state
  double closest_goal_dist = 0;  // m, the least over the episode's states
  double collision_rate() const { return steps > 0 ? double(collision_steps) / steps : 0.0; }
};

// Per step of a recorded episode (row t = the step taken from state t).
struct NavTrace {
  std::vector<float> pose;          // (T, 3) x y theta of state t
  std::vector<float> commands;      // (T, 2) actions in [-1, 1]
  std::vector<int32_t> modes;       // (T)
  std::vector<float> costs;         // (T)
  std::vector<uint8_t> collided;    // (T) state t+1 in collision
  std::vector<int32_t> detections;  // (T) n_detections of the mode's reading at state t
  float goal_x = 0, goal_y = 0;     // m
  // obstacle tracks, recorded for the first `track` envs only (else empty).
  int num_obstacles = 0;         // M
  std::vector<float> obstacles;  // (T, M, 3) x y radius at state t
  std::vector<uint8_t> dynamic;  // (M) 1 = moving
};

struct NavMetrics {
  int episodes = 0;
  double success_rate = 0;
  double success_ci95_lo = 0, success_ci95_hi = 0;  // wilson score interval
  double cpt90 = 0;
  double inv_cpt90 = 0;
  double R_per_step_mean = 0;  // mean over episodes of cost / steps
  bool Feasible(double target) const { return success_rate >= kSuccessBar && inv_cpt90 >= target; }
};

// 90th percentile (linear interpolation) of values; 0 for none.
double Percentile90(std::vector<double> values);

NavMetrics Summarize(const std::vector<NavEpisode>& episodes);

// Resets env and controller and runs one episode per env. traces (if given) gets one trace
// per env, with obstacle tracks for envs 0 .. track-1. An env whose episode ended is idled
// (MppiController::SetIdle) when the controller is an MPPI controller, so no planning is
// spent on episodes that are not counted.
std::vector<NavEpisode> RunNavEpisodes(BatchEnv* env, Controller* controller,
                                       std::vector<NavTrace>* traces = nullptr, int track = 0);

}  // namespace lemca::nav
