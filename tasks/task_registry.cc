#include "tasks/task_registry.h"

#include <cstdlib>
#include <memory>

#include "engine/core/check.h"
#include "engine/core/spellcheck.h"
#include "tasks/cartpole-swingup/cartpole_swingup_info.h"
#include "tasks/clutter-nav/clutter_nav_info.h"
#include "tasks/cup-catch/cup_catch_info.h"
#include "tasks/finger-spin/finger_spin_info.h"
#include "tasks/point-to-disk/point_to_disk_info.h"

namespace lemca {
namespace {

// every task, in the order of TaskNames(); built once, read-only afterwards.
const std::vector<std::unique_ptr<TaskInfo>>& Tasks() {
  static const std::vector<std::unique_ptr<TaskInfo>> tasks = [] {
    std::vector<std::unique_ptr<TaskInfo>> out;
    out.push_back(std::make_unique<PointToDiskInfo>());
    out.push_back(std::make_unique<CartpoleSwingupInfo>());
    out.push_back(std::make_unique<CupCatchInfo>());
    out.push_back(std::make_unique<FingerSpinInfo>());
    out.push_back(std::make_unique<ClutterNavInfo>());
    return out;
  }();
  return tasks;
}

}  // namespace

const std::vector<std::string>& TaskNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& task : Tasks()) out.emplace_back(task->name());
    return out;
  }();
  return names;
}

const TaskInfo* FindTaskInfo(std::string_view name) {
  for (const auto& task : Tasks()) {
    if (task->name() == name) return task.get();
  }
  return nullptr;
}

const TaskInfo& GetTaskInfo(std::string_view name) {
  if (const TaskInfo* task = FindTaskInfo(name)) return *task;
  throw Error(UnknownName("task", name, TaskNames()));
}

std::string TaskDir(std::string_view name) {
  const TaskInfo& task = GetTaskInfo(name);  // only registered names map to folders
  const char* env = std::getenv("LEMCA_TASKS_DIR");
  const std::string root = (env != nullptr && env[0] != '\0') ? env : LEMCA_TASKS_DIR;
  return root + "/" + std::string(task.name());
}

}  // namespace lemca
