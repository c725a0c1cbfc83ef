#include "tasks/clutter-nav/clutter_nav_info.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "engine/core/check.h"
#include "tasks/task_params.h"

namespace lemca {
namespace nav {

double ConfigurationCost(const Configuration& c) {
  const double sensor = (c.r0 / kRRef) * (c.r0 / kRRef);
  const double coverage = 0.5 * c.max_range * c.max_range * c.fov / kARef;
  const double compute = static_cast<double>(c.n_samples) * c.n_iters * c.horizon / kFRef;
  return (kWSensor * sensor + kWCoverage * coverage + kWCompute * compute) / c.period;
}

std::vector<Configuration> MonolithGrid() {
  const double pi = std::numbers::pi;
  std::vector<Configuration> grid;
  grid.reserve(768);
  for (int n_iters : {1, 3, 5}) {
    for (double r0 : {2.0, 8.0, 10.0, 50.0}) {
      for (double max_range : {10.0, 15.0}) {
        for (int n_samples : {256, 1024}) {
          for (double fov : {pi / 3.0, 2.0 * pi}) {
            for (double horizon : {2.0, 5.0}) {
              for (int period : {1, 4, 8, 10}) {
                grid.push_back({r0, max_range, fov, n_samples, n_iters, horizon, period});
              }
            }
          }
        }
      }
    }
  }
  return grid;
}

std::vector<int> SeedGridIndices() {
  const std::vector<Configuration> grid = MonolithGrid();
  std::vector<double> cost(grid.size());
  for (size_t i = 0; i < grid.size(); ++i) cost[i] = ConfigurationCost(grid[i]);
  // sort by cost, ties by grid index, then take evenly spaced sorted positions.
  std::vector<int> order(grid.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return cost[a] < cost[b]; });
  constexpr int kSeeds = 25;
  const int last = static_cast<int>(grid.size()) - 1;
  std::vector<int> seeds;
  for (int k = 0; k < kSeeds; ++k) {
    const int position =
        static_cast<int>(std::lround(static_cast<double>(k) * last / (kSeeds - 1)));
    seeds.push_back(order[position]);
  }
  return seeds;
}

}  // namespace nav

ClutterNavInfo::ClutterNavInfo() {
  const double pi = std::numbers::pi;
  // what the current mode's own noisy detections show, plus the exact compass.
  variables_ = {
      {"min_range", 0.0, 15.0,
       "range of the nearest detection (m); the mode's max_range when nothing is detected"},
      {"n_detections", 0.0, 64.0, "number of detections in the latest scan (incl. spurious)"},
      {"nearest_bearing", -pi, pi,
       "bearing of the nearest detection (rad, ego frame, 0 = ahead, + = left); 0 when none"},
      {"max_closing_speed", -10.0, 10.0,
       "largest closing speed -v_r over the detections (m/s, > 0 = approaching); 0 when none"},
      {"goal_dist", 0.0, 30.0, "distance to the goal from the compass (m)"},
      {"goal_bearing", -pi, pi, "bearing of the goal from the compass (rad, ego frame)"},
  };

  // Radar{R0, max_range, fov}: every parameter required, one configuration per mode.
  using Kind = ParamSpec::Kind;
  SensorType radar;
  radar.type = "Radar";
  radar.doc =
      "ego-centric detections (range, bearing, size, radial velocity) of obstacles within "
      "max_range and |bearing| <= fov / 2, nearest per 1-degree bin; detection probability "
      "and noise set by R0";
  radar.params = {
      RequiredParam(Kind::kReal, "R0", 2.0, 50.0,
                    "sensor power: reliable-detection range (m), SNR proxy (R0 / r)^4"),
      RequiredParam(Kind::kReal, "max_range", 5.0, 15.0, "range cutoff for detections (m)"),
      RequiredParam(Kind::kReal, "fov", pi / 3.0, 2.0 * pi,
                    "angular field of view (rad), centred ahead; 2 pi = all round"),
  };
  sensors_ = {radar};

  // planner{n_samples, n_iters, horizon, period}: every parameter required.
  ParamSpec n_samples =
      RequiredParam(Kind::kInt, "n_samples", 256, 1024, "MPPI rollouts per refinement iteration");
  n_samples.allowed = {256, 512, 1024};
  planner_ = {
      n_samples,
      RequiredParam(Kind::kInt, "n_iters", 1, 5, "MPPI refinement iterations per re-plan"),
      RequiredParam(Kind::kReal, "horizon", 2.0, 5.0, "planning horizon (s)"),
      RequiredParam(Kind::kInt, "period", 1, 20,
                    "control steps between re-plans (amortizes sensing and compute)"),
  };
}

