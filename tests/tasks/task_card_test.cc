// Every task card tells the designer what the code does: it names every predicate variable,
// sensor parameter and planner parameter, and quotes the cost model text of every cost
// structure verbatim (so a change to the cost model cannot leave the card stale).
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tasks/task_registry.h"

using Catch::Matchers::Contains;

namespace {

std::string ReadCard(const std::string& task) {
  const std::filesystem::path path =
      std::filesystem::path(LEMCA_SOURCE_DIR) / "tasks" / task / "task_card.md";
  std::ifstream in(path);
  REQUIRE(in.good());
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("task cards cover the task's variables, sensors and cost model", "[tasks][card]") {
  for (const std::string& name : lemca::TaskNames()) {
    INFO("task " << name);
    const lemca::TaskInfo& info = lemca::GetTaskInfo(name);
    const std::string card = ReadCard(name);
    CHECK_THAT(card, Contains("task: " + name));
    for (const lemca::VariableSpec& v : info.variables()) {
      CHECK_THAT(card, Contains("| `" + v.name + "` |"));
    }
    for (const lemca::SensorType& type : info.sensor_types()) {
      CHECK_THAT(card, Contains("`" + type.type + "`"));
      for (const lemca::ParamSpec& p : type.params) CHECK_THAT(card, Contains("`" + p.name + "`"));
    }
    for (const lemca::ParamSpec& p : info.planner_params()) {
      CHECK_THAT(card, Contains("`" + p.name + "`"));
    }
    for (const std::string& cs : info.cost_structures()) {
      CHECK_THAT(card, Contains(info.CostModelText(cs)));
    }
  }
}
