// RF-DMC RayScan cost model and sensor library, pinned against the paper's grade table and
// C = (E(q) + 0.5 log2 h) n worked out by hand.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/core/check.h"
#include "tasks/cartpole-swingup/cartpole_swingup_info.h"
#include "tasks/cup-catch/cup_catch_info.h"
#include "tasks/finger-spin/finger_spin_info.h"
#include "tasks/rf-dmc/rayscan_grades.h"
#include "tests/tasks/spec_builders.h"

using Catch::Matchers::Contains;
using lemca::testing::MakeMode;
using lemca::testing::Sensor;

namespace {

lemca::SensorSpec Scan(const std::string& quality, double nrays, double history = 1) {
  return Sensor("RayScan", {{"nrays", nrays}, {"offset", 0.0}, {"history", history}}, {},
                {{"quality", quality}});
}

double Cost(const lemca::SensorSpec& sensor) {
  return lemca::CartpoleSwingupInfo().ModeCost(MakeMode("m", {sensor}), "RayScan");
}

std::vector<std::string> VariableNames(const lemca::TaskInfo& info) {
  std::vector<std::string> names;
  for (const auto& v : info.variables()) names.push_back(v.name);
  return names;
}

}  // namespace

TEST_CASE("rf-dmc task facts follow the paper", "[tasks][rfdmc]") {
  const lemca::CartpoleSwingupInfo cartpole;
  const lemca::CupCatchInfo cup;
  const lemca::FingerSpinInfo finger;
  CHECK(cartpole.name() == "cartpole-swingup");
  CHECK(cup.name() == "cup-catch");
  CHECK(finger.name() == "finger-spin");
  for (const lemca::TaskInfo* info :
       std::vector<const lemca::TaskInfo*>{&cartpole, &cup, &finger}) {
    CHECK(info->horizon() == 1000);
    CHECK(info->cost_structures() == std::vector<std::string>{"RayScan"});
    CHECK(info->planner_params().empty());
  }
  CHECK(cartpole.control_dt() == Approx(0.01));  // 100 Hz
  CHECK(cup.control_dt() == Approx(0.02));       // 50 Hz
  CHECK(finger.control_dt() == Approx(0.02));    // 50 Hz
  CHECK(VariableNames(cartpole) ==
        std::vector<std::string>{"cart_pos", "cart_vel", "pole_angle", "pole_angvel"});
  CHECK(VariableNames(cup) == std::vector<std::string>{"ball_to_target_x", "ball_to_target_z",
                                                       "ball_to_target_dist", "cup_x", "cup_z",
                                                       "ball_vel_x", "ball_vel_z"});
  CHECK(VariableNames(finger) == std::vector<std::string>{"hinge_angle", "hinge_angvel",
                                                          "tip_to_spinner_dist", "proximal",
                                                          "distal"});
  // pole_angle is wrapped to [-pi, pi]; the cart rail ends at +-1.8 m.
  CHECK(cartpole.variables()[2].lo == Approx(-M_PI));
  CHECK(cartpole.variables()[2].hi == Approx(M_PI));
  CHECK(cartpole.variables()[0].hi == Approx(1.8));
}

TEST_CASE("rf-dmc grade table is the paper's", "[tasks][rfdmc]") {
  using lemca::rfdmc::FindRayScanGrade;
  REQUIRE(FindRayScanGrade("A") != nullptr);
  CHECK(FindRayScanGrade("A")->c_hit == 0.995);
  CHECK(FindRayScanGrade("B")->sigma_hit == 8e-4);
  CHECK(FindRayScanGrade("D")->c_rand == 0.040);
  CHECK(FindRayScanGrade("E")->snr_db == 15.2);
  CHECK(FindRayScanGrade("F")->c_max == 0.100);
  CHECK(FindRayScanGrade("G") == nullptr);
  CHECK(FindRayScanGrade("AB") == nullptr);
  CHECK(FindRayScanGrade("a") == nullptr);
  // every grade's mixture weights sum to one (c_short = 0).
  for (const auto& g : lemca::rfdmc::kRayScanGrades) {
    CHECK(g.c_hit + g.c_max + g.c_rand == Approx(1.0));
  }
}

