// point-to-disk cost model pinned against values worked out by hand from the paper's formulas
// (appendix point-to-disk, "Cost Model"): every expected number below is literal, with its
// arithmetic in the comment above it.
#include "tasks/point-to-disk/point_to_disk_info.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "engine/core/check.h"
#include "tests/tasks/spec_builders.h"

using Catch::Matchers::Contains;
using lemca::Mode;
using lemca::PointToDiskInfo;
using lemca::testing::MakeMode;
using lemca::testing::Sensor;

namespace {

constexpr double kTol = 1e-6;

double Cost(const lemca::SensorSpec& sensor, const char* cs) {
  return PointToDiskInfo().ModeCost(MakeMode("m", {sensor}), cs);
}

lemca::SensorSpec Gps(double sigma_xy, double history = 1) {
  return Sensor("GPS", {{"sigma_xy", sigma_xy}, {"history", history}});
}

lemca::SensorSpec Radar(double sectors, std::vector<double> bands = {}, double sigma_theta = 0,
                        double sigma_r = 0, double history = 1) {
  return Sensor("SectorRadar",
                {{"sectors", sectors},
                 {"offset", 0.0},
                 {"sigma_theta", sigma_theta},
                 {"sigma_r", sigma_r},
                 {"history", history}},
                {{"bands", bands}});
}

}  // namespace

TEST_CASE("p2d task facts follow the paper", "[tasks][p2d]") {
  const PointToDiskInfo info;
  CHECK(info.name() == "point-to-disk");
  CHECK(info.horizon() == 500);
  CHECK(info.control_dt() == Approx(0.02));  // 50 Hz
  std::vector<std::string> names;
  for (const auto& v : info.variables()) names.push_back(v.name);
  CHECK(names == std::vector<std::string>{"x", "y", "r", "theta"});
  CHECK(info.cost_structures() == std::vector<std::string>{"CostlyGPS", "CheapGPS"});
  CHECK(info.planner_params().empty());
}

TEST_CASE("p2d bits heuristic clips at zero", "[tasks][p2d]") {
  // log2(4 / 0.5) = log2(8) = 3; log2(1 / 2) < 0 -> 0.
  CHECK(lemca::p2d::Bits(4.0, 0.5) == Approx(3.0));
  CHECK(lemca::p2d::Bits(1.0, 2.0) == 0.0);
  CHECK_THROWS_AS(lemca::p2d::Bits(1.0, 0.0), lemca::Error);
}

TEST_CASE("p2d GPS cost under both structures", "[tasks][p2d]") {
  // sigma 0.5: bits(2 r_max = 4, 0.5) = log2(8) = 3; CostlyGPS 0.01 + 2*0.01*3 = 0.07.
  CHECK(Cost(Gps(0.5), "CostlyGPS") == Approx(0.07).margin(kTol));
  // sigma 0.01: bits = log2(400) = 8.643856; CostlyGPS 0.01 + 0.02*8.643856 = 0.182877;
  // CheapGPS has c_gps_base 0.02: 0.02 + 0.172877 = 0.192877.
  CHECK(Cost(Gps(0.01), "CostlyGPS") == Approx(0.182877).margin(kTol));
  CHECK(Cost(Gps(0.01), "CheapGPS") == Approx(0.192877).margin(kTol));
  // sigma 1e-6: bits = log2(4e6) = 21.931569; 0.01 + 0.02*21.931569 = 0.448631 (Cheap 0.458631).
  CHECK(Cost(Gps(1e-6), "CostlyGPS") == Approx(0.448631).margin(kTol));
  CHECK(Cost(Gps(1e-6), "CheapGPS") == Approx(0.458631).margin(kTol));
}

TEST_CASE("p2d history pays c_mem log2 h", "[tasks][p2d]") {
  // GPS sigma 0.05, h 5: bits = log2(80) = 6.321928 -> 0.02*6.321928 = 0.126439;
  // storage 0.005*log2(5) = 0.005*2.321928 = 0.011610; total 0.01 + 0.126439 + 0.011610.
  CHECK(Cost(Gps(0.05, 5), "CostlyGPS") == Approx(0.148048).margin(kTol));
  CHECK(Cost(Gps(0.05, 5), "CheapGPS") == Approx(0.158048).margin(kTol));
  // history 1 adds nothing: log2(1) = 0; history 64 adds 0.005*6 = 0.03.
  CHECK(Cost(Gps(0.5, 64), "CostlyGPS") - Cost(Gps(0.5, 1), "CostlyGPS") ==
        Approx(0.03).margin(kTol));
  // the radar's storage term is the same: s 1, no bands, h 4 -> 0.01 + 0.005*2 = 0.02.
  CHECK(Cost(Radar(1, {}, 0, 0, 4), "CostlyGPS") == Approx(0.02).margin(kTol));
}

