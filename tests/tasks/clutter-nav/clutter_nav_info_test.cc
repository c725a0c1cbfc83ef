// clutter-nav cost model (paper appendix clutter-nav, "Design Space and Cost Model") pinned
// against hand-computed values, and the 25 seed monoliths checked against the 768-point grid.
#include "tasks/clutter-nav/clutter_nav_info.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "engine/core/check.h"
#include "tests/tasks/spec_builders.h"

using Catch::Matchers::Contains;
using lemca::ClutterNavInfo;
using lemca::nav::ConfigurationCost;
using lemca::testing::MakeMode;
using lemca::testing::Planner;
using lemca::testing::Sensor;

namespace {

constexpr double kPi = std::numbers::pi;

lemca::Mode NavMode(double r0, double max_range, double fov, double n, double i, double horizon,
                    double period) {
  lemca::Mode mode =
      MakeMode("m", {Sensor("Radar", {{"R0", r0}, {"max_range", max_range}, {"fov", fov}})});
  mode.planner = Planner(n, i, horizon, period);
  return mode;
}

double Cost(double r0, double max_range, double fov, double n, double i, double horizon,
            double period) {
  return ClutterNavInfo().ModeCost(NavMode(r0, max_range, fov, n, i, horizon, period), "Default");
}

// the number right after the only occurrence of `key` in `text` (NaN when absent or repeated).
double NumberAfter(const std::string& text, const std::string& key) {
  const size_t at = text.find(key);
  if (at == std::string::npos || text.find(key, at + 1) != std::string::npos) return std::nan("");
  return std::strtod(text.c_str() + at + key.size(), nullptr);
}

}  // namespace

TEST_CASE("nav task facts follow the paper", "[tasks][nav]") {
  const ClutterNavInfo info;
  CHECK(info.name() == "clutter-nav");
  CHECK(info.horizon() == 500);
  CHECK(info.control_dt() == Approx(0.05));  // 20 Hz
  CHECK(info.cost_structures() == std::vector<std::string>{"Default"});
  std::vector<std::string> names;
  for (const auto& v : info.variables()) names.push_back(v.name);
  CHECK(names == std::vector<std::string>{"min_range", "n_detections", "nearest_bearing",
                                          "max_closing_speed", "goal_dist", "goal_bearing"});
  std::vector<std::string> planner;
  for (const auto& p : info.planner_params()) planner.push_back(p.name);
  CHECK(planner == std::vector<std::string>{"n_samples", "n_iters", "horizon", "period"});
  CHECK(info.planner_params()[0].allowed == std::vector<double>{256, 512, 1024});
}

TEST_CASE("nav cost of the reference configuration", "[tasks][nav]") {
  // R0 2, max_range 10, fov pi/3, 256 x 1 x 2 s, period 1: every term is its reference,
  // sensor (2/2)^2 = 1, coverage 0.5*100*(pi/3) / A_ref = 1, compute 512/512 = 1;
  // C = 1*1 + 0.5*1 + 1*1 = 2.5.
  CHECK(Cost(2, 10, kPi / 3, 256, 1, 2, 1) == Approx(2.5));
}

TEST_CASE("nav cost amortizes over the re-plan period", "[tasks][nav]") {
  // the same configuration re-planned every 10 steps: 2.5 / 10 = 0.25.
  CHECK(Cost(2, 10, kPi / 3, 256, 1, 2, 10) == Approx(0.25));
  // R0 8, max_range 15, fov 2pi, 512 x 3 x 3 s, period 4: sensor (8/2)^2 = 16;
  // coverage 0.5*225*2pi / (50pi/3) = 13.5 -> 0.5*13.5 = 6.75; compute 4608/512 = 9;
  // (16 + 6.75 + 9) / 4 = 7.9375.
  CHECK(Cost(8, 15, 2 * kPi, 512, 3, 3, 4) == Approx(7.9375));
  // the dearest grid point: R0 50, 15, 2pi, 1024 x 5 x 5 s, period 1:
  // 625 + 6.75 + 25600/512 = 681.75.
  CHECK(Cost(50, 15, 2 * kPi, 1024, 5, 5, 1) == Approx(681.75));
  // period 20 (the domain's end) on the dearest: 681.75 / 20 = 34.0875.
  CHECK(Cost(50, 15, 2 * kPi, 1024, 5, 5, 20) == Approx(34.0875));
}

