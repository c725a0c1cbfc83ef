// clutter-nav's static side (paper appendix clutter-nav): each mode is one Configuration, a
// Radar{R0, max_range, fov} plus an MPPI planner budget {n_samples, n_iters, horizon, period},
// priced by C = (1/p)(w_s (R0/R_ref)^2 + w_c (0.5 max_range^2 fov)/A_ref
//                     + w_p (n_samples n_iters horizon)/F_ref).
#pragma once

#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "engine/design/task_info.h"

namespace lemca {
namespace nav {

inline constexpr std::string_view kCostStructure = "Default";
inline constexpr double kRRef = 2.0;  // m, sensor power reference
inline constexpr double kARef = 0.5 * 10.0 * 10.0 * (std::numbers::pi / 3.0);  // wedge area
inline constexpr double kFRef = 256.0 * 1.0 * 2.0;  // rollouts * iters * s
inline constexpr double kWSensor = 1.0;
inline constexpr double kWCoverage = 0.5;
inline constexpr double kWCompute = 1.0;

// One mode's joint sensor + planner configuration.
struct Configuration {
  double r0 = 2.0;                      // m, reliable-detection range (sensor power)
  double max_range = 5.0;               // m, range cutoff
  double fov = std::numbers::pi / 3.0;  // rad, field of view
  int n_samples = 256;                  // MPPI rollouts per iteration
  int n_iters = 1;                      // MPPI refinement iterations per re-plan
  double horizon = 2.0;                 // second, planning horizon
  int period = 1;                       // control steps between re-plans
};

// Per-step cost of a configuration (paper formula above).
double ConfigurationCost(const Configuration& c);

// The monolith sweep of the paper's setup: 768 configurations, the grid
// n_iters {1,3,5} x R0 {2,8,10,50} x max_range {10,15} x n_samples {256,1024}
// x fov {pi/3, 2 pi} x horizon {2,5} x period {1,4,8,10}, enumerated in that nesting order
// (n_iters outermost, period innermost).
std::vector<Configuration> MonolithGrid();

// The 25 seed monoliths: grid configurations sorted by (cost, grid index), taken at the
// sorted positions round(k * 767 / 24), k = 0..24 (evenly spaced cost quantiles, min and max
// included). Returns grid indices in increasing cost order.
std::vector<int> SeedGridIndices();

}  // namespace nav

class ClutterNavInfo final : public TaskInfo {
 public:
  ClutterNavInfo();

  std::string_view name() const override { return "clutter-nav"; }
  int horizon() const override { return 500; }
  double control_dt() const override { return 0.05; }  // second (20 Hz)
  const std::vector<VariableSpec>& variables() const override { return variables_; }
  const std::vector<SensorType>& sensor_types() const override { return sensors_; }
  const std::vector<ParamSpec>& planner_params() const override { return planner_; }
  std::vector<std::string> cost_structures() const override {
    return {std::string(nav::kCostStructure)};
  }

  std::string CheckMode(const Mode& mode) const override;
  int ReadingWidth(const SensorSpec& sensor) const override;
  double ModeCost(const Mode& mode, std::string_view cost_structure) const override;
  std::string CostModelText(std::string_view cost_structure) const override;

  // The configuration a (complete, checked) mode describes.
  nav::Configuration ModeConfiguration(const Mode& mode) const;

 private:
  std::vector<VariableSpec> variables_;
  std::vector<SensorType> sensors_;
  std::vector<ParamSpec> planner_;
};

}  // namespace lemca