std::string ClutterNavInfo::CheckMode(const Mode& mode) const {
  if (mode.sensors.size() != 1) {
    return fmt::format("has {} sensors; a clutter-nav mode carries exactly one Radar",
                       mode.sensors.size());
  }
  if (!mode.planner.has_value()) {
    return "has no planner; a clutter-nav mode needs planner: {n_samples, n_iters, horizon, "
           "period}";
  }
  return "";
}

int ClutterNavInfo::ReadingWidth(const SensorSpec& sensor) const {
  const SensorType& type = FindSensorType(sensors_, sensor, name());
  // one (range, bearing, size, radial velocity) slot per 1-degree bin inside the fov.
  const double degrees = NumberParam(type, sensor, "fov") * 180.0 / std::numbers::pi;
  const int bins = std::clamp(static_cast<int>(std::ceil(degrees - 1e-9)), 1, 360);
  return 4 * bins;
}

nav::Configuration ClutterNavInfo::ModeConfiguration(const Mode& mode) const {
  const std::string problem = CheckMode(mode);
  if (!problem.empty()) throw Error("mode '" + mode.name + "': " + problem);
  const SensorSpec& sensor = mode.sensors.front();
  const SensorType& type = FindSensorType(sensors_, sensor, name());
  const PlannerSpec& planner = *mode.planner;
  nav::Configuration c;
  c.r0 = NumberParam(type, sensor, "R0");
  c.max_range = NumberParam(type, sensor, "max_range");
  c.fov = NumberParam(type, sensor, "fov");
  c.n_samples = static_cast<int>(PlannerParam(planner_, planner, "n_samples"));
  c.n_iters = static_cast<int>(PlannerParam(planner_, planner, "n_iters"));
  c.horizon = PlannerParam(planner_, planner, "horizon");
  c.period = static_cast<int>(PlannerParam(planner_, planner, "period"));
  if (c.period < 1) throw Error("mode '" + mode.name + "': planner period must be >= 1");
  return c;
}

double ClutterNavInfo::ModeCost(const Mode& mode, std::string_view cost_structure) const {
  RequireCostStructure(*this, cost_structure);
  // every mode is one configuration: there is no blind clutter-nav mode.
  return nav::ConfigurationCost(ModeConfiguration(mode));
}

std::string ClutterNavInfo::CostModelText(std::string_view cost_structure) const {
  RequireCostStructure(*this, cost_structure);
  std::string text = fmt::format(
      "Cost model of clutter-nav, cost structure {cs}.\n"
      "Each control step, the active mode pays the per-step cost of its Configuration (its\n"
      "Radar plus its MPPI planner budget). A design's resource cost R is the expected\n"
      "per-step cost of the modes it visits (reported per step and summed per episode).\n"
      "  C = (1 / period) * ( w_s * (R0 / R_ref)^2\n"
      "                     + w_c * (0.5 * max_range^2 * fov) / A_ref\n"
      "                     + w_p * (n_samples * n_iters * horizon) / F_ref )\n"
      "The three terms are sensor power, coverage area and planner compute; a longer re-plan\n"
      "period amortizes all three, at the risk of acting on a stale plan and stale detections.\n"
      "Coefficients: w_s = {ws:g}, w_c = {wc:g}, w_p = {wp:g}; R_ref = {rref:g} m,\n"
      "  A_ref = 0.5 * 10^2 * (pi / 3) = {aref:.4f} (a 10 m, 60-degree wedge),\n"
      "  F_ref = 256 * 1 * 2.0 = {fref:g} (the smallest rollout budget).\n",
      fmt::arg("cs", nav::kCostStructure), fmt::arg("ws", nav::kWSensor),
      fmt::arg("wc", nav::kWCoverage), fmt::arg("wp", nav::kWCompute), fmt::arg("rref", nav::kRRef),
      fmt::arg("aref", nav::kARef), fmt::arg("fref", nav::kFRef));

  // a few representative per-step costs, computed by the formula above.
  const double pi = std::numbers::pi;
  text += "Examples:\n";
  const auto example = [&](const nav::Configuration& c) {
    text += fmt::format(
        "  R0 {:g}, max_range {:g}, fov {:.4f}, n_samples {}, n_iters {}, horizon {:g}, "
        "period {}: {:.4f}\n",
        c.r0, c.max_range, c.fov, c.n_samples, c.n_iters, c.horizon, c.period,
        nav::ConfigurationCost(c));
  };
  example({2, 10, pi / 3, 256, 1, 2, 1});
  example({2, 10, pi / 3, 256, 1, 2, 10});
  example({8, 15, 2 * pi, 512, 3, 3, 4});
  example({50, 15, 2 * pi, 1024, 5, 5, 1});
  return text;
}

}  // namespace lemca
