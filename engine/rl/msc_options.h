// MSC-PPO's own settings (engine/sim/synthesizer.h SynthesizerOptions): its options block in
// run.yaml and the flags of `lemca synthesize | oracle`.
//
//   msc-ppo: {budget: cpu, seeds: 0, monitor_input: task}
//     budget         tasks/<task>/budgets/<budget>.yaml, checked (strict) when parsed
//     seeds          independent trainings per design; 0 = the budget's
//     monitor_input  what learned monitors read: task (the task's default: its registry
//                    entry's `monitor_input`, else observation), observation or privileged
//
// The spelling before the block, top-level `budget:` and `synthesis: {seeds, monitor_input}`,
// still parses to the same settings (every run.yaml frozen before holds it); giving a setting
// both ways is an error.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/rl/budget.h"
#include "engine/rl/policy.h"
#include "engine/sim/synthesizer.h"

namespace lemca::rl {

class MscOptions : public SynthesizerOptions {
 public:
  std::string budget = "cpu";
  int seeds = 0;                       // 0 = the budget's
  std::string monitor_input = "task";  // as the run says it
  // resolved at parse time
  MonitorInput monitors = MonitorInput::kObservation;  // "task" -> the task's default
  std::filesystem::path budget_file;
  int budget_seeds = 0;  // the budget's own seeds

  std::vector<std::pair<std::string, std::string>> Entries() const override;
  std::vector<std::filesystem::path> Inputs() const override { return {budget_file}; }
  // budget, synthesis.seeds, monitor_input and select_target: the keys the synthesize
  // records of every earlier run hold.
  std::vector<std::pair<std::string, std::string>> JobConfig(
      std::optional<double> J_target) const override;
  int trainings() const override { return seeds > 0 ? seeds : budget_seeds; }
};

// Parses the msc-ppo block (MscSynthesizer::ParseOptions).
std::shared_ptr<const MscOptions> ParseMscOptions(const YAML::Node& block, const YAML::Node& root,
                                                  const std::string& file, const TaskHandle& task);

// The MSC-PPO settings of a synthesis: options.kind, or the task's defaults when it is null.
// Throws lemca::Error when options.kind is another kind's.
std::shared_ptr<const MscOptions> MscOptionsOf(const SynthesisOptions& options,
                                               const TaskHandle& task);

}  // namespace lemca::rl
