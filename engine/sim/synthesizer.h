// The synthesizer seam (SPEC §4, §7): how a design of a task becomes a controller artifact in
// its design folder, and how that artifact is loaded back as a Controller. One synthesizer
// per task kind, named in the task's registry entry (tasks/task_registry.h):
//   msc-ppo  trains MSC-PPO (engine/rl)          -> checkpoint.h5, train.h5
//   mppi     checks the per-mode planner set-up   -> controller.yaml (engine/planners)
// The synthesize and evaluate stages and `lemca synthesize|evaluate|oracle` dispatch through
// it; the outputs it declares are the synthesize job's outputs.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/design/design.h"
#include "engine/design/task_info.h"
#include "engine/io/metrics.h"
#include "engine/sim/controller.h"
#include "engine/sim/task_env.h"

namespace lemca {

// What a synthesizer knows of a task: both sides and the task's folder (budgets/, oracle.yaml,
// models). Built by the registry; no task names are looked up below it.
struct TaskHandle {
  const TaskInfo* info = nullptr;
  const TaskEnv* env = nullptr;
  std::filesystem::path dir;  // tasks/<task>
};

struct SynthesisOptions {
  std::string budget = "cpu";  // tasks/<task>/budgets/<budget>.yaml (msc-ppo)
  int seeds = 0;               // 0 = the budget's
  uint64_t seed = 1;           // runs use seeds seed, seed+1, ...
  std::string cost_structure;  // "" = the task's default (recorded)
  bool oracle = false;         // observe the full privileged state instead of the design's modes
  bool quiet = false;          // no progress line on stderr
  // what learned monitors read: "" (or "task") = TaskEnv::monitor_input(), "observation",
  // "privileged" (msc-ppo).
  std::string monitor_input;
  // the run's performance target, when known: msc-ppo keeps the checkpoint that is feasible
  // (J >= J_target) and cheapest, instead of the one with the highest J.
  std::optional<double> J_target;
};

struct SynthesisResult {
  std::filesystem::path out;
  double wall_s = 0.0;
  int best_seed = 0;    // the seed whose controller was kept
  double best_J = 0.0;  // its in-synthesis evaluation return (0 when nothing is trained)
};

// A controller read back from its design folder, with what evaluation needs to know of it.
struct LoadedController {
  std::unique_ptr<Controller> controller;
  Design design;                // the design it controls (defaults applied)
  std::string cost_structure;   // the one it was synthesized with
  bool full_state_obs = false;  // the oracle: BatchConfig::full_state_obs
  std::string monitor_input;    // what its learned monitors read ("" without monitors)
  std::vector<io::SeedMetrics> per_seed;  // its training seeds (metrics.h5 /per_seed)
};

class Synthesizer {
 public:
  virtual ~Synthesizer() = default;
  virtual std::string_view kind() const = 0;  // "msc-ppo", "mppi"
  // files Synthesize writes into out_dir besides design.yaml (the synthesize job's outputs),
  // in publish order: the last is the controller file Load reads (evaluate's input).
  virtual std::vector<std::string> outputs() const = 0;

  // Turns `design` (validated, defaults applied) into its artifact in out_dir, published
  // atomically (with design.yaml, its canonical copy). Throws lemca::Error on bad input and on
  // a failure that is a property of the design (NaN in training).
  virtual SynthesisResult Synthesize(const TaskHandle& task, const Design& design,
                                     const SynthesisOptions& options,
                                     const std::filesystem::path& out_dir) const = 0;

  // Reads the artifact of `dir` (and dir/design.yaml, validated by the caller into `design`).
  // Reads task.info and task.dir only (task.env may be null: nothing is simulated). Throws
  // lemca::Error naming the file for a missing, corrupt or foreign artifact.
  virtual LoadedController Load(const TaskHandle& task, const Design& design,
                                const std::filesystem::path& dir) const = 0;
};

}  // namespace lemca
