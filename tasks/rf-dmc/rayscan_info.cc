#include "tasks/rf-dmc/rayscan_info.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "engine/core/check.h"
#include "tasks/task_params.h"

namespace lemca {
namespace rfdmc {

const std::vector<double>& RayCounts() {
  static const std::vector<double> counts = [] {
    std::vector<double> out;
    for (int n = 1; n <= 360; ++n) {
      if (360 % n == 0) out.push_back(n);
    }
    return out;
  }();
  return counts;
}

double RayScanCost(const RayScanGrade& grade, int nrays, int history) {
  return (grade.rel_cost + kCMem * std::log2(history)) * nrays;
}

}  // namespace rfdmc

RayScanTaskInfo::RayScanTaskInfo(std::string name, double control_dt,
                                 std::vector<VariableSpec> variables)
    : name_(std::move(name)), control_dt_(control_dt), variables_(std::move(variables)) {
  using Kind = ParamSpec::Kind;
  // RayScan{quality, nrays, offset, history}: n equiangular rays in the x-z plane.
  SensorType scan;
  scan.type = "RayScan";
  scan.doc =
      "n equiangular rangefinder rays from the task's site; each reading is the range to the "
      "nearest surface (the enclosure or any body but the site's own) under the grade's "
      "beam-model noise, normalized to [0, 1] by z_max = 10 m";
  ParamSpec quality = RequiredParam(Kind::kString, "quality", 0, 0,
                                    "measurement quality grade, A (cleanest, costliest) .. F");
  quality.choices = {"A", "B", "C", "D", "E", "F"};
  ParamSpec nrays =
      RequiredParam(Kind::kInt, "nrays", 1, 360, "number of equispaced rays n, a divisor of 360");
  nrays.allowed = rfdmc::RayCounts();
  scan.params = {
      quality,
      nrays,
      OptionalParam(Kind::kReal, "offset", -std::numbers::pi, std::numbers::pi, 0.0,
                    "angular offset of the first ray (rad)"),
      OptionalParam(Kind::kInt, "history", 1, rfdmc::kMaxHistory, 1,
                    "number of past scans stacked (filled with the first scan at reset)"),
  };
  sensors_ = {scan};
}

std::vector<std::string> RayScanTaskInfo::cost_structures() const {
  return {std::string(rfdmc::kCostStructure)};
}

std::string RayScanTaskInfo::CheckMode(const Mode& mode) const {
  if (mode.sensors.size() > 1) {
    return fmt::format("has {} sensors; an RF-DMC mode carries at most one RayScan",
                       mode.sensors.size());
  }
  return "";
}

std::string RayScanTaskInfo::CheckSensor(const SensorSpec& sensor) const {
  const SensorType& type = FindSensorType(sensors_, sensor, name_);
  const double nrays = NumberParam(type, sensor, "nrays");
  if (!(nrays >= 1 && nrays <= 360 && nrays == std::floor(nrays) &&
        360 % static_cast<int>(nrays) == 0)) {
    return fmt::format("nrays = {} must be a divisor of 360", nrays);
  }
  if (rfdmc::FindRayScanGrade(StringParam(type, sensor, "quality")) == nullptr) {
    return "quality '" + StringParam(type, sensor, "quality") + "' must be one of A, B, C, D, E, F";
  }
  return "";
}

int RayScanTaskInfo::ReadingWidth(const SensorSpec& sensor) const {
  const SensorType& type = FindSensorType(sensors_, sensor, name_);
  return static_cast<int>(NumberParam(type, sensor, "nrays"));
}

double RayScanTaskInfo::ModeCost(const Mode& mode, std::string_view cost_structure) const {
  RequireCostStructure(*this, cost_structure);
  double cost = 0.0;  // a blind mode costs nothing
  for (const SensorSpec& sensor : mode.sensors) {
    const SensorType& type = FindSensorType(sensors_, sensor, name_);
    const std::string& quality = StringParam(type, sensor, "quality");
    const rfdmc::RayScanGrade* grade = rfdmc::FindRayScanGrade(quality);
    if (grade == nullptr) {
      throw Error("mode '" + mode.name + "': RayScan quality '" + quality +
                  "' must be one of A, B, C, D, E, F");
    }
    cost += rfdmc::RayScanCost(*grade, static_cast<int>(NumberParam(type, sensor, "nrays")),
                               static_cast<int>(NumberParam(type, sensor, "history")));
  }
  return cost;
}

std::string RayScanTaskInfo::CostModelText(std::string_view cost_structure) const {
  RequireCostStructure(*this, cost_structure);
  std::string text = fmt::format(
      "Cost model of {task}, cost structure {cs} (shared by the three RF-DMC tasks).\n"
      "Each control step, the active mode pays the per-step cost of its RayScan; a mode with\n"
      "no sensors (blind) pays 0. A design's resource cost R is the expected per-step cost of\n"
      "the modes it visits (reported per step and summed per episode of 1000 steps).\n"
      "  RayScan: C = (E(quality) + c_mem * log2(history)) * nrays,  c_mem = {mem:g}\n"
      "E(q) is the per-ray energy of grade q, normalized to grade F; it grows with the grade's\n"
      "signal-to-noise ratio, E ~ k_s z_max^4 SNR_dB^3 + k_c / z_res. Cost is linear in the\n"
      "ray count, rises steeply with quality, and history pays only a log2 storage premium.\n"
      "Grades (mixture weights of the beam model, hit noise, SNR, per-ray cost E):\n"
      "  grade  c_hit  c_max  c_rand  sigma_hit(m)  SNR_dB  E\n",
      fmt::arg("task", name_), fmt::arg("cs", rfdmc::kCostStructure),
      fmt::arg("mem", rfdmc::kCMem));
  for (const rfdmc::RayScanGrade& g : rfdmc::kRayScanGrades) {
    text += fmt::format("  {}      {:.3f}  {:.3f}  {:.3f}   {:<12g}  {:<6.1f}  {:.2f}\n", g.name,
                        g.c_hit, g.c_max, g.c_rand, g.sigma_hit, g.snr_db, g.rel_cost);
  }
  text += fmt::format(
      "All grades: c_short = 0, z_res = {:g} m, z_max = {:g} m.\n"
      "Examples: RayScan{{quality: F, nrays: 3, history: 4}} costs (1.00 + 0.5 * 2) * 3 = {:.2f};\n"
      "  RayScan{{quality: A, nrays: 360, history: 1}} costs 22.61 * 360 = {:.2f}.\n",
      rfdmc::kZRes, rfdmc::kZMax, rfdmc::RayScanCost(rfdmc::kRayScanGrades[5], 3, 4),
      rfdmc::RayScanCost(rfdmc::kRayScanGrades[0], 360, 1));
  return text;
}

}  // namespace lemca
