// The synthesizer seam (SPEC §4, §7): how a design of a task becomes a controller artifact in
// its design folder, and how that artifact is loaded back as a Controller. One synthesizer
// per task kind, named in the task's registry entry (tasks/task_registry.h):
//   msc-ppo  trains MSC-PPO (engine/rl)          -> checkpoint.h5, train.h5
//   mppi     checks the per-mode planner set-up   -> controller.yaml (engine/planners)
// Each kind parses its own options block of run.yaml (SynthesizerOptions). The synthesize and
// evaluate stages and `lemca synthesize|evaluate|oracle` dispatch through it; the outputs it
// declares are the synthesize job's outputs.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/design/design.h"
#include "engine/design/task_info.h"
#include "engine/io/metrics.h"
#include "engine/sim/controller.h"
#include "engine/sim/task_env.h"

namespace YAML {
class Node;
}  // namespace YAML

namespace lemca {

// What a synthesizer knows of a task: both sides and the task's folder (budgets/, oracle.yaml,
// models). Built by the registry; no task names are looked up below it.
struct TaskHandle {
  const TaskInfo* info = nullptr;
  const TaskEnv* env = nullptr;
  std::filesystem::path dir;  // tasks/<task>
  // the task's own defaults for its synthesizer's options block, a YAML map that the kind
  // parses under the run's block ("" = none): point-to-disk's `{monitor_input: privileged}`.
  std::string_view synthesizer_defaults;
};

// A synthesizer kind's own settings: the options block named after the kind in run.yaml
// (`msc-ppo: {budget: cpu, seeds: 0, monitor_input: task}`, `mppi: {}`), parsed and checked by
// the kind (Synthesizer::ParseOptions) and read back by it in Synthesize and Load.
class SynthesizerOptions {
 public:
  virtual ~SynthesizerOptions() = default;
  // every setting as (key, canonical YAML scalar), defaults included, in the block's order:
  // the block run.yaml holds and the keys of the frozen-config diff.
  virtual std::vector<std::pair<std::string, std::string>> Entries() const = 0;
  // files a synthesis reads besides the design (msc-ppo: its budget): the synthesize job's
  // inputs.
  virtual std::vector<std::filesystem::path> Inputs() const { return {}; }
  // the settings besides the seed and the cost structure that a synthesis's result depends
  // on (what the synthesize job's fingerprint hashes), given the run's target.
  virtual std::vector<std::pair<std::string, std::string>> JobConfig(
      std::optional<double> J_target) const = 0;
  // independent trainings per design (msc-ppo: its seeds); 0 for a kind that trains nothing.
  virtual int trainings() const { return 0; }
};

// The run-wide settings of a synthesis, and the kind's own (options).
struct SynthesisOptions {
  uint64_t seed = 1;           // runs use seeds seed, seed+1, ...
  std::string cost_structure;  // "" = the task's default (recorded)
  bool oracle = false;         // observe the full privileged state instead of the design's modes
  bool quiet = false;          // no progress line on stderr
  // the run's performance target, when known: a kind that picks among candidates keeps the
  // one that is feasible (J >= J_target) and cheapest (msc-ppo's checkpoints).
  std::optional<double> J_target;
  // the kind's settings (Synthesizer::ParseOptions of the same kind); null: its defaults for
  // the task.
  std::shared_ptr<const SynthesizerOptions> kind;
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
  Design design;                          // the design it controls (defaults applied)
  std::string cost_structure;             // the one it was synthesized with
  bool full_state_obs = false;            // the oracle: BatchConfig::full_state_obs
  std::vector<io::SeedMetrics> per_seed;  // its training seeds (metrics.h5 /per_seed)
};

class Synthesizer {
 public:
  virtual ~Synthesizer() = default;
  virtual std::string_view kind() const = 0;  // "msc-ppo", "mppi"
  // the files Synthesize writes into out_dir (the synthesize job's outputs), in publish
  // order: the last is the controller file Load reads (evaluate's input).
  virtual std::vector<std::string> outputs() const = 0;

  // Parses this kind's options block of a run config, strictly: `block` is the block's map
  // (undefined: every default), `root` the config's top level (where a kind finds an older
  // spelling of its settings), `file` names the config. An unknown key or a bad value throws
  // lemca::Error "file:line:col: <kind>.<key>: ...". Defaults come from
  // task.synthesizer_defaults; budgets and the like are looked up in task.dir.
  virtual std::shared_ptr<const SynthesizerOptions> ParseOptions(const YAML::Node& block,
                                                                 const YAML::Node& root,
                                                                 const std::string& file,
                                                                 const TaskHandle& task) const = 0;

  // Turns `design` into its artifact in out_dir: the files of outputs(), each published
  // atomically, and nothing else. The design is validated with defaults applied (the caller
  // validates it once: jobs::Synthesize, jobs::SynthesizeDesign); the caller also writes
  // the canonical design.yaml that Load and evaluation read, where it wants one. Throws
  // lemca::Error on bad input and on a failure that is a property of the design (NaN in
  // training).
  virtual SynthesisResult Synthesize(const TaskHandle& task, const Design& design,
                                     const SynthesisOptions& options,
                                     const std::filesystem::path& out_dir) const = 0;

  // Whether two designs that are the same controller (engine/design SameController) get
  // one synthesis (msc-ppo: a training is deterministic in the design and the settings, and
  // costly); a kind whose synthesis is cheap synthesizes each.
  virtual bool reuses() const { return false; }
  // Writes into out_dir the artifact of `design` made from `from`, the artifact of another
  // design that is the same controller, as Synthesize would with the same options (a kind
  // that reuses()).
  virtual void Reuse(const TaskHandle& task, const Design& design,
                     const std::filesystem::path& from, const std::filesystem::path& out_dir) const;

  // The task's full-state reference design (its J_oracle), nullopt when this kind has none.
  virtual std::optional<Design> OracleDesign(const TaskInfo& task) const { return std::nullopt; }

  // Reads the artifact of `dir` (and dir/design.yaml, validated by the caller into `design`).
  // Reads task.info and task.dir only (task.env may be null: nothing is simulated). With
  // `expected` (options of this kind), an artifact synthesized with settings that evaluation
  // cannot accept is refused (msc-ppo: monitors trained on another input). Throws
  // lemca::Error naming the file for a missing, corrupt, foreign or refused artifact.
  virtual LoadedController Load(const TaskHandle& task, const Design& design,
                                const std::filesystem::path& dir,
                                const SynthesizerOptions* expected = nullptr) const = 0;
};

}  // namespace lemca
