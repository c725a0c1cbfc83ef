#include "engine/rl/msc_options.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "engine/core/check.h"
#include "engine/core/spellcheck.h"
#include "engine/core/yaml_io.h"

namespace lemca::rl {
namespace {

const std::vector<std::string> kMonitorInputs = {"task", "observation", "privileged"};

// a key that is not there (YAML::Node() is a null node, which is there).
YAML::Node Absent() { return YAML::Node(YAML::NodeType::Undefined); }

std::string ReadMonitorInput(const YAML::Node& node, const std::string& file,
                             const std::string& what) {
  const std::string value = ReadString(node, file, what);
  if (std::find(kMonitorInputs.begin(), kMonitorInputs.end(), value) == kMonitorInputs.end()) {
    FailAt(file, node, what + ": " + UnknownName("value", value, kMonitorInputs));
  }
  return value;
}

// one setting: from the block (named <what>.<key>) or from its older top-level spelling
// (named `legacy`), never both.
YAML::Node Pick(const YAML::Node& block, const YAML::Node& legacy, const std::string& file,
                const std::string& key, const std::string& legacy_name) {
  const YAML::Node given = block.IsDefined() && block.IsMap() ? block[key] : Absent();
  if (given && legacy) {
    FailAt(
        file, legacy,
        legacy_name + ": given twice, here and as msc-ppo." + key + "; keep the msc-ppo block's");
  }
  return given ? given : legacy;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> MscOptions::Entries() const {
  return {{"budget", YAML::Dump(YAML::Node(budget))},
          {"seeds", std::to_string(seeds)},
          {"monitor_input", monitor_input}};
}

std::vector<std::pair<std::string, std::string>> MscOptions::JobConfig(
    std::optional<double> J_target) const {
  std::vector<std::pair<std::string, std::string>> config = {
      {"budget", budget},
      {"synthesis.seeds", std::to_string(seeds)},
      {"monitor_input", monitor_input}};
  // msc-ppo keeps the checkpoint that is best for the run's objective.
  if (J_target) config.emplace_back("select_target", FormatNumber(*J_target));
  return config;
}

std::shared_ptr<const MscOptions> ParseMscOptions(const YAML::Node& block, const YAML::Node& root,
                                                  const std::string& file, const TaskHandle& task) {
  auto o = std::make_shared<MscOptions>();
  const std::string task_name(task.info->name());

  // the task's defaults (its registry entry), then the run's settings over them.
  std::string task_default = "observation";
  if (!task.synthesizer_defaults.empty()) {
    const std::string where = "msc-ppo defaults of task " + task_name;
    const YAML::Node d = ParseYaml(task.synthesizer_defaults, where);
    CheckKeys(d, where, {}, {"monitor_input"}, "msc-ppo");
    if (d["monitor_input"])
      task_default = ReadMonitorInput(d["monitor_input"], where, "monitor_input");
  }

  if (block.IsDefined() && !block.IsNull()) {
    CheckKeys(block, file, {}, {"budget", "seeds", "monitor_input"}, "msc-ppo");
  }
  const bool has_root = root.IsDefined() && root.IsMap();
  const YAML::Node legacy_synthesis = has_root ? root["synthesis"] : Absent();
  if (legacy_synthesis) {
    CheckKeys(legacy_synthesis, file, {}, {"seeds", "monitor_input"}, "synthesis");
  }
  auto legacy = [&](const char* key) {
    return legacy_synthesis ? legacy_synthesis[key] : Absent();
  };
  const YAML::Node budget =
      Pick(block, has_root ? root["budget"] : Absent(), file, "budget", "budget");
  const YAML::Node seeds = Pick(block, legacy("seeds"), file, "seeds", "synthesis.seeds");
  const YAML::Node monitors =
      Pick(block, legacy("monitor_input"), file, "monitor_input", "synthesis.monitor_input");
  // names in messages: the block's, or the older spelling's.
  const bool in_block = block.IsDefined() && block.IsMap();
  auto name = [&](const std::string& key, const std::string& old) {
    return in_block && block[key] ? "msc-ppo." + key : old;
  };
  if (budget) {
    o->budget = ReadString(budget, file, name("budget", "budget"));
    if (!std::filesystem::is_regular_file(task.dir / "budgets" / (o->budget + ".yaml"))) {
      FailAt(file, budget,
             name("budget", "budget") + ": " +
                 UnknownName("budget", o->budget, BudgetNames(task.dir)));
    }
  }
  // the budget file is checked now too (strict, every value in its domain): a bad one would
  // fail every training, a fault of the config recorded as verdicts on the designs.
  try {
    o->budget_seeds = LoadBudget(task.dir, o->budget).seeds;
  } catch (const Error& e) {
    const YAML::Node at = budget ? budget : (has_root ? root["task"] : Absent());
    FailAt(file, at, name("budget", "budget") + ": " + e.what());
  }
  o->budget_file = task.dir / "budgets" / (o->budget + ".yaml");
  if (seeds) {
    o->seeds = static_cast<int>(ReadInt(seeds, file, name("seeds", "synthesis.seeds"), 0, 64));
  }
  if (monitors) {
    o->monitor_input =
        ReadMonitorInput(monitors, file, name("monitor_input", "synthesis.monitor_input"));
  }
  o->monitors = ParseMonitorInput(o->monitor_input == "task" ? task_default : o->monitor_input);
  return o;
}

std::shared_ptr<const MscOptions> MscOptionsOf(const SynthesisOptions& options,
                                               const TaskHandle& task) {
  if (!options.kind) return ParseMscOptions(YAML::Node(), YAML::Node(), "", task);
  auto msc = std::dynamic_pointer_cast<const MscOptions>(options.kind);
  if (!msc) throw Error("msc-ppo: the synthesis options are another synthesizer kind's");
  return msc;
}

}  // namespace lemca::rl