TEST_CASE("nav modes are exactly one radar plus a planner", "[tasks][nav]") {
  const ClutterNavInfo info;
  CHECK(info.CheckMode(NavMode(2, 10, kPi / 3, 256, 1, 2, 1)).empty());
  lemca::Mode blind = MakeMode("blind", {});
  blind.planner = Planner(256, 1, 2, 1);
  CHECK_THAT(info.CheckMode(blind), Contains("exactly one Radar"));
  CHECK_THROWS_WITH(info.ModeCost(blind, "Default"), Contains("exactly one Radar"));
  lemca::Mode two = NavMode(2, 10, kPi / 3, 256, 1, 2, 1);
  two.sensors.push_back(two.sensors.front());
  CHECK_THAT(info.CheckMode(two), Contains("2 sensors"));
  lemca::Mode no_planner = NavMode(2, 10, kPi / 3, 256, 1, 2, 1);
  no_planner.planner.reset();
  CHECK_THAT(info.CheckMode(no_planner), Contains("no planner"));
  CHECK_THROWS_WITH(info.ModeCost(NavMode(2, 10, kPi / 3, 256, 1, 2, 1), "CostlyGPS"),
                    Contains("unknown cost structure 'CostlyGPS'"));
}

TEST_CASE("nav reading width is four values per 1-degree bin of the fov", "[tasks][nav]") {
  const ClutterNavInfo info;
  auto radar = [](double fov) {
    return Sensor("Radar", {{"R0", 2}, {"max_range", 10}, {"fov", fov}});
  };
  CHECK(info.ReadingWidth(radar(kPi / 3)) == 4 * 60);
  CHECK(info.ReadingWidth(radar(2 * kPi)) == 4 * 360);
  CHECK(info.ReadingWidth(radar(kPi / 2 + 0.001)) == 4 * 91);
}

TEST_CASE("nav grid has the paper's 768 configurations", "[tasks][nav]") {
  const std::vector<lemca::nav::Configuration> grid = lemca::nav::MonolithGrid();
  REQUIRE(grid.size() == 768);  // 3 * 4 * 2 * 2 * 2 * 2 * 4
  double lo = 1e9, hi = 0;
  for (const auto& c : grid) {
    lo = std::min(lo, ConfigurationCost(c));
    hi = std::max(hi, ConfigurationCost(c));
  }
  CHECK(lo == Approx(0.25));    // the reference configuration at period 10
  CHECK(hi == Approx(681.75));  // everything at its largest, period 1
  // nesting order: index 0 is all-smallest, index 1 only changes the period (innermost).
  CHECK(grid[0].period == 1);
  CHECK(grid[1].period == 4);
  CHECK(grid[1].n_iters == 1);
  CHECK(grid[767].n_iters == 5);
  CHECK(grid[767].period == 10);
}

TEST_CASE("nav seed files are the 25 evenly spaced cost quantiles of the grid", "[tasks][nav]") {
  const std::vector<int> seeds = lemca::nav::SeedGridIndices();
  REQUIRE(seeds.size() == 25);
  const std::vector<lemca::nav::Configuration> grid = lemca::nav::MonolithGrid();
  CHECK(ConfigurationCost(grid[seeds.front()]) == Approx(0.25));
  CHECK(ConfigurationCost(grid[seeds.back()]) == Approx(681.75));
  for (size_t k = 1; k < seeds.size(); ++k) {
    CHECK(ConfigurationCost(grid[seeds[k - 1]]) <= ConfigurationCost(grid[seeds[k]]));
  }
  CHECK(std::set<int>(seeds.begin(), seeds.end()).size() == 25);

  // each seed file names its grid index in its header and carries that configuration.
  const std::filesystem::path dir =
      std::filesystem::path(LEMCA_SOURCE_DIR) / "tasks" / "clutter-nav" / "seeds";
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() == 25);
  for (size_t k = 0; k < files.size(); ++k) {
    INFO(files[k]);
    std::ifstream in(files[k]);
    std::stringstream text;
    text << in.rdbuf();
    const auto& c = grid[seeds[k]];
    CHECK_THAT(text.str(), Contains("# grid index " + std::to_string(seeds[k]) + " (0-based)"));
    CHECK(NumberAfter(text.str(), "R0: ") == c.r0);
    CHECK(NumberAfter(text.str(), "max_range: ") == c.max_range);
    CHECK(NumberAfter(text.str(), "fov: ") == c.fov);  // exact: written with 17 digits
    CHECK(NumberAfter(text.str(), "n_samples: ") == c.n_samples);
    CHECK(NumberAfter(text.str(), "n_iters: ") == c.n_iters);
    CHECK(NumberAfter(text.str(), "horizon: ") == c.horizon);
    CHECK(NumberAfter(text.str(), "period: ") == c.period);
  }
}
