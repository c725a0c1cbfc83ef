// Design validation (SPEC §3): every problem of a design against its task, each with
// file:line:col, found in one pass — schema, domains, predicates, and mock-state probes.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/design/design.h"

namespace lemca {

class TaskInfo;

struct Diagnostic {
  std::string path;
  Mark mark;
  std::string message;
  // "path:line:col: message" (line:col omitted when unknown, path when empty).
  std::string ToString() const;
};

// Every error of `d` against `task` (the caller checks that d.task names `task`), sorted by
// position: mode names, sensor types and parameters (unknown / missing / wrong kind / outside
// the ParamSpec domain / TaskInfo::CheckSensor), planners, mode names in transitions and
// initial rules, predicate compilation, and then, on probe states (ProbeStates):
// non-finite arithmetic (1/0, log(0), sqrt(-1), overflow), states no initial rule covers,
// and modes that can never be entered.
std::vector<Diagnostic> ValidateDesign(const Design& d, const TaskInfo& task);

// Fills every omitted optional sensor and planner parameter with its ParamSpec default.
void ApplyDefaults(Design* d, const TaskInfo& task);

// The mock interpretable states validation evaluates predicates on, (num_probes, num_vars)
// row-major in task.variables() order: a grid over each range (endpoints, evenly spaced
// levels, and 0 when inside the range) plus 2048 states from a fixed seed that mix uniform
// draws with the interesting values (endpoints, 0, and the design's numeric literals and
// their close neighbours). Deterministic.
std::vector<double> ProbeStates(const TaskInfo& task, const Design& d);

// How a design's `task:` resolves: lemca::GetTaskInfo (tasks/task_registry.h) in the cli and
// jobs; a test task in unit tests. Throws lemca::Error for an unknown name.
using TaskLookup = std::function<const TaskInfo&(std::string_view name)>;

struct Validation {
  Design design;                   // parsed; defaults applied when ok()
  const TaskInfo* task = nullptr;  // null when the file did not parse or the task is unknown
  std::vector<Diagnostic> diagnostics;
  bool ok() const { return diagnostics.empty(); }
  std::string Message() const;  // every diagnostic, one per line
};

// Parse + task lookup + ValidateDesign + ApplyDefaults. Never throws for bad input: a parse
// error or unknown task becomes the (only) diagnostic.
Validation ValidateDesignText(std::string_view text, const std::string& path,
                              const TaskLookup& lookup);
Validation ValidateDesignFile(const std::filesystem::path& path, const TaskLookup& lookup);

// ValidateDesignFile, throwing lemca::Error with every diagnostic (newline-separated) unless
// the design is valid; returns it with defaults applied.
Design LoadAndValidate(const std::filesystem::path& path, const TaskLookup& lookup,
                       const TaskInfo** task_out = nullptr);

}  // namespace lemca
