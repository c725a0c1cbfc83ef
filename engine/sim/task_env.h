// The runtime side of a task (SPEC §4, §5): dynamics, reset distribution, reward, privileged
// state, predicate variables and the sensor library, generic over tasks. The static side
// (sensor domains, costs) is TaskInfo in engine/design/task_info.h; tasks/runtime_registry.h
// builds a TaskEnv by name.
//
// A TaskEnv is immutable after construction and shared read-only by every thread. All state
// of one environment lives in its EnvInstance (point-to-disk: a position; a MuJoCo task: an
// mjData over the shared mjModel). Every random draw comes from the Rng passed in, so the
// batch engine decides which stream each call reads.
#pragma once

#include <memory>
#include <string_view>

#include "engine/core/rng.h"
#include "engine/design/design.h"

namespace lemca {

// The mutable state of one environment. Tasks derive their own and downcast in their
// methods (the batch engine only ever hands a task the instances it created).
class EnvInstance {
 public:
  virtual ~EnvInstance() = default;
};

// One sensor of a mode, resolved once from its SensorSpec. Read is const and thread-safe:
// it touches only the instance it reads and the Rng it is given (measurement noise).
class SensorReader {
 public:
  virtual ~SensorReader() = default;
  // values in one reading (before history stacking); equals TaskInfo::ReadingWidth.
  virtual int width() const = 0;
  virtual void Read(const EnvInstance& env, Rng* rng, float* out) const = 0;  // (width)
};

// The outcome of one control step.
struct StepOut {
  double reward = 0.0;      // r_t for the transition s_t -> s_{t+1}
  bool terminated = false;  // s_{t+1} is terminal (the horizon is the engine's business)
};

class TaskEnv {
 public:
  virtual ~TaskEnv() = default;

  virtual std::string_view name() const = 0;  // registry key
  virtual int act_dim() const = 0;            // actions are in [-1, 1]^act_dim
  virtual int priv_dim() const = 0;           // privileged critic / monitor state
  virtual int horizon() const = 0;            // steps per episode (then truncated)
  virtual int num_vars() const = 0;           // = TaskInfo::variables().size(), same order

  virtual std::unique_ptr<EnvInstance> NewInstance() const = 0;

  // Samples s_0. `training` selects the training reset distribution and reward where a task
  // distinguishes them from evaluation (the instance remembers the flag until the next
  // reset); point-to-disk does not.
  virtual void Reset(EnvInstance* env, Rng* rng, bool training) const = 0;

  // Applies `action` (act_dim values, already in [-1, 1]) for one control step.
  virtual StepOut Step(EnvInstance* env, const float* action, Rng* rng) const = 0;

  virtual void Privileged(const EnvInstance& env, float* priv) const = 0;  // (priv_dim)
  virtual void Variables(const EnvInstance& env, double* vars) const = 0;  // (num_vars)

  // Builds the reader of one sensor of the task's library. The spec has its defaults
  // applied; a missing parameter or an unknown type throws lemca::Error naming it.
  virtual std::unique_ptr<SensorReader> MakeSensor(const SensorSpec& spec) const = 0;
};

}  // namespace lemca
