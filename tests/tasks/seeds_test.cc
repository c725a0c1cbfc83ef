// Every seed design parses and validates against its task, is a single-mode monolith, and
// costs what the paper's formulas give (values worked out by hand, see the comments); every
// seed and example design round-trips through SaveDesign; the design examples in the task
// cards validate too.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "engine/design/design_yaml.h"
#include "engine/design/validate.h"
#include "tasks/task_registry.h"

namespace fs = std::filesystem;

namespace {

// the design files in tasks/<task>/<folder>/ (seeds, examples), sorted; none without it.
std::vector<fs::path> DesignFiles(const std::string& task, const std::string& folder) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(lemca::TaskDir(task)) / folder;
  if (!fs::exists(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<fs::path> SeedFiles(const std::string& task) { return DesignFiles(task, "seeds"); }

// per-step cost of each seed's single mode: seed file stem -> cost.
std::map<std::string, double> SeedCosts(const std::string& task, const std::string& cs) {
  std::map<std::string, double> costs;
  for (const fs::path& file : SeedFiles(task)) {
    INFO(file);
    const lemca::Validation v = lemca::ValidateDesignFile(file, lemca::GetTaskInfo);
    REQUIRE(v.Message() == "");
    REQUIRE(v.design.task == task);
    REQUIRE(v.design.modes.size() == 1);
    REQUIRE(v.design.transitions.empty());
    REQUIRE(v.design.initial.size() == 1);
    CHECK(v.design.initial[0].when.empty());
    costs[file.stem().string()] = v.task->ModeCost(v.design.modes[0], cs);
  }
  return costs;
}

}  // namespace

TEST_CASE("point-to-disk seeds are the paper's 10 monoliths", "[tasks][seeds]") {
  const std::map<std::string, double> costly = SeedCosts("point-to-disk", "CostlyGPS");
  const std::map<std::string, double> cheap = SeedCosts("point-to-disk", "CheapGPS");
  REQUIRE(costly.size() == 10);
  // SectorRadar (no bands): 0.01 + c_ang * log2(2pi / sqrt(-2 ln R + sigma_theta^2)), with
  // R = sin(pi/s)/(pi/s); c_ang 0.01 (CostlyGPS) or 0.05 (CheapGPS).
  //   s 3,  st 0.8: var 0.379917 + 0.64,  bits 2.637270 -> 0.036373 / 0.141864
  //   s 3:          var 0.379917,         bits 3.349618 -> 0.043496 / 0.177481
  //   s 4:          var 0.210018,         bits 3.777203 -> 0.047772 / 0.198860
  //   s 5,  st 0.2: var 0.133371 + 0.04,  bits 3.915528 -> 0.049155 / 0.205776
  //   s 7:          var 0.067597,         bits 4.594947 -> 0.055949 / 0.239747
  //   s 10, st 0.2: var 0.033008 + 0.04,  bits 4.539401 -> 0.055394 / 0.236970
  //   s 360:        var 2.538485e-5,      bits 10.284333 -> 0.112843 / 0.524217
  // GPS: c_gps_base (0.01 / 0.02) + 0.02 * log2(4 / sigma) + 0.005 * log2(h):
  //   0.05, h 5: 0.02 * 6.321928 + 0.005 * 2.321928 = 0.138048 -> 0.148048 / 0.158048
  //   0.01:      0.02 * 8.643856 = 0.172877                  -> 0.182877 / 0.192877
  //   1e-6:      0.02 * 21.931569 = 0.438631                 -> 0.448631 / 0.458631
  const std::map<std::string, std::pair<double, double>> expected = {
      {"sector3_sigma0.8", {0.036373, 0.141864}}, {"sector3", {0.043496, 0.177481}},
      {"sector4", {0.047772, 0.198860}},          {"sector5_sigma0.2", {0.049155, 0.205776}},
      {"sector7", {0.055949, 0.239747}},          {"sector10_sigma0.2", {0.055394, 0.236970}},
      {"sector360", {0.112843, 0.524217}},        {"gps_0.05_h5", {0.148048, 0.158048}},
      {"gps_0.01", {0.182877, 0.192877}},         {"gps_1e-6", {0.448631, 0.458631}},
  };
  for (const auto& [stem, cost] : expected) {
    INFO(stem);
    REQUIRE(costly.count(stem) == 1);
    CHECK(costly.at(stem) == Approx(cost.first).margin(1e-6));
    CHECK(cheap.at(stem) == Approx(cost.second).margin(1e-6));
  }
}

TEST_CASE("rf-dmc seeds are the paper's 11 monoliths for each task", "[tasks][seeds]") {
  // (E(q) + 0.5 log2 h) * n with E = A 22.61, B 15.39, C 7.62, D 5.08, E 2.44, F 1.00.
  const std::map<std::string, double> expected = {
      {"F_h4_n3", 6.0},        // (1.00 + 1.0) * 3
      {"E_h8_n3", 11.82},      // (2.44 + 1.5) * 3
      {"D_h16_n3", 21.24},     // (5.08 + 2.0) * 3
      {"C_h4_n4", 34.48},      // (7.62 + 1.0) * 4
      {"C_h4_n10", 86.2},      // (7.62 + 1.0) * 10
      {"E_h8_n60", 236.4},     // (2.44 + 1.5) * 60
      {"C_h8_n60", 547.2},     // (7.62 + 1.5) * 60
      {"A_h4_n60", 1416.6},    // (22.61 + 1.0) * 60
      {"B_h4_n180", 2950.2},   // (15.39 + 1.0) * 180
      {"A_h2_n360", 8319.6},   // (22.61 + 0.5) * 360
      {"A_h16_n360", 8859.6},  // (22.61 + 2.0) * 360
  };
  for (const std::string task : {"cartpole-swingup", "cup-catch", "finger-spin"}) {
    INFO(task);
    const std::map<std::string, double> costs = SeedCosts(task, "RayScan");
    REQUIRE(costs.size() == expected.size());
    for (const auto& [stem, cost] : expected) {
      INFO(stem);
      REQUIRE(costs.count(stem) == 1);
      CHECK(costs.at(stem) == Approx(cost));
    }
  }
}

TEST_CASE("clutter-nav seeds validate and cost what their headers say", "[tasks][seeds]") {
  const std::map<std::string, double> costs = SeedCosts("clutter-nav", "Default");
  REQUIRE(costs.size() == 25);
  for (const fs::path& file : SeedFiles("clutter-nav")) {
    INFO(file);
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    const std::string key = "per-step cost ";
    const size_t at = text.str().find(key);
    REQUIRE(at != std::string::npos);
    const double header = std::stod(text.str().substr(at + key.size()));
    CHECK(costs.at(file.stem().string()) == Approx(header).margin(1e-6));
  }
  CHECK(costs.begin()->second == Approx(0.25));     // q00: the cheapest grid point
  CHECK(costs.rbegin()->second == Approx(681.75));  // q24: the dearest
}

TEST_CASE("seeds: every seed and example design is valid, priced and round-trips",
          "[tasks][seeds]") {
  std::vector<fs::path> files;
  size_t examples = 0;
  for (const std::string& task : lemca::TaskNames()) {
    const std::vector<fs::path> seeds = SeedFiles(task);
    const std::vector<fs::path> task_examples = DesignFiles(task, "examples");
    files.insert(files.end(), seeds.begin(), seeds.end());
    files.insert(files.end(), task_examples.begin(), task_examples.end());
    examples += task_examples.size();
  }
  REQUIRE(examples >= 2);
  std::set<std::string> tasks;
  for (const fs::path& file : files) {
    INFO(file.string());
    const lemca::Validation v = lemca::ValidateDesignFile(file, lemca::GetTaskInfo);
    REQUIRE(v.Message().empty());
    tasks.insert(v.design.task);
    for (const std::string& structure : v.task->cost_structures()) {
      for (const lemca::Mode& mode : v.design.modes) {
        const double cost = v.task->ModeCost(mode, structure);
        REQUIRE(std::isfinite(cost));
        REQUIRE(cost >= 0.0);
      }
    }
    const lemca::Design original = lemca::LoadDesignFile(file);
    const std::string saved = lemca::SaveDesign(original, v.task);
    REQUIRE(lemca::SameDesign(lemca::ParseDesign(saved, "saved.yaml"), original));
  }
  // every registered task has seeds.
  REQUIRE(tasks == std::set<std::string>(lemca::TaskNames().begin(), lemca::TaskNames().end()));
}

TEST_CASE("task card design examples validate", "[tasks][seeds]") {
  for (const std::string& task : lemca::TaskNames()) {
    INFO(task);
    std::ifstream in(fs::path(lemca::TaskDir(task)) / "task_card.md");
    std::stringstream text;
    text << in.rdbuf();
    const std::string card = text.str();
    const size_t begin = card.find("```yaml\n");
    REQUIRE(begin != std::string::npos);
    const size_t end = card.find("```", begin + 8);
    REQUIRE(end != std::string::npos);
    const lemca::Validation v = lemca::ValidateDesignText(
        card.substr(begin + 8, end - begin - 8), task + "/task_card.md", lemca::GetTaskInfo);
    CHECK(v.Message() == "");
    CHECK(v.design.task == task);
    CHECK(v.design.modes.size() == 2);
  }
}
