#include "tasks/task_params.h"

#include <algorithm>

#include "engine/core/check.h"
#include "engine/core/spellcheck.h"

namespace lemca {
namespace {

// " (line:col)" suffix for messages, empty when the position is unknown.
std::string At(const Mark& mark) {
  const std::string text = MarkText(mark);
  return text.empty() ? "" : " (" + text + ")";
}

// the declared default of an omitted parameter, or an error when it is required.
const ParamSpec& OptionalOrThrow(const ParamSpec& spec, std::string_view owner, const Mark& mark) {
  if (spec.required) {
    throw Error(std::string(owner) + At(mark) + ": missing required parameter '" + spec.name + "'");
  }
  return spec;
}

}  // namespace

ParamSpec RequiredParam(ParamSpec::Kind kind, std::string name, double lo, double hi,
                        std::string doc) {
  ParamSpec spec;
  spec.name = std::move(name);
  spec.kind = kind;
  spec.required = true;
  spec.lo = lo;
  spec.hi = hi;
  spec.doc = std::move(doc);
  return spec;
}

ParamSpec OptionalParam(ParamSpec::Kind kind, std::string name, double lo, double hi,
                        double default_number, std::string doc) {
  ParamSpec spec = RequiredParam(kind, std::move(name), lo, hi, std::move(doc));
  spec.required = false;
  spec.default_number = default_number;
  return spec;
}

ParamSpec OptionalList(std::string name, double lo, double hi, std::vector<double> default_list,
                       std::string doc) {
  ParamSpec spec =
      RequiredParam(ParamSpec::Kind::kRealList, std::move(name), lo, hi, std::move(doc));
  spec.required = false;
  spec.default_list = std::move(default_list);
  return spec;
}

std::string MarkText(const Mark& mark) {
  if (mark.line <= 0) return "";
  return std::to_string(mark.line) + ":" + std::to_string(mark.column);
}

void RequireCostStructure(const TaskInfo& task, std::string_view cost_structure) {
  const std::vector<std::string> known = task.cost_structures();
  if (std::find(known.begin(), known.end(), cost_structure) != known.end()) return;
  throw Error("task " + std::string(task.name()) + ": " +
              UnknownName("cost structure", cost_structure, known));
}

const SensorType& FindSensorType(const std::vector<SensorType>& library, const SensorSpec& sensor,
                                 std::string_view task) {
  std::vector<std::string> known;
  for (const SensorType& type : library) {
    if (type.type == sensor.type) return type;
    known.push_back(type.type);
  }
  throw Error("task " + std::string(task) + At(sensor.mark) + ": " +
              UnknownName("sensor type", sensor.type, known));
}

const ParamSpec& FindParam(const std::vector<ParamSpec>& params, std::string_view owner,
                           std::string_view name) {
  for (const ParamSpec& spec : params) {
    if (spec.name == name) return spec;
  }
  throw Error(std::string(owner) + " declares no parameter '" + std::string(name) + "'");
}

double NumberParam(const SensorType& type, const SensorSpec& sensor, std::string_view name) {
  const ParamSpec& spec = FindParam(type.params, type.type, name);
  LEMCA_CHECK(spec.kind == ParamSpec::Kind::kReal || spec.kind == ParamSpec::Kind::kInt,
              type.type + "." + spec.name + " is not a number");
  const auto it = sensor.numbers.find(spec.name);
  if (it != sensor.numbers.end()) return it->second;
  return OptionalOrThrow(spec, type.type, sensor.mark).default_number;
}

const std::vector<double>& ListParam(const SensorType& type, const SensorSpec& sensor,
                                     std::string_view name) {
  const ParamSpec& spec = FindParam(type.params, type.type, name);
  LEMCA_CHECK(spec.kind == ParamSpec::Kind::kRealList,
              type.type + "." + spec.name + " is not a list");
  const auto it = sensor.lists.find(spec.name);
  if (it != sensor.lists.end()) return it->second;
  return OptionalOrThrow(spec, type.type, sensor.mark).default_list;
}

const std::string& StringParam(const SensorType& type, const SensorSpec& sensor,
                               std::string_view name) {
  const ParamSpec& spec = FindParam(type.params, type.type, name);
  LEMCA_CHECK(spec.kind == ParamSpec::Kind::kString,
              type.type + "." + spec.name + " is not a string");
  const auto it = sensor.strings.find(spec.name);
  if (it != sensor.strings.end()) return it->second;
  return OptionalOrThrow(spec, type.type, sensor.mark).default_string;
}

double PlannerParam(const std::vector<ParamSpec>& params, const PlannerSpec& planner,
                    std::string_view name) {
  const ParamSpec& spec = FindParam(params, "planner", name);
  const auto it = planner.numbers.find(spec.name);
  if (it != planner.numbers.end()) return it->second;
  return OptionalOrThrow(spec, "planner", planner.mark).default_number;
}

}  // namespace lemca
