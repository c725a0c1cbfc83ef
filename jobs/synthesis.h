// Designs to controllers by name: the registry lookups the engine never does. A design file
// names its task; the task's registry entry names its synthesizer (msc-ppo, mppi); these
// functions build the runtime and dispatch, for the synthesize and evaluate stages and for
// `lemca synthesize | evaluate | oracle`.
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

#include "engine/eval/evaluate.h"
#include "engine/sim/synthesizer.h"
#include "tasks/task_registry.h"

namespace lemca::jobs {

// The synthesizer of a kind; throws lemca::Error naming the kinds built.
const Synthesizer& SynthesizerFor(std::string_view kind);
const Synthesizer& SynthesizerOf(const TaskEntry& task);

// Loads and validates the design file (throwing every diagnostic), then synthesizes it with
// its task's synthesizer into out_dir.
SynthesisResult SynthesizeDesign(const std::filesystem::path& design_file,
                                 const SynthesisOptions& options,
                                 const std::filesystem::path& out_dir);

// The task's full-state reference controller (options.oracle is implied; msc-ppo tasks).
SynthesisResult SynthesizeOracle(std::string_view task, const std::filesystem::path& out_dir,
                                 const SynthesisOptions& options);

// Validates dir/design.yaml, loads the controller its task's synthesizer wrote into dir and
// evaluates it (dir/rollouts.h5, dir/metrics.h5; J_oracle_ratio from the task's oracle.yaml).
io::MetricsSummary EvaluateDesign(const std::filesystem::path& dir,
                                  const eval::EvaluationOptions& options);

}  // namespace lemca::jobs
