// The "mppi" synthesizer (engine/sim/synthesizer.h): nothing is trained. Synthesize reads
// each mode's planner settings of the (validated) design and writes controller.yaml; Load
// reads it back, checks it against design.yaml and builds the MppiController. Its run.yaml
// block `mppi: {}` has no settings yet (any key is refused). The task's runtime must
// implement planners::MppiTask.
//
// controller.yaml:
//   format: lemca-mppi-controller
//   version: 1
//   task: clutter-nav
//   cost_structure: Default      the one evaluation prices with
//   seed: 1                      the planner streams' seed (SynthesisOptions::seed)
//   modes:                       in design order
//     - {name: cruise, n_samples: 256, n_iters: 1, horizon: 3, period: 8}
//   constants: {knots: 6, sigma_start: 0.8, sigma_end: 0.1, lambda: 10, ...}   (recorded)
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/planners/mppi.h"
#include "engine/sim/synthesizer.h"

namespace lemca::planners {

inline constexpr const char* kControllerFile = "controller.yaml";

// Each mode's planner settings of a validated design (ValidateDesign: every mode has a
// planner with its parameters in their domains).
std::vector<MppiSettings> DesignSettings(const TaskInfo& info, const Design& design);

class MppiSynthesizer : public Synthesizer {
 public:
  std::string_view kind() const override { return "mppi"; }
  std::vector<std::string> outputs() const override { return {kControllerFile}; }
  std::shared_ptr<const SynthesizerOptions> ParseOptions(const YAML::Node& block,
                                                         const YAML::Node& root,
                                                         const std::string& file,
                                                         const TaskHandle& task) const override;
  SynthesisResult Synthesize(const TaskHandle& task, const Design& design,
                             const SynthesisOptions& options,
                             const std::filesystem::path& out_dir) const override;
  LoadedController Load(const TaskHandle& task, const Design& design,
                        const std::filesystem::path& dir,
                        const SynthesizerOptions* expected = nullptr) const override;
};

}  // namespace lemca::planners