TEST_CASE("p2d sector radar angular channel", "[tasks][p2d]") {
  // s 8, sigma_theta 0: w = 2pi/8 = pi/4, R = sin(pi/8)/(pi/8) = 0.382683/0.392699 = 0.974495,
  // var = -2 ln R = 0.051671, sigma = 0.227313, bits = log2(2pi/0.227313) = 4.788746.
  CHECK(lemca::p2d::AngularQuantVariance(8) == Approx(0.051671).margin(kTol));
  CHECK(Cost(Radar(8), "CostlyGPS") == Approx(0.01 + 0.01 * 4.788746).margin(kTol));  // 0.057887
  CHECK(Cost(Radar(8), "CheapGPS") == Approx(0.01 + 0.05 * 4.788746).margin(kTol));   // 0.249437
  // s 3, sigma_theta 0.8: w = 2.094395, R = sin(1.047198)/1.047198 = 0.866025/1.047198
  // = 0.826993, var = 0.379917 + 0.8^2 = 1.019917, sigma = 1.009910,
  // bits = log2(6.283185/1.009910) = 2.637270 -> Costly 0.036373, Cheap 0.141864.
  CHECK(Cost(Radar(3, {}, 0.8), "CostlyGPS") == Approx(0.036373).margin(kTol));
  CHECK(Cost(Radar(3, {}, 0.8), "CheapGPS") == Approx(0.141864).margin(kTol));
  // s 360: w = 0.017453, var ~= w^2/12 = 2.538485e-5, sigma = 0.005038, bits = 10.284333.
  CHECK(Cost(Radar(360), "CostlyGPS") == Approx(0.01 + 0.01 * 10.284333).margin(kTol));
}

TEST_CASE("p2d sector radar radial channel weights bands by annulus mass", "[tasks][p2d]") {
  // bands (0.5, 1.0) with d_0 = 0 and d_3 = r_max = 2: widths 0.5, 0.5, 1.0;
  // masses (0.25 - 0)/4 = 0.0625, (1 - 0.25)/4 = 0.1875, (4 - 1)/4 = 0.75;
  // var = (0.0625*0.25 + 0.1875*0.25 + 0.75*1.0)/12 = 0.8125/12 = 0.067708.
  CHECK(lemca::p2d::RadialQuantVariance({0.5, 1.0}) == Approx(0.0677083).margin(kTol));
  // s 1 drops the angular term: sigma = 0.260208, bits(2, 0.260208) = log2(7.686162)
  // = 2.942261 -> 0.01 + 0.01*2.942261 = 0.039423 (both structures: c_dist 0.01).
  CHECK(Cost(Radar(1, {0.5, 1.0}), "CostlyGPS") == Approx(0.039423).margin(kTol));
  CHECK(Cost(Radar(1, {0.5, 1.0}), "CheapGPS") == Approx(0.039423).margin(kTol));
  // with sigma_r 0.1: var = 0.067708 + 0.01 = 0.077708, sigma = 0.278762,
  // bits = log2(7.174580) = 2.842893 -> 0.038429.
  CHECK(Cost(Radar(1, {0.5, 1.0}, 0, 0.1), "CostlyGPS") == Approx(0.038429).margin(kTol));
  // spec example (s 8, bands 0.05 0.2 0.5): masses .000625 .009375 .0525 .9375, widths .05
  // .15 .3 1.5 -> var = (.000625*.0025 + .009375*.0225 + .0525*.09 + .9375*2.25)/12
  // = 2.114313/12 = 0.176193, bits(2, 0.419753) = 2.252387; 0.057887 + 0.01*2.252387 = 0.080411.
  CHECK(Cost(Radar(8, {0.05, 0.2, 0.5}), "CostlyGPS") == Approx(0.080411).margin(kTol));
}

TEST_CASE("p2d s=1 and bands=() drop their channels", "[tasks][p2d]") {
  // one sector and no bands: only the activation base is left, 0.01 in both structures.
  CHECK(Cost(Radar(1), "CostlyGPS") == Approx(0.01).margin(kTol));
  CHECK(Cost(Radar(1), "CheapGPS") == Approx(0.01).margin(kTol));
  // noise on a dropped channel changes nothing.
  CHECK(Cost(Radar(1, {}, 0.8, 0.1), "CheapGPS") == Approx(0.01).margin(kTol));
  // bands = () on s 4 leaves the angular term only: bits(2pi, 0.458277) = 3.777203.
  CHECK(Cost(Radar(4), "CostlyGPS") == Approx(0.01 + 0.01 * 3.777203).margin(kTol));
}

