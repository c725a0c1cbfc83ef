// What an MPPI controller needs of a task (engine/planners/mppi_controller.h): the unicycle
// model its rollouts integrate, and, per mode, a decoder that turns the mode's latest readings
// and the predicate variables of one environment into a planning problem in the ego frame.
// clutter-nav's runtime implements it (tasks/clutter-nav/clutter_nav_env.h); the synthesizer
// finds it on the TaskEnv by dynamic_cast and names the task when it is missing.
#pragma once

#include <memory>
#include <vector>

#include "engine/design/design.h"

namespace lemca::planners {

// A disk obstacle in the ego frame at plan time (x ahead, y left), moving at constant velocity.
struct DiskObstacle {
  float x = 0, y = 0;    // m, centre
  float radius = 0;      // m, the obstacle's own radius (the agent's is added by the planner)
  float vx = 0, vy = 0;  // m/s
};

// The planning problem of one environment: obstacles and goal, both in the ego frame.
struct PlanningInput {
  std::vector<DiskObstacle> obstacles;
  float goal_x = 0, goal_y = 0;  // m
};

// A unicycle driven by actions in [-1, 1]^2 mapped affinely to v in [v_min, v_max] and
// omega in [-w_max, w_max]; heading integrated at the midpoint of the step.
struct UnicycleModel {
  double dt = 0.05;              // second per control step
  double v_min = 0, v_max = 5;   // m/s
  double w_max = 3;              // rad/s
  double agent_radius = 0.5;     // m
  double goal_tolerance = 0.25;  // m
};

// Decodes one mode's readings; built once per mode, const and thread-safe.
class PlanningDecoder {
 public:
  virtual ~PlanningDecoder() = default;
  // row: the env's observation row (the mode's readings first, zero-padded); vars: (num_vars).
  virtual void Decode(const float* row, const double* vars, PlanningInput* out) const = 0;
};

class MppiTask {
 public:
  virtual ~MppiTask() = default;
  virtual UnicycleModel model() const = 0;
  // the decoder of `mode` (validated, defaults applied); throws lemca::Error naming the mode.
  virtual std::unique_ptr<PlanningDecoder> MakeDecoder(const Mode& mode) const = 0;
};

}  // namespace lemca::planners
