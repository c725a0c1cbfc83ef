// Reading a design's sensor and planner parameters against a task's declared parameter specs
// (engine/design/task_info.h). Shared by every task's static side: an omitted optional
// parameter reads as its declared default, a missing required one is a lemca::Error.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/design/design.h"
#include "engine/design/task_info.h"

namespace lemca {

// A required numeric (kReal, kInt) or string (kString, lo/hi unused) parameter spec.
ParamSpec RequiredParam(ParamSpec::Kind kind, std::string name, double lo, double hi,
                        std::string doc);

// An optional numeric parameter spec with its default.
ParamSpec OptionalParam(ParamSpec::Kind kind, std::string name, double lo, double hi,
                        double default_number, std::string doc);

// An optional list parameter spec (kRealList) whose elements lie in [lo, hi].
ParamSpec OptionalList(std::string name, double lo, double hi, std::vector<double> default_list,
                       std::string doc);

// The sensor type `sensor.type` of a library, or throws "task T (line:col): unknown sensor type
// 'X' (did you mean 'Y'?); known: A, B".
const SensorType& FindSensorType(const std::vector<SensorType>& library, const SensorSpec& sensor,
                                 std::string_view task);

// The spec of parameter `name` in `params`; throws if the task declares no such parameter.
const ParamSpec& FindParam(const std::vector<ParamSpec>& params, std::string_view owner,
                           std::string_view name);

// Scalar parameter `name` of `sensor` (kReal or kInt), or its default when omitted.
double NumberParam(const SensorType& type, const SensorSpec& sensor, std::string_view name);

// List parameter `name` of `sensor` (kRealList), or its default when omitted.
const std::vector<double>& ListParam(const SensorType& type, const SensorSpec& sensor,
                                     std::string_view name);

// String parameter `name` of `sensor` (kString), or its default when omitted.
const std::string& StringParam(const SensorType& type, const SensorSpec& sensor,
                               std::string_view name);

// Planner parameter `name` of `planner`, or its default when omitted.
double PlannerParam(const std::vector<ParamSpec>& params, const PlannerSpec& planner,
                    std::string_view name);

// "line:col" of a mark, or "" when the position is unknown.
std::string MarkText(const Mark& mark);

// Throws "task T: unknown cost structure 'X' (did you mean 'Y'?); known: ..." unless
// `cost_structure` is one of task.cost_structures().
void RequireCostStructure(const TaskInfo& task, std::string_view cost_structure);

}  // namespace lemca
