#include "tasks/runtime_registry.h"

#include <string>

#include "engine/core/check.h"
#include "tasks/point-to-disk/point_to_disk_env.h"
#include "tasks/task_registry.h"

namespace lemca {

std::unique_ptr<TaskEnv> MakeTaskEnv(std::string_view task) {
  if (task == "point-to-disk") return std::make_unique<p2d::PointToDiskEnv>();
  // a registered task without a runtime, or a name no registry knows (GetTaskInfo explains).
  if (FindTaskInfo(task) != nullptr) {
    throw Error("task '" + std::string(task) +
                "' has no simulation runtime yet (built: point-to-disk)");
  }
  GetTaskInfo(task);
  throw Error("unknown task '" + std::string(task) + "'");
}

}  // namespace lemca
