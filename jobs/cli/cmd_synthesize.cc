// lemca synthesize FILE --out DIR: MSC-PPO on one design (SPEC §12); prints
// {"out": DIR, "wall_s": ...}. A DIR holding another design's results is refused unless
// --force, which clears them; retraining the same design first drops the metrics and
// rollouts of the checkpoint it replaces.
#include <filesystem>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/check.h"
#include "engine/design/design_yaml.h"
#include "engine/design/validate.h"
#include "jobs/cli/command.h"
#include "jobs/cli/training_options.h"
#include "jobs/synthesis.h"
#include "tasks/task_registry.h"

namespace lemca::cli {
namespace {

namespace fs = std::filesystem;

struct SynthesizeArgs {
  std::string file, out;
  bool force = false;
  SynthesisOptions options;
  SynthesizerFlags flags;
};

// the evaluation files of a design folder: they describe one controller.
constexpr const char* kEvaluation[] = {"metrics.h5", "rollouts.h5"};

const TaskInfo& Lookup(std::string_view name) { return GetTaskInfo(name); }

// what a design folder holds besides its design.yaml: the files of the design's synthesizer
// (msc-ppo's checkpoint.h5 and train.h5 when the design does not validate) and the evaluation.
std::vector<std::string> Results(const fs::path& file) {
  const Validation v = ValidateDesignFile(file, Lookup);
  std::vector<std::string> files = {"checkpoint.h5", "train.h5"};
  if (v.ok()) files = jobs::SynthesizerOf(GetTask(v.design.task)).outputs();
  files.insert(files.end(), std::begin(kEvaluation), std::end(kEvaluation));
  return files;
}

// true when out/design.yaml is the design of `file` (compared with defaults applied).
bool SameDesignAs(const fs::path& file, const fs::path& out) {
  const Validation here = ValidateDesignFile(file, Lookup);
  const Validation there = ValidateDesignFile(out / "design.yaml", Lookup);
  return here.ok() && there.ok() && SameDesign(here.design, there.design);
}

// refuses (or with force clears) a folder holding the results of another design; returns
// whether the folder holds results of this one.
bool PrepareOut(const fs::path& file, const fs::path& out, bool force) {
  std::error_code ec;
  const std::vector<std::string> results = Results(file);
  std::vector<std::string> held;
  for (const std::string& name : results) {
    if (fs::exists(out / name, ec)) held.push_back(name);
  }
  if (held.empty()) return false;
  if (SameDesignAs(file, out)) return true;
  if (!force) {
    std::string list;
    for (const std::string& name : held) list += (list.empty() ? "" : ", ") + name;
    throw Error(out.string() + ": holds the results of another design (" + list + "; its " +
                "design.yaml is not " + file.string() +
                "); use another --out, or --force to clear them");
  }
  for (const std::string& name : results) fs::remove(out / name, ec);
  fs::remove(out / "design.yaml", ec);
  return false;
}

const Registrar kSynthesize(
    "synthesize", "train the mode-switching controller of a design (MSC-PPO)", [](CLI::App* sub) {
      auto a = std::make_shared<SynthesizeArgs>();
      sub->add_option("FILE", a->file, "design file (.yaml)")->required();
      sub->add_option("--out", a->out, "output folder (design.yaml, checkpoint.h5, train.h5)")
          ->required();
      sub->add_option("--cost-structure", a->options.cost_structure,
                      "cost structure recorded with the result (default: the task's first)");
      sub->add_flag("--force", a->force,
                    "clear an --out folder that holds another design's results");
      sub->add_option("--monitor-input", a->flags.monitor_input,
                      "msc-ppo: what learned monitors read: task (its default), observation, "
                      "privileged")
          ->check(CLI::IsMember({"task", "observation", "privileged"}));
      sub->add_option("--target", a->options.J_target,
                      "J_target: keep the checkpoint that reaches it at the lowest cost (default: "
                      "the highest J)");
      AddTrainingOptions(sub, &a->options, &a->flags);
      return [a]() {
        // retraining: the evaluation of the checkpoint being replaced goes first.
        if (PrepareOut(a->file, a->out, a->force)) {
          std::error_code ec;
          for (const char* name : kEvaluation) fs::remove(fs::path(a->out) / name, ec);
        }
        // the flags are the settings of the design's synthesizer, checked by its kind.
        const Validation v = ValidateDesignFile(a->file, Lookup);
        if (!v.ok()) throw Error(v.Message());
        a->options.kind = jobs::CommandLineOptions(v.design.task, a->flags.Block(), "command line");
        return PrintTrainingResult(a->out, jobs::SynthesizeDesign(a->file, a->options, a->out));
      };
    });

}  // namespace
}  // namespace lemca::cli
