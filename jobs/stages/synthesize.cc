// synthesize: one design into its controller artifact by its task's synthesizer
// (jobs/synthesis.h): MSC-PPO's checkpoint.h5 and train.h5, or a planner's controller file.
// The synthesizer writes into a scratch folder first and its files are renamed into the
// design folder, so a design folder never holds a half-trained checkpoint.
#include "engine/core/check.h"
#include "engine/core/environment_error.h"
#include "engine/core/yaml_io.h"
#include "engine/design/design_yaml.h"
#include "engine/design/validate.h"
#include "engine/io/artifacts.h"
#include "engine/io/checkpoint.h"
#include "engine/rl/msc_checkpoint.h"
#include "jobs/search/offline_designer.h"
#include "jobs/stages/stages.h"
#include "jobs/synthesis.h"

namespace lemca::jobs {
namespace {

const TaskInfo& Lookup(std::string_view name) { return GetTaskInfo(name); }

bool Validated(const StageContext& c, const std::string& id) {
  const auto record =
      ReadRecord(*c.fs, RunTree::Record(c.tree.design(c.generation, id), "validate"));
  return record && record->outcome == Outcome::kOk;
}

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

  // the earliest design before this one in the plan that is the same controller and whose
  // training is done and ok; its outputs, with this design's identity, are this one's.
  std::optional<std::string> TrainedTwin(const StageContext& c) const {
    for (const PlanEntry& e : LoadPlan(*c.fs, c.tree, c.generation).designs) {
      if (e.id == c.design) break;
      if (!SameControllerAs(c, e.id)) continue;
      StageContext twin = c;
      twin.design = e.id;
      const JobSpec spec = Spec(twin);
      if (!CheckJob(*c.fs, spec).fresh) continue;
      const auto record = ReadRecord(*c.fs, spec.record);
      if (record && record->outcome == Outcome::kOk) return e.id;
    }
    return std::nullopt;
  }

  // the twin's train.h5 and checkpoint.h5 in `tmp`, naming this design as the one trained.
  void ReuseTraining(const StageContext& c, const std::string& twin, const fs::path& tmp) const {
    const fs::path from = c.tree.design(c.generation, twin);
    const fs::path dir = c.tree.design(c.generation, c.design);
    const TaskInfo* info = nullptr;
    const Design design = LoadAndValidate(dir / "design.yaml", Lookup, &info);
    const std::string fingerprint = rl::DesignFingerprint(design, *info);
    io::TrainLog log = io::ReadTrainLog(from / "train.h5");
    log.design_fingerprint = fingerprint;
    io::WriteTrainLog(tmp / "train.h5", log);  // and train.csv, train_eval.csv
    io::Checkpoint checkpoint = io::ReadCheckpoint(from / "checkpoint.h5");
    checkpoint.strings[rl::ckpt::kDesignYaml] = SaveDesign(design, info);
    checkpoint.strings[rl::ckpt::kDesignFingerprint] = fingerprint;
    io::WriteCheckpoint(tmp / "checkpoint.h5", checkpoint);
  }

  BodyResult Run(const StageContext& c) const override {
    const fs::path dir = c.tree.design(c.generation, c.design);
    const fs::path tmp = dir / ".lemca" / "synthesize.tmp";
    c.fs->Remove(tmp);
    c.fs->MakeDirs(tmp);
    // an identical controller earlier in the generation is trained once.
    if (const std::optional<std::string> twin = TrainedTwin(c)) {
      ReuseTraining(c, *twin, tmp);
      Publish(c, dir, tmp);
      return {Outcome::kOk,
              "trained once: the same controller as " + *twin + ", its training reused"};
    }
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
    Publish(c, dir, tmp);
    return {};
  }

  // same-filesystem renames in the synthesizer's order (the controller file last).
  static void Publish(const StageContext& c, const fs::path& dir, const fs::path& tmp) {
    for (const std::string& file : SynthesizerOf(GetTask(c.config->task)).outputs()) {
      c.fs->Rename(tmp / file, dir / file);
    }
    c.fs->Remove(tmp);
  }
};

}  // namespace

bool SameControllerAs(const StageContext& c, const std::string& other) {
  if (GetTask(c.config->task).synthesizer != kMscPpo) return false;
  if (!Validated(c, c.design) || !Validated(c, other)) return false;
  try {
    const Design mine =
        LoadAndValidate(c.tree.design(c.generation, c.design) / "design.yaml", Lookup);
    const Design theirs =
        LoadAndValidate(c.tree.design(c.generation, other) / "design.yaml", Lookup);
    return SameController(mine, theirs);
  } catch (const Error&) {
    return false;
  }
}

const Stage& SynthesizeStage() {
  static const Synthesize stage;
  return stage;
}

}  // namespace lemca::jobs
