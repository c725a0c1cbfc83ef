// The runtime side of a task (SPEC §4, §5): dynamics, reset distribution, reward, privileged
// state, predicate variables and the sensor library, generic over tasks. The static side
// (sensor domains, costs, horizon, variable names) is TaskInfo in engine/design/task_info.h;
// the task registry (tasks/task_registry.h) pairs the two and builds a TaskEnv by name.
//
// A TaskEnv is immutable after construction and shared read-only by every thread. All state
// of one environment lives in its EnvInstance (point-to-disk: a position; a MuJoCo task: an
// mjData over the shared mjModel). Every random draw comes from the Rng passed in, so the
// batch engine decides which stream each call reads.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/core/rng.h"
#include "engine/design/design.h"

namespace lemca {

// A binomial proportion that feasibility requires to reach `bar`: hits of n episodes.
struct ProportionTest {
  std::string name;  // e.g. "success"
  int64_t hits = 0, n = 0;
  double bar = 0;
};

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

// Where a task's predicate variables come from (TaskEnv::variable_source).
enum class VariableSource {
  kState,     // Variables(env): a function of s_{t+1} alone (point-to-disk, RF-DMC)
  kReadings,  // ReadingVariables(env, mode, row): of s_{t+1} and the current mode's newest
              // readings (clutter-nav: the mode's own noisy detections)
};

class TaskEnv {
 public:
  virtual ~TaskEnv() = default;

  // The horizon and the variables (count and order) are the static side's: TaskInfo.
  virtual std::string_view name() const = 0;  // registry key, = TaskInfo::name()
  virtual int act_dim() const = 0;            // actions are in [-1, 1]^act_dim
  virtual int priv_dim() const = 0;           // privileged critic / monitor state

  virtual std::unique_ptr<EnvInstance> NewInstance() const = 0;

  // Samples s_0. `training` selects the training reset distribution and reward where a task
  // distinguishes them from evaluation (the instance remembers the flag until the next
  // reset); point-to-disk does not.
  virtual void Reset(EnvInstance* env, Rng* rng, bool training) const = 0;

  // Applies `action` (act_dim values, already in [-1, 1]) for one control step.
  virtual StepOut Step(EnvInstance* env, const float* action, Rng* rng) const = 0;

  virtual void Privileged(const EnvInstance& env, float* priv) const = 0;  // (priv_dim)

  // Predicate variables (TaskInfo::variables(), same order). kState tasks implement
  // Variables; kReadings tasks implement ReadingVariables, which the engine calls after it
  // read the current mode's sensors into `row` (the mode's observation row, layout of
  // engine/sim/mode_observation.h: each sensor's newest reading first).
  virtual VariableSource variable_source() const { return VariableSource::kState; }
  virtual void Variables(const EnvInstance& env, double* vars) const {}  // (num_vars)
  virtual void ReadingVariables(const EnvInstance& env, const Mode& mode, const float* row,
                                double* vars) const {}  // (num_vars)

  // Builds the reader of one sensor of the task's library. The spec has its defaults
  // applied; a missing parameter or an unknown type throws lemca::Error naming it.
  virtual std::unique_ptr<SensorReader> MakeSensor(const SensorSpec& spec) const = 0;

  // Training-only potential shaping (budget `shaping_k`): the unit potential Φ₁ of a
  // privileged state (priv_dim), Φ = k·Φ₁. A task without one rejects k != 0.
  virtual bool has_potential() const { return false; }
  virtual float Potential(const float* priv) const { return 0.0f; }

  // Task metrics beyond J and R (clutter-nav: success rate, 1/cpt90). Per episode, the
  // values named by episode_metric_names() are read from the instance when the episode ends
  // (before the auto-reset); SummarizeEpisodes turns them (episodes, names) and the episode
  // lengths into named summary metrics (metrics.h5 /summary attributes).
  virtual std::vector<std::string> episode_metric_names() const { return {}; }
  virtual void EpisodeMetrics(const EnvInstance& env, double* out) const {}
  virtual std::vector<std::pair<std::string, double>> SummarizeEpisodes(
      const std::vector<double>& per_episode, const std::vector<double>& lengths) const {
    return {};
  }
  // Feasibility at a run's target as proportions over the episodes (per_episode and lengths
  // as for SummarizeEpisodes), for evaluations that stop early (engine/eval/sequential.h);
  // {} = the task has none and evaluates every episode.
  virtual std::vector<ProportionTest> FeasibilityTests(const std::vector<double>& per_episode,
                                                       const std::vector<double>& lengths,
                                                       double target) const {
    return {};
  }
};

}  // namespace lemca