TEST_CASE("p2d mode cost sums its sensors and a blind mode costs zero", "[tasks][p2d]") {
  const PointToDiskInfo info;
  CHECK(info.ModeCost(MakeMode("blind", {}), "CostlyGPS") == 0.0);
  CHECK(info.ModeCost(MakeMode("blind", {}), "CheapGPS") == 0.0);
  // GPS 0.5 (0.07) + SectorRadar s 1 (0.01) = 0.08.
  CHECK(info.ModeCost(MakeMode("both", {Gps(0.5), Radar(1)}), "CostlyGPS") ==
        Approx(0.08).margin(kTol));
}

TEST_CASE("p2d omitted optional parameters read as their defaults", "[tasks][p2d]") {
  // {type: SectorRadar, sectors: 8} = offset 0, bands [], sigmas 0, history 1.
  const lemca::SensorSpec bare = Sensor("SectorRadar", {{"sectors", 8}});
  CHECK(Cost(bare, "CostlyGPS") == Approx(0.057887).margin(kTol));
  CHECK(PointToDiskInfo().ReadingWidth(bare) == 2);
  // a missing required parameter is an error that names it.
  CHECK_THROWS_WITH(Cost(Sensor("GPS", {{"history", 1}}), "CostlyGPS"), Contains("sigma_xy"));
}

TEST_CASE("p2d reading widths", "[tasks][p2d]") {
  const PointToDiskInfo info;
  CHECK(info.ReadingWidth(Gps(0.1, 8)) == 2);
  CHECK(info.ReadingWidth(Radar(8)) == 2);                    // no bands: (cos, sin)
  CHECK(info.ReadingWidth(Radar(8, {0.05, 0.2, 0.5})) == 6);  // 4 band one-hot + 2
  CHECK(info.ReadingWidth(Radar(1, {0.5})) == 4);             // 2 band one-hot + 2
}

TEST_CASE("p2d sensor checks reject bad bands", "[tasks][p2d]") {
  const PointToDiskInfo info;
  CHECK(info.CheckSensor(Radar(8, {0.05, 0.2, 1.0})).empty());
  CHECK_THAT(info.CheckSensor(Radar(8, {0.2, 0.2})), Contains("strictly increasing"));
  CHECK_THAT(info.CheckSensor(Radar(8, {0.5, 0.1})), Contains("strictly increasing"));
  CHECK_THAT(info.CheckSensor(Radar(8, {0.0, 0.1})), Contains("(0, 1]"));
  CHECK_THAT(info.CheckSensor(Radar(8, {0.5, 1.5})), Contains("(0, 1]"));
  std::vector<double> many;
  for (int i = 1; i <= 33; ++i) many.push_back(i / 33.0);
  CHECK_THAT(info.CheckSensor(Radar(8, many)), Contains("at most 32"));
  CHECK(info.CheckSensor(Gps(0.1)).empty());
}

TEST_CASE("p2d unknown names are errors that list the known ones", "[tasks][p2d]") {
  const PointToDiskInfo info;
  CHECK_THROWS_WITH(info.ModeCost(MakeMode("m", {Gps(0.1)}), "Costly"),
                    Contains("unknown cost structure 'Costly'") && Contains("CostlyGPS, CheapGPS"));
  CHECK_THROWS_WITH(info.ModeCost(MakeMode("m", {Sensor("Lidar", {})}), "CostlyGPS"),
                    Contains("unknown sensor type 'Lidar'") && Contains("GPS, SectorRadar"));
  CHECK_THROWS_AS(info.CostModelText("nope"), lemca::Error);
}

TEST_CASE("p2d cost model text carries formulas and each structure's coefficients",
          "[tasks][p2d]") {
  const PointToDiskInfo info;
  const std::string costly = info.CostModelText("CostlyGPS");
  const std::string cheap = info.CostModelText("CheapGPS");
  CHECK_THAT(costly, Contains("bits(span, sigma) = max(log2(span / sigma), 0)"));
  CHECK_THAT(costly, Contains("-2 * ln(R)"));
  CHECK_THAT(costly, Contains("c_ang = 0.01"));
  CHECK_THAT(cheap, Contains("c_ang = 0.05"));
  CHECK_THAT(cheap, Contains("c_gps_base = 0.02"));
  CHECK_THAT(costly, Contains("r_max = 2, c_mem = 0.005"));
  // the worked examples are the formulas' own values: GPS 0.01 -> 0.1829 / 0.1929.
  CHECK_THAT(costly, Contains("0.1829"));
  CHECK_THAT(cheap, Contains("0.1929"));
}
