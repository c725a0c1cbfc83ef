// Parameter-level moves behind the mutations (internal to jobs/mutations*.cc): perturbing one
// sensor parameter within its ParamSpec domain, drawing a random sensor of a task's library,
// and pricing a mode, so directed mutations can prefer cheaper or richer sensing.
#pragma once

#include <string>
#include <vector>

#include "engine/core/rng.h"
#include "engine/design/design.h"
#include "engine/design/task_info.h"

namespace lemca::jobs::detail {

const SensorType* TypeOf(const TaskInfo& task, const std::string& type);

// Per-step cost of a mode, or NaN when the task cannot price it.
double CostOf(const TaskInfo& task, const Mode& mode, const std::string& cost_structure);

// The current value of a numeric parameter (its default when omitted).
double NumberOf(const ParamSpec& spec, const SensorSpec& sensor);
std::vector<double> ListOf(const ParamSpec& spec, const SensorSpec& sensor);

// Moves one parameter to a different value inside its domain. Returns "name a -> b", or ""
// when the parameter cannot move (a one-value domain).
std::string PerturbParam(const ParamSpec& spec, SensorSpec* sensor, Rng* rng);

// A list parameter (e.g. band edges) with one edge added, removed or moved, kept strictly
// increasing inside (lo, hi]. Returns "name [..] -> [..]" or "".
std::string PerturbList(const ParamSpec& spec, SensorSpec* sensor, Rng* rng);

// Adds `value` as an edge of a list parameter (sorted, no duplicates) when it is inside the
// domain; returns whether the list changed.
bool AddListEdge(const ParamSpec& spec, SensorSpec* sensor, double value);

// A sensor of `type` with every parameter drawn from its domain (optional ones often left at
// their defaults).
SensorSpec RandomSensor(const SensorType& type, Rng* rng);

// "[0.05, 0.2]"
std::string ListText(const std::vector<double>& values);

// Picks index i with probability weights[i] / sum (weights >= 0, sum > 0).
int PickWeighted(const std::vector<double>& weights, Rng* rng);

}  // namespace lemca::jobs::detail
