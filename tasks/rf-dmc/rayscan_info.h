// The static side shared by the three RF-DMC tasks (cartpole-swingup, cup-catch, finger-spin):
// the RayScan sensor library and its cost model C = (E(q) + c_mem log2 h) * n (paper appendix
// RF-DMC, "Cost Model"). Each task adds its name, rate and predicate variables.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/design/limits.h"
#include "engine/design/task_info.h"
#include "tasks/rf-dmc/rayscan_grades.h"

namespace lemca {
namespace rfdmc {

inline constexpr double kCMem = 0.5;                    // per log2 of the history depth, per ray
inline constexpr int kMaxHistory = lemca::kMaxHistory;  // history domain [1, kMaxHistory]
inline constexpr std::string_view kCostStructure = "RayScan";

// The 24 divisors of 360: the allowed ray counts.
const std::vector<double>& RayCounts();

// Per-step cost of RayScan{quality, nrays, history}: (E(q) + c_mem log2 h) * n.
double RayScanCost(const RayScanGrade& grade, int nrays, int history);

}  // namespace rfdmc

class RayScanTaskInfo : public TaskInfo {
 public:
  RayScanTaskInfo(std::string name, double control_dt, std::vector<VariableSpec> variables);

  std::string_view name() const override { return name_; }
  int horizon() const override { return 1000; }
  double control_dt() const override { return control_dt_; }  // second
  const std::vector<VariableSpec>& variables() const override { return variables_; }
  const std::vector<SensorType>& sensor_types() const override { return sensors_; }
  const std::vector<ParamSpec>& planner_params() const override { return planner_; }
  std::vector<std::string> cost_structures() const override;

  std::string CheckMode(const Mode& mode) const override;
  std::string CheckSensor(const SensorSpec& sensor) const override;
  int ReadingWidth(const SensorSpec& sensor) const override;
  double ModeCost(const Mode& mode, std::string_view cost_structure) const override;
  std::string CostModelText(std::string_view cost_structure) const override;

 private:
  std::string name_;
  double control_dt_;  // second
  std::vector<VariableSpec> variables_;
  std::vector<SensorType> sensors_;
  std::vector<ParamSpec> planner_;  // empty: no planner
};

}  // namespace lemca
