// Designs to controllers by name: the registry lookups the engine never does. A design file
// names its task; the task's registry entry names its synthesizer (msc-ppo, mppi); these
// functions build the runtime and dispatch, for the synthesize and evaluate stages and for
// `lemca synthesize | evaluate | oracle`. A design is validated once per call, here.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/eval/evaluate.h"
#include "engine/sim/synthesizer.h"
#include "tasks/task_registry.h"

namespace lemca::jobs {

// The synthesizer of a kind; throws lemca::Error naming the kinds built.
const Synthesizer& SynthesizerFor(std::string_view kind);
const Synthesizer& SynthesizerOf(const TaskEntry& task);
// The kinds built, in registry-kind order ("msc-ppo", "mppi").
std::vector<std::string> SynthesizerKinds();

// Options given on the command line for a task's synthesizer (`lemca synthesize | oracle`):
// `block` holds the flags given, as the keys of the kind's run.yaml block; the kind checks
// them ("<origin>: msc-ppo.seeds: ..."; a flag the kind does not know is an error).
std::shared_ptr<const SynthesizerOptions> CommandLineOptions(std::string_view task,
                                                             const YAML::Node& block,
                                                             const std::string& origin);

// Synthesizes `design` (validated, defaults applied) with its task's synthesizer: the files
// of its outputs() into out_dir, nothing else.
SynthesisResult Synthesize(const Design& design, const SynthesisOptions& options,
                           const std::filesystem::path& out_dir);

// Loads and validates the design file (throwing every diagnostic), writes its canonical copy
// out_dir/design.yaml (what lemca evaluate reads back) and synthesizes it there.
SynthesisResult SynthesizeDesign(const std::filesystem::path& design_file,
                                 const SynthesisOptions& options,
                                 const std::filesystem::path& out_dir);

// The task's full-state reference controller (options.oracle is implied) and its design.yaml;
// a task whose synthesizer has no oracle is an error.
SynthesisResult SynthesizeOracle(std::string_view task, const std::filesystem::path& out_dir,
                                 const SynthesisOptions& options);

// A design folder's controller with the task runtime it runs on.
struct LoadedDesign {
  const TaskEntry* entry = nullptr;
  std::unique_ptr<TaskEnv> env;
  LoadedController controller;
  TaskHandle handle() const { return HandleOf(*entry, *env); }
};

// Validates dir/design.yaml and loads the controller its task's synthesizer wrote into dir.
// With `expected` (the run's options of that synthesizer), a controller synthesized with
// settings the run does not accept is refused (Synthesizer::Load).
LoadedDesign LoadDesign(const std::filesystem::path& dir, const eval::EvaluationOptions& options,
                        const SynthesizerOptions* expected = nullptr);

// LoadDesign, then evaluates it (dir/rollouts.h5, dir/metrics.h5; J_oracle_ratio from the
// task's oracle.yaml).
io::MetricsSummary EvaluateDesign(const std::filesystem::path& dir,
                                  const eval::EvaluationOptions& options,
                                  const SynthesizerOptions* expected = nullptr);

}  // namespace lemca::jobs