TEST_CASE("rf-dmc ray cost per grade (n 1, h 1 = E(q))", "[tasks][rfdmc]") {
  // C = (E(q) + 0.5 log2 1) * 1 = E(q), the table's "Rel. Cost / Ray" column.
  CHECK(Cost(Scan("A", 1)) == Approx(22.61));
  CHECK(Cost(Scan("B", 1)) == Approx(15.39));
  CHECK(Cost(Scan("C", 1)) == Approx(7.62));
  CHECK(Cost(Scan("D", 1)) == Approx(5.08));
  CHECK(Cost(Scan("E", 1)) == Approx(2.44));
  CHECK(Cost(Scan("F", 1)) == Approx(1.00));
}

TEST_CASE("rf-dmc cost is linear in rays and pays 0.5 log2 h per ray", "[tasks][rfdmc]") {
  // (F, h 4, n 3): (1.00 + 0.5*2) * 3 = 6.
  CHECK(Cost(Scan("F", 3, 4)) == Approx(6.0));
  // (D, h 16, n 3): (5.08 + 0.5*4) * 3 = 21.24.
  CHECK(Cost(Scan("D", 3, 16)) == Approx(21.24));
  // (C, h 8, n 60): (7.62 + 0.5*3) * 60 = 547.2.
  CHECK(Cost(Scan("C", 60, 8)) == Approx(547.2));
  // (A, h 16, n 360): (22.61 + 0.5*4) * 360 = 8859.6.
  CHECK(Cost(Scan("A", 360, 16)) == Approx(8859.6));
  // history 5 (not a power of two): (2.44 + 0.5*2.321928) * 10 = 36.009640.
  CHECK(Cost(Scan("E", 10, 5)) == Approx(36.009640));
}

TEST_CASE("rf-dmc blind mode costs zero and a mode has at most one RayScan", "[tasks][rfdmc]") {
  const lemca::FingerSpinInfo info;
  CHECK(info.ModeCost(MakeMode("blind", {}), "RayScan") == 0.0);
  CHECK(info.CheckMode(MakeMode("blind", {})).empty());
  CHECK(info.CheckMode(MakeMode("one", {Scan("A", 4)})).empty());
  CHECK_THAT(info.CheckMode(MakeMode("two", {Scan("A", 4), Scan("F", 4)})),
             Contains("at most one RayScan"));
}

TEST_CASE("rf-dmc checks and widths", "[tasks][rfdmc]") {
  const lemca::CupCatchInfo info;
  CHECK(info.ReadingWidth(Scan("C", 60, 8)) == 60);
  CHECK(info.CheckSensor(Scan("C", 24)).empty());
  CHECK_THAT(info.CheckSensor(Scan("C", 7)), Contains("divisor of 360"));
  CHECK_THAT(info.CheckSensor(Scan("C", 2.5)), Contains("divisor of 360"));
  CHECK_THAT(info.CheckSensor(Scan("Z", 4)), Contains("A, B, C, D, E, F"));
  // the nrays domain lists the 24 divisors of 360.
  const lemca::ParamSpec& nrays = info.sensor_types()[0].params[1];
  REQUIRE(nrays.name == "nrays");
  CHECK(nrays.allowed.size() == 24);
  CHECK(nrays.allowed.front() == 1);
  CHECK(nrays.allowed.back() == 360);
}

TEST_CASE("rf-dmc bad input is an error naming the cause", "[tasks][rfdmc]") {
  const lemca::CartpoleSwingupInfo info;
  CHECK_THROWS_WITH(info.ModeCost(MakeMode("m", {Scan("A", 4)}), "Default"),
                    Contains("unknown cost structure 'Default'") && Contains("RayScan"));
  CHECK_THROWS_WITH(info.ModeCost(MakeMode("m", {Scan("Q", 4)}), "RayScan"),
                    Contains("quality 'Q'"));
  CHECK_THROWS_WITH(info.ModeCost(MakeMode("m", {Sensor("RayScan", {{"nrays", 4}})}), "RayScan"),
                    Contains("missing required parameter 'quality'"));
}

TEST_CASE("rf-dmc cost model text has the formula and the grade table", "[tasks][rfdmc]") {
  const std::string text = lemca::FingerSpinInfo().CostModelText("RayScan");
  CHECK_THAT(text, Contains("C = (E(quality) + c_mem * log2(history)) * nrays,  c_mem = 0.5"));
  CHECK_THAT(text, Contains("22.61"));
  CHECK_THAT(text, Contains("15.39"));
  CHECK_THAT(text, Contains("1.00"));
  CHECK_THAT(text, Contains("finger-spin"));
  CHECK_THAT(text, Contains("costs (1.00 + 0.5 * 2) * 3 = 6.00"));
}
