// MSC-PPO as a synthesizer (engine/sim/synthesizer.h, kind "msc-ppo"; SPEC §4, §7):
//   Synthesize  trains K seeds of the design (paper, Algorithm 1) and keeps the best stage-III
//               controller: out_dir/design.yaml (canonical copy), checkpoint.h5 (rewritten at
//               each new best, so the last good one survives a failure), train.h5
//   Load        checkpoint.h5 back as an MscController (learned monitors, deterministic
//               actions), refusing a checkpoint of another task, design or layout
// With SynthesisOptions::oracle the design is OracleDesign: the full privileged state is
// observed in one mode of cost 0 (the task's J_oracle reference).
// The budget is tasks/<task>/budgets/<options.budget>.yaml, read from TaskHandle::dir.
#pragma once

#include <string>
#include <vector>

#include "engine/sim/synthesizer.h"

namespace lemca::rl {

class MscSynthesizer : public Synthesizer {
 public:
  std::string_view kind() const override { return "msc-ppo"; }
  // train.csv and train_eval.csv: the text copies of train.h5's tables (engine/io/csv.h).
  std::vector<std::string> outputs() const override {
    return {"train.h5", "train.csv", "train_eval.csv", "checkpoint.h5"};
  }

  // Throws lemca::Error on bad input (budget, cost structure, shaping without a task
  // potential) and on a NaN ("NaN in stage II at iteration 3 (monitor loss)").
  SynthesisResult Synthesize(const TaskHandle& task, const Design& design,
                             const SynthesisOptions& options,
                             const std::filesystem::path& out_dir) const override;

  LoadedController Load(const TaskHandle& task, const Design& design,
                        const std::filesystem::path& dir) const override;
};

// The oracle's design of a task: one blind mode "full_state", which the engine replaces by
// the full privileged state under BatchConfig::full_state_obs.
Design OracleDesign(const TaskInfo& task);

}  // namespace lemca::rl
