// synthesize: one design into its controller artifact by its task's synthesizer
// (jobs/synthesis.h): MSC-PPO's checkpoint.h5 and train.h5, or a planner's controller file.
// The synthesizer writes into a scratch folder first and its files are renamed into the
// design folder, so a design folder never holds a half-trained checkpoint.
#include "engine/core/check.h"
#include "engine/core/environment_error.h"
#include "engine/core/yaml_io.h"
#include "jobs/stages/stages.h"
#include "jobs/synthesis.h"

namespace lemca::jobs {
namespace {

class Synthesize : public Stage {
 public:
  std::string_view name() const override { return "synthesize"; }
  bool per_design() const override { return true; }
  bool heavy() const override { return true; }

  JobSpec Spec(const StageContext& c) const override {
    const fs::path dir = c.tree.design(c.generation, c.design);
    const RunConfig& rc = *c.config;
    JobSpec s = stage_util::DesignJob(c, "synthesize");
    s.inputs = {dir / "design.yaml"};
    if (GetTask(rc.task).synthesizer == kMscPpo) s.inputs.push_back(BudgetFile(rc));
    s.upstream = {RunTree::Record(dir, "validate")};
    for (const std::string& file : SynthesizerOf(GetTask(rc.task)).outputs()) {
      s.outputs.push_back(dir / file);
    }
    s.scratch = {dir / ".lemca" / "synthesize.tmp"};
    s.config = {{"budget", rc.budget},
                {"synthesis.seeds", std::to_string(rc.synthesis_seeds)},
                {"seed", std::to_string(rc.seed)},
                {"monitor_input", rc.monitor_input},
                {"cost_structure", rc.cost_structure}};
    // msc-ppo keeps the checkpoint that is best for the run's objective.
    if (GetTask(rc.task).synthesizer == kMscPpo) {
      s.config.push_back({"select_target", FormatNumber(rc.target)});
    }
    return s;
  }

  BodyResult Run(const StageContext& c) const override {
    const fs::path dir = c.tree.design(c.generation, c.design);
    const fs::path tmp = dir / ".lemca" / "synthesize.tmp";
    c.fs->Remove(tmp);
    c.fs->MakeDirs(tmp);
    SynthesisOptions options;
    options.budget = c.config->budget;
    options.seeds = c.config->synthesis_seeds;
    options.seed = c.config->seed;
    options.monitor_input = c.config->monitor_input;
    options.cost_structure = c.config->cost_structure;
    if (GetTask(c.config->task).synthesizer == kMscPpo) options.J_target = c.config->target;
    options.quiet = c.quiet;
    // a property of the design (invalid, diverged) is a verdict; a fault of the environment
    // (disk full, I/O error) is not: it stops the job unrecorded, so the next run retries.
    try {
      SynthesizeDesign(dir / "design.yaml", options, tmp);
    } catch (const EnvironmentError&) {
      c.fs->Remove(tmp);
      throw;
    } catch (const Error& e) {
      // a failed retraining leaves no checkpoint of an earlier run beside its record.
      c.fs->Remove(tmp);
      for (const std::string& file : SynthesizerOf(GetTask(c.config->task)).outputs()) {
        c.fs->Remove(dir / file);
      }
      return {Outcome::kFailed, e.what()};
    }
    // publish: same-filesystem renames in the synthesizer's order (the controller file last).
    for (const std::string& file : SynthesizerOf(GetTask(c.config->task)).outputs()) {
      c.fs->Rename(tmp / file, dir / file);
    }
    c.fs->Remove(tmp);
    return {};
  }
};

}  // namespace

const Stage& SynthesizeStage() {
  static const Synthesize stage;
  return stage;
}

}  // namespace lemca::jobs
