#include "engine/core/check.h"
#include "engine/core/spellcheck.h"
#include "jobs/stages/stages.h"
#include "tasks/task_registry.h"

namespace lemca::jobs {

const std::vector<const Stage*>& Stages() {
  static const std::vector<const Stage*> stages = {
      &SelectStage(),   &ProposeStage(),   &ValidateStage(), &SynthesizeStage(),
      &EvaluateStage(), &SummarizeStage(), &SurviveStage(),
  };
  return stages;
}

const Stage& GetStage(std::string_view name) {
  std::vector<std::string> names;
  for (const Stage* s : Stages()) {
    if (s->name() == name) return *s;
    names.emplace_back(s->name());
  }
  throw Error(UnknownName("stage", name, names));
}

namespace stage_util {

PlanEntry EntryOf(const StageContext& c) {
  for (const PlanEntry& e : LoadPlan(*c.fs, c.tree, c.generation).designs) {
    if (e.id == c.design) return e;
  }
  std::vector<std::string> ids;
  for (const PlanEntry& e : LoadPlan(*c.fs, c.tree, c.generation).designs) ids.push_back(e.id);
  throw Error(c.tree.plan(c.generation).string() + ": " + UnknownName("design", c.design, ids));
}

fs::path DesignDirOf(const RunTree& tree, const Candidate& c) {
  return tree.design(c.generation, c.id);
}

std::vector<fs::path> DesignFiles(const StageContext& c, const char* file) {
  std::vector<fs::path> files;
  for (const PlanEntry& e : LoadPlan(*c.fs, c.tree, c.generation).designs) {
    files.push_back(c.tree.design(c.generation, e.id) / file);
  }
  return files;
}

DigestedInput MetricsInput(const fs::path& metrics_h5) {
  return {metrics_h5, [](const fs::path& p) { return MetricsDigest(p); }};
}

// the run folder and the tasks folder: fingerprints name files relative to them.
std::vector<std::pair<std::string, fs::path>> Roots(const StageContext& c) {
  std::vector<std::pair<std::string, fs::path>> roots = {{"run", c.tree.run()}};
  if (c.config != nullptr) {
    roots.emplace_back("tasks", fs::path(TaskDir(c.config->task)).parent_path());
  }
  return roots;
}

JobSpec DesignJob(const StageContext& c, const char* stage) {
  JobSpec s;
  s.stage = stage;
  s.generation = c.generation;
  s.design = c.design;
  s.record = RunTree::Record(c.tree.design(c.generation, c.design), stage);
  s.roots = Roots(c);
  return s;
}

JobSpec GenerationJob(const StageContext& c, const char* stage) {
  JobSpec s;
  s.stage = stage;
  s.generation = c.generation;
  s.record = RunTree::Record(c.tree.gen(c.generation), stage);
  s.roots = Roots(c);
  return s;
}

fs::path DesignFile(const StageContext& c) {
  return c.tree.design(c.generation, c.design) / "design.yaml";
}

}  // namespace stage_util
}  // namespace lemca::jobs
