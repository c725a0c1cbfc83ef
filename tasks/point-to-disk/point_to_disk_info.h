// point-to-disk's static side (paper appendix "point-to-disk"): the predicate variables, the
// GPS and SectorRadar sensor library, and the information-theoretic cost model with its two
// cost structures, CostlyGPS (default) and CheapGPS.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/design/limits.h"
#include "engine/design/task_info.h"

namespace lemca {
namespace p2d {

inline constexpr double kRMax = 2.0;    // r_max, radial span priced by the cost model
inline constexpr double kCMem = 0.005;  // c_mem, per log2 of the history depth
inline constexpr double kTargetRadius = 0.01;
inline constexpr int kMaxHistory = lemca::kMaxHistory;  // history domain [1, kMaxHistory]
inline constexpr int kMaxBands = 32;                    // at most this many band edges

// Coefficients of one cost structure (paper's cost-structure table).
struct CostStructure {
  std::string_view name;
  double gps_base;    // c^gps_base
  double gps;         // c_gps, per bit and axis
  double radar_base;  // c^rad_base
  double ang;         // c_ang, per angular bit
  double dist;        // c_dist, per radial bit
};

// CostlyGPS first (the default), then CheapGPS.
const std::vector<CostStructure>& CostStructures();

// The structure called `name`; throws lemca::Error naming the known ones.
const CostStructure& GetCostStructure(std::string_view name);

// Resolution heuristic bits(span, sigma) = max(log2(span / sigma), 0); sigma > 0.
double Bits(double span, double sigma);

// Equivalent angular variance of s equiangular sectors: -2 ln R, R = sin(w/2)/(w/2),
// w = 2 pi / s (s >= 2; s = 1 carries no angular information).
double AngularQuantVariance(int sectors);

// Equivalent radial variance of band edges d (strictly increasing, in (0, r_max)):
// sum_i p_i w_i^2 / 12 over the bands [d_{i-1}, d_i], d_0 = 0, d_{n+1} = r_max,
// p_i = (d_i^2 - d_{i-1}^2) / r_max^2.
double RadialQuantVariance(const std::vector<double>& bands);

// Per-step cost of GPS{sigma_xy, history}:
// c_gps_base + 2 c_gps bits(2 r_max, sigma_xy) + c_mem log2 h.
double GpsCost(const CostStructure& cs, double sigma_xy, int history);

// Per-step cost of SectorRadar{sectors, bands, sigma_theta, sigma_r, history}:
// c_rad_base + c_ang bits(2 pi, sigma~_theta) + c_dist bits(r_max, sigma~_r) + c_mem log2 h,
// the angular term dropped when s = 1 and the radial term when bands = ().
double SectorRadarCost(const CostStructure& cs, int sectors, const std::vector<double>& bands,
                       double sigma_theta, double sigma_r, int history);

}  // namespace p2d

class PointToDiskInfo final : public TaskInfo {
 public:
  PointToDiskInfo();

  std::string_view name() const override { return "point-to-disk"; }
  int horizon() const override { return 500; }
  double control_dt() const override { return 0.02; }  // second (50 Hz)
  const std::vector<VariableSpec>& variables() const override { return variables_; }
  const std::vector<SensorType>& sensor_types() const override { return sensors_; }
  const std::vector<ParamSpec>& planner_params() const override { return planner_; }
  std::vector<std::string> cost_structures() const override;

  std::string CheckSensor(const SensorSpec& sensor) const override;
  int ReadingWidth(const SensorSpec& sensor) const override;
  double ModeCost(const Mode& mode, std::string_view cost_structure) const override;
  std::string CostModelText(std::string_view cost_structure) const override;

 private:
  double SensorCost(const SensorSpec& sensor, const p2d::CostStructure& cs) const;

  std::vector<VariableSpec> variables_;
  std::vector<SensorType> sensors_;
  std::vector<ParamSpec> planner_;  // empty: no planner
};

}  // namespace lemca
