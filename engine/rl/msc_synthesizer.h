// MSC-PPO as a synthesizer (engine/sim/synthesizer.h, kind "msc-ppo"; SPEC §4, §7):
//   ParseOptions  its run.yaml block, msc_options.h (budget, seeds, monitor_input)
//   Synthesize    trains K seeds of the design (paper, Algorithm 1) and keeps the best
//                 stage-III controller: checkpoint.h5 (rewritten at each new best, so the
//                 last good one survives a failure; it holds the canonical design), train.h5
//   Reuse         an identical controller's checkpoint and log under this design's identity
//   Load          checkpoint.h5 back as an MscController (learned monitors, deterministic
//                 actions), refusing a checkpoint of another task, design or layout, and
//                 monitors of another input than the evaluation's options ask
// With SynthesisOptions::oracle the design is OracleDesign: the full privileged state is
// observed in one mode of cost 0 (the task's J_oracle reference).
// The budget is tasks/<task>/budgets/<budget>.yaml, read from TaskHandle::dir.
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
  std::shared_ptr<const SynthesizerOptions> ParseOptions(const YAML::Node& block,
                                                         const YAML::Node& root,
                                                         const std::string& file,
                                                         const TaskHandle& task) const override;

  SynthesisResult Synthesize(const TaskHandle& task, const Design& design,
                             const SynthesisOptions& options,
                             const std::filesystem::path& out_dir) const override;

  bool reuses() const override { return true; }
  void Reuse(const TaskHandle& task, const Design& design, const std::filesystem::path& from,
             const std::filesystem::path& out_dir) const override;

  std::optional<Design> OracleDesign(const TaskInfo& task) const override;

  LoadedController Load(const TaskHandle& task, const Design& design,
                        const std::filesystem::path& dir,
                        const SynthesizerOptions* expected = nullptr) const override;
};

// The oracle's design of a task: one blind mode "full_state", which the engine replaces by
// the full privileged state under BatchConfig::full_state_obs.
Design OracleDesign(const TaskInfo& task);

}  // namespace lemca::rl
