// The runtime registry: builds the dynamics side (engine/sim/task_env.h) of a task by its
// registry key. Tasks whose runtime is not built yet are named in a clear error.
#pragma once

#include <memory>
#include <string_view>

#include "engine/sim/task_env.h"

namespace lemca {

// The runtime of `task` (point-to-disk now). Throws lemca::Error for an unknown task and for a
// known task whose runtime is not built yet.
std::unique_ptr<TaskEnv> MakeTaskEnv(std::string_view task);

}  // namespace lemca
