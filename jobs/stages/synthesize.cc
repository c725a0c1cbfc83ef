// synthesize: one design into its controller artifact by its task's synthesizer
// (jobs/synthesis.h): MSC-PPO's checkpoint.h5 and train.h5, or a planner's controller file.
// The synthesizer writes its outputs into a scratch folder first and they are renamed into
// the design folder, so a design folder never holds a half-trained checkpoint; the design
// folder's design.yaml is the one the stage read.
#include "engine/core/check.h"
#include "engine/core/environment_error.h"
#include "engine/core/yaml_io.h"
#include "engine/design/design_yaml.h"
#include "engine/design/validate.h"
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

class Synthesis : public Stage {
 public:
  std::string_view name() const override { return "synthesize"; }
  bool per_design() const override { return true; }
  bool heavy() const override { return true; }

  JobSpec Spec(const StageContext& c) const override {
    const fs::path dir = c.tree.design(c.generation, c.design);
    const RunConfig& rc = *c.config;
    const std::shared_ptr<const SynthesizerOptions> kind = SynthesizerOptionsOf(rc);
    JobSpec s = stage_util::DesignJob(c, "synthesize");
    s.inputs = {dir / "design.yaml"};
    for (const fs::path& file : kind->Inputs()) s.inputs.push_back(file);
    s.upstream = {RunTree::Record(dir, "validate")};
    for (const std::string& file : SynthesizerOf(GetTask(rc.task)).outputs()) {
      s.outputs.push_back(dir / file);
    }
    s.scratch = {dir / ".lemca" / "synthesize.tmp"};
    s.config = {{"seed", std::to_string(rc.seed)}, {"cost_structure", rc.cost_structure}};
    for (auto& entry : kind->JobConfig(rc.target)) s.config.push_back(std::move(entry));
    return s;
  }

  // the earliest design before this one in the plan that is the same controller and whose
  // synthesis is done and ok; its outputs, with this design's identity, are this one's.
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

  BodyResult Run(const StageContext& c) const override {
    const fs::path dir = c.tree.design(c.generation, c.design);
    const fs::path tmp = dir / ".lemca" / "synthesize.tmp";
    const TaskEntry& task = GetTask(c.config->task);
    const Synthesizer& synthesizer = SynthesizerOf(task);
    c.fs->Remove(tmp);
    c.fs->MakeDirs(tmp);
    // an identical controller earlier in the generation is synthesized once (where the kind
    // reuses: msc-ppo's trainings).
    if (const std::optional<std::string> twin = TrainedTwin(c)) {
      const Design design = LoadAndValidate(dir / "design.yaml", Lookup);
      synthesizer.Reuse(task.Handle(), design, c.tree.design(c.generation, *twin), tmp);
      Publish(c, dir, tmp);
      return {Outcome::kOk,
              "trained once: the same controller as " + *twin + ", its training reused"};
    }
    // a property of the design (invalid, diverged) is a verdict; a fault of the environment
    // (disk full, I/O error) is not: it stops the job unrecorded, so the next run retries.
    try {
      // the design this job reads, validated once here (the synthesizer trusts it).
      const Design design = LoadAndValidate(dir / "design.yaml", Lookup);
      SynthesisOptions options;
      options.seed = c.config->seed;
      options.cost_structure = c.config->cost_structure;
      options.J_target = c.config->target;
      options.kind = SynthesizerOptionsOf(*c.config);
      options.quiet = c.quiet;
      jobs::Synthesize(design, options, tmp);
    } catch (const EnvironmentError&) {
      c.fs->Remove(tmp);
      throw;
    } catch (const Error& e) {
      // a failed retraining leaves no checkpoint of an earlier run beside its record.
      c.fs->Remove(tmp);
      for (const std::string& file : synthesizer.outputs()) c.fs->Remove(dir / file);
      return {Outcome::kFailed, e.what()};
    }
    Publish(c, dir, tmp);
    return {};
  }

  // same-filesystem renames in the synthesizer's order (the controller file last); the
  // scratch folder holds nothing else.
  static void Publish(const StageContext& c, const fs::path& dir, const fs::path& tmp) {
    for (const std::string& file : SynthesizerOf(GetTask(c.config->task)).outputs()) {
      c.fs->Rename(tmp / file, dir / file);
    }
    c.fs->Remove(tmp);
  }
};

}  // namespace

bool SameControllerAs(const StageContext& c, const std::string& other) {
  if (!SynthesizerOf(GetTask(c.config->task)).reuses()) return false;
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
  static const Synthesis stage;
  return stage;
}

}  // namespace lemca::jobs
