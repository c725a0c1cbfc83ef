// A small task for the design tests: variables x y r theta, a GPS and a SectorRadar like
// point-to-disk's, a Camera with a string parameter, and an optional planner.
#pragma once

#include <cmath>
#include <numbers>
#include <string>

#include "engine/design/task_info.h"

namespace lemca::test {

inline ParamSpec Param(std::string name, ParamSpec::Kind kind, bool required, double lo, double hi,
                       double default_number = 0.0) {
  ParamSpec p;
  p.name = std::move(name);
  p.kind = kind;
  p.required = required;
  p.lo = lo;
  p.hi = hi;
  p.default_number = default_number;
  return p;
}

class TestTask : public TaskInfo {
 public:
  explicit TestTask(bool with_planner = false) : with_planner_(with_planner) {
    using Kind = ParamSpec::Kind;
    const double pi = std::numbers::pi;
    variables_ = {
        {"x", -1.5, 1.5, ""}, {"y", -1.5, 1.5, ""}, {"r", 0.0, 1.5, ""}, {"theta", -pi, pi, ""}};
    ParamSpec sigma_xy = Param("sigma_xy", Kind::kReal, true, 0.0, 0.5);
    sigma_xy.allowed = {0.0, 0.01, 0.05, 0.1, 0.5};
    const ParamSpec history = Param("history", Kind::kInt, false, 1, 16, 1);
    ParamSpec bands = Param("bands", Kind::kRealList, false, 0.0, 1.0);
    bands.default_list = {};
    SensorType gps{"GPS", {sigma_xy, history}, ""};
    SensorType radar{
        "SectorRadar",
        {Param("sectors", Kind::kInt, true, 1, 360), Param("offset", Kind::kReal, false, -pi, pi),
         bands, Param("sigma_theta", Kind::kReal, false, 0.0, 0.8),
         Param("sigma_r", Kind::kReal, false, 0.0, 0.1), history},
        ""};
    ParamSpec quality = Param("quality", Kind::kString, false, 0, 0);
    quality.choices = {"A", "B", "C"};
    quality.default_string = "B";
    SensorType camera{"Camera", {quality}, ""};
    sensors_ = {gps, radar, camera};
    if (with_planner_) {
      ParamSpec samples = Param("n_samples", Kind::kInt, true, 0, 0);
      samples.allowed = {256, 512, 1024};
      planner_ = {samples, Param("n_iters", Kind::kInt, true, 1, 5),
                  Param("horizon", Kind::kReal, false, 2.0, 5.0, 2.0),
                  Param("period", Kind::kInt, false, 1, 20, 1)};
    }
  }

  std::string_view name() const override { return with_planner_ ? "test-planner" : "test-task"; }
  int horizon() const override { return 500; }
  double control_dt() const override { return 0.02; }
  const std::vector<VariableSpec>& variables() const override { return variables_; }
  const std::vector<SensorType>& sensor_types() const override { return sensors_; }
  const std::vector<ParamSpec>& planner_params() const override { return planner_; }
  std::vector<std::string> cost_structures() const override { return {"Flat", "Steep"}; }

  std::string CheckSensor(const SensorSpec& sensor) const override {
    const auto it = sensor.lists.find("bands");
    if (it == sensor.lists.end()) return "";
    for (size_t i = 1; i < it->second.size(); ++i) {
      if (!(it->second[i] > it->second[i - 1])) return "bands must be strictly increasing";
    }
    return "";
  }

  std::string CheckMode(const Mode& mode) const override {
    return mode.sensors.size() > 2 ? "at most two sensors per mode" : "";
  }

  int ReadingWidth(const SensorSpec& sensor) const override { return 2; }

  // history-free toy cost: 1 per GPS, sectors/100 per radar; doubled under Steep.
  double ModeCost(const Mode& mode, std::string_view cost_structure) const override {
    double cost = 0.0;
    for (const SensorSpec& s : mode.sensors) {
      cost += s.type == "GPS" ? 1.0 : s.type == "SectorRadar" ? s.numbers.at("sectors") / 100 : 0.5;
    }
    return cost_structure == "Steep" ? 2.0 * cost : cost;
  }

  std::string CostModelText(std::string_view) const override { return "toy"; }

 private:
  bool with_planner_;
  std::vector<VariableSpec> variables_;
  std::vector<SensorType> sensors_;
  std::vector<ParamSpec> planner_;
};

// the SPEC §3 example design on the test task.
inline const char* kSpecExample = R"(task: test-task            # the registry key
name: braking-two-mode
rationale: |
  Sense coarse sectors far out, switch sensing off inside the disk.
modes:
  approach:
    sensors:
      - {type: SectorRadar, sectors: 8, offset: 0.0, bands: [0.05, 0.2, 0.5],
         sigma_theta: 0.0, sigma_r: 0.0, history: 1}
  inside:
    sensors: []
transitions:
  - {from: approach, to: inside, when: "r < 0.01"}
  - {from: inside, to: approach, when: "r >= 0.01"}
initial:
  - {mode: inside, when: "r < 0.01"}
  - {mode: approach}
)";

}  // namespace lemca::test
