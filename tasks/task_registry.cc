#include "tasks/task_registry.h"

#include <algorithm>
#include <cstdlib>
#include <memory>

#include "engine/core/check.h"
#include "tasks/cartpole-swingup/cartpole_swingup_info.h"
#include "tasks/clutter-nav/clutter_nav_info.h"
#include "tasks/cup-catch/cup_catch_info.h"
#include "tasks/finger-spin/finger_spin_info.h"
#include "tasks/point-to-disk/point_to_disk_info.h"
#include "tasks/task_params.h"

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

// levenshtein distance (insert, delete, substitute: 1 each).
size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// the closest known name within a third of its length (at least 2 edits), or "".
std::string Closest(std::string_view name, const std::vector<std::string>& known) {
  std::string best;
  size_t best_distance = 0;
  for (const std::string& candidate : known) {
    const size_t distance = EditDistance(name, candidate);
    const size_t allowed = std::max<size_t>(2, candidate.size() / 3);
    if (distance <= allowed && (best.empty() || distance < best_distance)) {
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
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
  std::string message = "unknown task '" + std::string(name) + "'";
  const std::string hint = Closest(name, TaskNames());
  if (!hint.empty()) message += " (did you mean '" + hint + "'?)";
  throw Error(message + "; known: " + JoinNames(TaskNames()));
}

std::string TaskDir(std::string_view name) {
  const TaskInfo& task = GetTaskInfo(name);  // only registered names map to folders
  const char* env = std::getenv("LEMCA_TASKS_DIR");
  const std::string root = (env != nullptr && env[0] != '\0') ? env : LEMCA_TASKS_DIR;
  return root + "/" + std::string(task.name());
}

}  // namespace lemca
