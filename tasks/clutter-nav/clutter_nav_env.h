// clutter-nav runtime (paper appendix clutter-nav, SPEC §5.5): a unicycle robot of radius 0.5 m
// crosses a [-15, 15]^2 m plane to a goal 10-15 m away among 5-20 static and 0-15 moving disk
// obstacles (radii 0.3-2 m). 20 Hz, H = 500 steps; success = within 0.25 m of the goal
// (terminal, reward 1; every other step 0); collisions are counted, never simulated.
//
//   v = 2.5 (a_0 + 1) in [0, 5] m/s, omega = 3 a_1 in [-3, 3] rad/s        commands
//   v' = v + 0.1 |v| n_v,  omega' = omega + 0.1 |omega| n_w,  n ~ N(0, 1)  actuation noise
//   theta_mid = theta + omega' dt / 2;  p += v' dt (cos, sin)(theta_mid);  theta += omega' dt
// Moving obstacles are unicycles (0.5-1.5 m/s, |omega| <= 2 rad/s) steering towards a goal
// resampled every 5 s (or once reached) plus a soft repulsion exp(-clearance / 0.5) from the
// other obstacles; they ignore the robot and stay inside the plane.
//
// Privileged state (8): x, y, cos theta, sin theta, goal_dist, goal_bearing, steps,
// collision_steps (evaluation reads the per-episode counters from final_priv).
#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/planners/mppi_task.h"
#include "engine/sim/task_env.h"

namespace lemca::nav {

inline constexpr double kDt = 0.05;             // second per control step (20 Hz)
inline constexpr int kHorizon = 500;            // steps (25 s)
inline constexpr double kHalfWidth = 15.0;      // m, the plane is [-15, 15]^2
inline constexpr double kAgentRadius = 0.5;     // m
inline constexpr double kGoalTolerance = 0.25;  // m
inline constexpr double kVMax = 5.0;            // m/s
inline constexpr double kWMax = 3.0;            // rad/s
inline constexpr double kNoiseV = 0.1;          // actuation noise per unit |v|
inline constexpr double kNoiseW = 0.1;          // actuation noise per unit |omega|
inline constexpr double kObstacleWMax = 2.0;    // rad/s
inline constexpr int kPrivDim = 8;
inline constexpr int kNumVars = 6;  // min_range n_detections nearest_bearing
                                    // max_closing_speed goal_dist goal_bearing

// The reset distribution; the defaults are the paper's.
struct WorldConfig {
  int static_min = 5, static_max = 20;
  int dynamic_min = 0, dynamic_max = 15;
  double radius_min = 0.3, radius_max = 2.0;                  // m
  double goal_min = 10.0, goal_max = 15.0;                    // m from the start
  double obstacle_speed_min = 0.5, obstacle_speed_max = 1.5;  // m/s
  int goal_resample_steps = 100;                              // 5 s
  int max_tries = 100;                                        // worlds sampled before giving up
};

struct Obstacle {
  double x = 0, y = 0, radius = 1;  // m
  bool dynamic = false;
  double heading = 0, speed = 0;  // rad, m/s (dynamic ones)
  double vx = 0, vy = 0;          // m/s, realized in the last step
  double goal_x = 0, goal_y = 0;  // m
  int goal_age = 0;               // steps since the goal was drawn
  double turn = 0;                // rad, heading error towards the desired direction (step scratch)
};

// What a Radar reading shows (the predicate variables 0..3).
struct ScanSummary {
  double min_range = 0;  // m; the mode's max_range when nothing is detected
  double n_detections = 0;
  double nearest_bearing = 0;
  double max_closing_speed = 0;
};

class NavInstance : public EnvInstance {
 public:
  double x = 0, y = 0, theta = 0;  // m, m, rad
  double goal_x = 0, goal_y = 0;   // m
  std::vector<Obstacle> obstacles;
  int steps = 0, collision_steps = 0;
  bool in_collision = false, success = false;
  double v = 0, w = 0;  // realized command of the last step (m/s, rad/s)

  double GoalDist() const;
  double GoalBearing() const;  // rad, ego frame, 0 ahead, + left
};

// True when a disk of radius agent_radius at (x, y) overlaps an obstacle.
bool InCollision(const std::vector<Obstacle>& obstacles, double x, double y);

class ClutterNavEnv : public TaskEnv, public planners::MppiTask {
 public:
  explicit ClutterNavEnv(WorldConfig world = {});

  std::string_view name() const override { return "clutter-nav"; }
  int act_dim() const override { return 2; }
  int priv_dim() const override { return kPrivDim; }
  const WorldConfig& world() const { return world_; }

  std::unique_ptr<EnvInstance> NewInstance() const override;
  // throws lemca::Error when max_tries worlds in a row have no collision-free start.
  void Reset(EnvInstance* env, Rng* rng, bool training) const override;
  StepOut Step(EnvInstance* env, const float* action, Rng* rng) const override;
  void Privileged(const EnvInstance& env, float* priv) const override;
  // the variables read the current mode's newest Radar reading (row) and the exact compass.
  VariableSource variable_source() const override { return VariableSource::kReadings; }
  void ReadingVariables(const EnvInstance& env, const Mode& mode, const float* row,
                        double* vars) const override;
  std::unique_ptr<SensorReader> MakeSensor(const SensorSpec& spec) const override;

  // per episode: success (0/1) and collision_steps; summarized as success_rate, cpt90 and
  // inv_cpt90 (clutter_nav_eval.h).
  std::vector<std::string> episode_metric_names() const override;
  void EpisodeMetrics(const EnvInstance& env, double* out) const override;
  std::vector<std::pair<std::string, double>> SummarizeEpisodes(
      const std::vector<double>& per_episode, const std::vector<double>& lengths) const override;
  // success >= 0.8 and cpt90 <= 1 / target as proportions (engine/eval/sequential.h).
  std::vector<ProportionTest> FeasibilityTests(const std::vector<double>& per_episode,
                                               const std::vector<double>& lengths,
                                               double target) const override;

  planners::UnicycleModel model() const override;
  std::unique_ptr<planners::PlanningDecoder> MakeDecoder(const Mode& mode) const override;

 private:
  void StepObstacles(NavInstance* env, Rng* rng) const;
  WorldConfig world_;
};

// wraps an angle into [-pi, pi).
inline double WrapAngle(double a) {
  a = std::fmod(a + std::numbers::pi, 2.0 * std::numbers::pi);
  if (a < 0) a += 2.0 * std::numbers::pi;
  return a - std::numbers::pi;
}

}  // namespace lemca::nav
