// The task registry: an explicit list of every task family's static side (SPEC §5).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/design/task_info.h"

namespace lemca {

// Registry keys in a stable order: point-to-disk, cartpole-swingup, cup-catch, finger-spin,
// clutter-nav.
const std::vector<std::string>& TaskNames();

// The task called `name`, or nullptr.
const TaskInfo* FindTaskInfo(std::string_view name);

// Like FindTaskInfo, but throws lemca::Error "unknown task 'x' (did you mean 'y'?); known: ...".
const TaskInfo& GetTaskInfo(std::string_view name);

// Folder of a task's files (seeds/, task_card.md, runs/, models): <source>/tasks/<name>.
std::string TaskDir(std::string_view name);

}  // namespace lemca
