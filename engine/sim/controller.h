// The controller seam (SPEC §4): what acts in a batch of environments. A design becomes a
// Controller through its task's synthesizer (engine/sim/synthesizer.h): MSC-PPO's policy
// (per-mode actors + learned monitors, engine/rl/msc_controller.h) or a planner per mode
// (MPPI for clutter-nav, engine/planners/). The evaluation loop (RunEpisodes) and anything
// else that drives a BatchEnv talks to this interface only.
//
// One control step of the loop:
//   controller.Act(env, actions, next_modes)   a_t from o_t (and the controller's own state)
//   env.Step(actions, switches_modes() ? next_modes : nullptr)
//   controller.Reset(env, done)                envs whose episode ended were auto-reset
// A controller keeps per-environment state (a planner's warm start, a history) sized on the
// first Reset; it reads whatever it needs from the BatchEnv's buffers (obs, modes, vars) and
// never steps it.
#pragma once

#include <cstdint>

namespace lemca {

class BatchEnv;

class Controller {
 public:
  virtual ~Controller() = default;

  // Starts new episodes: clears the state of env i where mask[i] != 0, of every env when
  // mask == nullptr (called after BatchEnv::Reset, sizing the state for env.num_envs()).
  virtual void Reset(const BatchEnv& env, const uint8_t* mask) = 0;

  // Actions (E, act_dim) in [-1, 1] for the envs' current observations and modes; when
  // switches_modes(), also next_modes (E), σ_{t+1} chosen by the controller itself (learned
  // monitors). Deterministic given the env's state and the controller's seed. Throws
  // lemca::Error "NaN in <where> (...)" on a non-finite input or output.
  virtual void Act(const BatchEnv& env, float* actions, int32_t* next_modes) = 0;

  // True when Act chooses the next modes (learned monitors); false when the design's
  // privileged transitions δ of the engine switch modes (a planner per mode, stage-I
  // weights, one-mode designs).
  virtual bool switches_modes() const = 0;
};

}  // namespace lemca
