// Small builders for hand-made sensors and modes in the task tests.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "engine/design/design.h"

namespace lemca::testing {

inline SensorSpec Sensor(std::string type, std::map<std::string, double> numbers,
                         std::map<std::string, std::vector<double>> lists = {},
                         std::map<std::string, std::string> strings = {}) {
  SensorSpec sensor;
  sensor.type = std::move(type);
  sensor.numbers = std::move(numbers);
  sensor.lists = std::move(lists);
  sensor.strings = std::move(strings);
  return sensor;
}

inline Mode MakeMode(std::string name, std::vector<SensorSpec> sensors) {
  Mode mode;
  mode.name = std::move(name);
  mode.sensors = std::move(sensors);
  return mode;
}

inline PlannerSpec Planner(double n_samples, double n_iters, double horizon, double period) {
  PlannerSpec planner;
  planner.numbers = {
      {"n_samples", n_samples}, {"n_iters", n_iters}, {"horizon", horizon}, {"period", period}};
  return planner;
}

}  // namespace lemca::testing
