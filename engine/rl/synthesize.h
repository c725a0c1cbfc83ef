// The synthesis API used by the CLI and the jobs pipeline (SPEC §4, §7, §12):
//   Synthesize  MSC-PPO on one design file -> DIR/design.yaml, checkpoint.h5, train.h5
//   Evaluate    the Stage-III controller of DIR on N episodes -> DIR/rollouts.h5, metrics.h5
//   Oracle      a full-state reference controller trained the same way (J_oracle)
// Every file is published atomically; a failed run never leaves a half-written file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lemca {
class TaskInfo;
}

namespace lemca::rl {

struct SynthesisOptions {
  std::string budget = "cpu";  // tasks/<task>/budgets/<budget>.yaml
  int seeds = 0;               // 0 = the budget's
  uint64_t seed = 1;           // runs use seeds seed, seed+1, ...
  std::string cost_structure;  // "" = the task's default (recorded; training ignores costs)
  bool oracle = false;         // observe the full privileged state instead of the design's modes
  bool quiet = false;          // no progress line on stderr
};

struct SynthesisResult {
  std::filesystem::path out;
  double wall_s = 0.0;
  int best_seed = 0;    // the seed whose controller was kept
  double best_J = 0.0;  // its in-training evaluation return
};

// Loads and validates the design, trains K seeds and keeps the best Stage-III controller.
// Writes out_dir/design.yaml (canonical copy), checkpoint.h5 (rewritten at each new best, so
// the last good one survives a failure) and train.h5. Throws lemca::Error on bad input and on
// a NaN ("NaN in stage II at iteration 3 (monitor loss)").
SynthesisResult Synthesize(const std::filesystem::path& design_file,
                           const SynthesisOptions& options, const std::filesystem::path& out_dir);

// The task's full-state reference controller (options.oracle is implied).
SynthesisResult Oracle(std::string_view task, const std::filesystem::path& out_dir,
                       const SynthesisOptions& options);
SynthesisResult Oracle(std::string_view task, const std::filesystem::path& out_dir,
                       const std::string& budget = "cpu");

struct EvaluationOptions {
  int episodes = 1000;
  uint64_t seed = 12345;
  std::string cost_structure;  // "" = the one the checkpoint was synthesized with
  int keep_observations = 5;   // episodes whose observations rollouts.h5 keeps
};

struct EvaluationResult {
  double J_mean = 0.0, J_std = 0.0;
  double R_per_step = 0.0, R_per_episode = 0.0;
  std::optional<double> J_oracle_ratio;  // when tasks/<task>/oracle.yaml exists
  std::vector<std::string> mode_names;
  std::vector<double> mode_occupancy;
  int episodes = 0;
  std::string cost_structure;
};

// Reads dir/checkpoint.h5 and dir/design.yaml, runs the controller (learned monitors,
// deterministic actions) on fresh episodes and writes dir/rollouts.h5 and dir/metrics.h5.
// Throws lemca::Error for a missing, corrupt or foreign checkpoint, a design of another task
// or another fingerprint, and an unknown cost structure.
EvaluationResult Evaluate(const std::filesystem::path& dir, const EvaluationOptions& options);

// The cost structure `name` of the task ("" = its default); throws lemca::Error listing the
// known ones for an unknown name.
std::string ResolveCostStructure(const TaskInfo& info, const std::string& name);

// J_oracle of a task from tasks/<task>/oracle.yaml, if that file exists.
struct OracleReference {
  double J_mean = 0.0, J_std = 0.0;
  std::string budget, date, code_version;
  int episodes = 0;
};
std::optional<OracleReference> LoadOracleReference(std::string_view task);

}  // namespace lemca::rl
