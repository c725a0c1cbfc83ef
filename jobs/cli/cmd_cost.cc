// lemca cost FILE [--cost-structure NAME]: the per-step cost C(Γ(σ)) of each mode of a valid
// design (SPEC §3), as JSON {"task", "cost_structure", "modes": {name: cost}} in mode order.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/core/check.h"
#include "engine/core/spellcheck.h"
#include "engine/design/task_info.h"
#include "engine/design/validate.h"
#include "jobs/cli/command.h"
#include "tasks/task_registry.h"

namespace lemca::cli {
namespace {

struct CostArgs {
  std::string file;
  std::string cost_structure;  // "" = the task's default (its first)
};

const Registrar kCost("cost", "per-step resource cost of each mode of a design, as JSON",
                      [](CLI::App* sub) {
                        auto a = std::make_shared<CostArgs>();
                        sub->add_option("FILE", a->file, "design YAML file")->required();
                        sub->add_option("--cost-structure", a->cost_structure,
                                        "cost structure of the task (default: the task's first)");
                        return [a]() {
                          const TaskInfo* task = nullptr;
                          const Design design = LoadAndValidate(a->file, GetTaskInfo, &task);
                          const std::vector<std::string> known = task->cost_structures();
                          std::string structure = a->cost_structure;
                          if (structure.empty()) {
                            LEMCA_CHECK(!known.empty(), "task " + std::string(task->name()) +
                                                            " has no cost structure");
                            structure = known.front();
                          } else if (std::find(known.begin(), known.end(), structure) ==
                                     known.end()) {
                            throw Error("task " + std::string(task->name()) + ": " +
                                        UnknownName("cost structure", structure, known));
                          }
                          nlohmann::ordered_json j;
                          j["task"] = design.task;
                          j["cost_structure"] = structure;
                          nlohmann::ordered_json modes = nlohmann::ordered_json::object();
                          for (const Mode& mode : design.modes)
                            modes[mode.name] = task->ModeCost(mode, structure);
                          j["modes"] = modes;
                          std::cout << j.dump() << "\n";
                          return 0;
                        };
                      });

}  // namespace
}  // namespace lemca::cli
