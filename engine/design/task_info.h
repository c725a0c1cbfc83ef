// The static side of a task (SPEC §5): everything a design needs to be validated and priced.
// Dynamics live elsewhere (engine/sim); each task in tasks/ implements this interface and is
// listed in the registry (tasks/task_registry.h).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/design/design.h"

namespace lemca {

// An interpretable-state variable that predicates may read, with the range validation probes.
struct VariableSpec {
  std::string name;
  double lo = 0.0;
  double hi = 0.0;
  std::string doc;  // one line for the task card, with units
};

// One parameter of a sensor type (or of the clutter-nav planner).
struct ParamSpec {
  enum class Kind { kReal, kInt, kString, kRealList };
  std::string name;
  Kind kind = Kind::kReal;
  bool required = false;
  double lo = 0.0;  // numeric domain [lo, hi] (kReal/kInt; list elements)
  double hi = 0.0;
  std::vector<double> allowed;       // if non-empty, numeric value must be one of these
  std::vector<std::string> choices;  // kString: allowed values
  double default_number = 0.0;       // used when optional and omitted
  std::vector<double> default_list;
  std::string default_string;
  std::string doc;
};

// A sensor type of a task's library.
struct SensorType {
  std::string type;  // e.g. "SectorRadar"
  std::vector<ParamSpec> params;
  std::string doc;
};

class TaskInfo {
 public:
  virtual ~TaskInfo() = default;

  virtual std::string_view name() const = 0;                       // registry key
  virtual int horizon() const = 0;                                 // steps per episode
  virtual double control_dt() const = 0;                           // second per control step
  virtual const std::vector<VariableSpec>& variables() const = 0;  // predicate variables
  virtual const std::vector<SensorType>& sensor_types() const = 0;
  // planner parameters a mode must carry (empty when the task has no planner).
  virtual const std::vector<ParamSpec>& planner_params() const = 0;
  virtual std::vector<std::string> cost_structures() const = 0;  // first = default

  // Cross-parameter checks beyond per-parameter domains (e.g. bands increasing, nrays
  // divides 360). Returns "" when fine, else a message; the caller adds file:line:col.
  virtual std::string CheckSensor(const SensorSpec& sensor) const { return ""; }

  // Mode-level checks beyond each sensor (e.g. clutter-nav: exactly one Radar and a planner;
  // RF-DMC: at most one RayScan). Returns "" when fine, else a message; the caller adds
  // file:line:col of the mode.
  virtual std::string CheckMode(const Mode& mode) const { return ""; }

  // Observation width of one reading of `sensor` (before history stacking).
  virtual int ReadingWidth(const SensorSpec& sensor) const = 0;

  // Per-step cost C(Γ(σ)) of a mode under a cost structure (paper formulas). Parameters
  // are complete: the loader fills every omitted optional parameter with its default.
  virtual double ModeCost(const Mode& mode, std::string_view cost_structure) const = 0;

  // The cost model in plain words and formulas (goes into prompts and the task card).
  virtual std::string CostModelText(std::string_view cost_structure) const = 0;
};

// The cost structure `name` of the task ("" = its default, the first listed); throws
// lemca::Error "unknown cost structure 'x' for task 't'; known: ..." for an unknown name.
std::string ResolveCostStructure(const TaskInfo& info, const std::string& name);

}  // namespace lemca
