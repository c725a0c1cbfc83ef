// The task registry (SPEC §5): one entry per task family, in a stable order. An entry pairs
// the task's static side (TaskInfo: what a design may say, what it costs, the horizon) with
// its runtime factory (TaskEnv: dynamics and sensors), names the synthesizer that turns its
// designs into controllers, and locates its folder (seeds/, budgets/, runs/, oracle.yaml,
// models). Adding a task is one folder under tasks/ plus one entry in task_registry.cc.
// Engine libraries never look tasks up by name; jobs/ does, here.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/design/task_info.h"
#include "engine/sim/synthesizer.h"
#include "engine/sim/task_env.h"

namespace lemca {

// Synthesizer kinds (engine/sim/synthesizer.h).
inline constexpr std::string_view kMscPpo = "msc-ppo";
inline constexpr std::string_view kMppi = "mppi";

// The task `make generation` runs when no run config names one.
inline constexpr std::string_view kDefaultTask = "point-to-disk";

struct TaskEntry {
  const TaskInfo* info = nullptr;
  std::string_view synthesizer;  // kMscPpo or kMppi
  // builds the runtime from the task's folder (models are read from it); empty while the
  // task has no runtime yet.
  std::function<std::unique_ptr<TaskEnv>(const std::filesystem::path& dir)> make_env;
  // the task's defaults for its synthesizer's options block (TaskHandle::synthesizer_defaults)
  std::string_view synthesizer_defaults;

  std::string_view name() const { return info->name(); }
  bool has_runtime() const { return static_cast<bool>(make_env); }
  // <tasks dir>/<name>: $LEMCA_TASKS_DIR when set and non-empty, else the tasks/ folder of
  // the checkout or install this binary runs from (engine/core/data_dirs.h).
  std::filesystem::path dir() const;
  std::filesystem::path budget_file(std::string_view budget) const;  // budgets/<budget>.yaml
  std::filesystem::path oracle_file() const;                         // oracle.yaml (J_oracle)
  std::filesystem::path run_file(std::string_view run) const;        // runs/<run>.yaml
  // the runtime; throws lemca::Error "task 'x' has no simulation runtime yet (built: ...)".
  std::unique_ptr<TaskEnv> MakeEnv() const;
  // both sides (env may be null: nothing simulated), the folder and the synthesizer defaults.
  TaskHandle Handle(const TaskEnv* env = nullptr) const;
};

// Registry keys in a stable order: point-to-disk, cartpole-swingup, cup-catch, finger-spin,
// clutter-nav.
const std::vector<std::string>& TaskNames();

// The entry called `name`, or nullptr; GetTask throws lemca::Error
// "unknown task 'x' (did you mean 'y'?); known: ...".
const TaskEntry* FindTask(std::string_view name);
const TaskEntry& GetTask(std::string_view name);

// Shorthands for the static side and the folder of a task (throwing like GetTask).
const TaskInfo* FindTaskInfo(std::string_view name);
const TaskInfo& GetTaskInfo(std::string_view name);
std::string TaskDir(std::string_view name);

// The runtime of `task` (GetTask(task).MakeEnv()).
std::unique_ptr<TaskEnv> MakeTaskEnv(std::string_view task);

// Both sides and the folder of a built runtime, as synthesizers see a task. `env` must
// outlive the handle.
TaskHandle HandleOf(const TaskEntry& entry, const TaskEnv& env);

}  // namespace lemca
