#include <cmath>

#include "engine/core/check.h"
#include "engine/core/spellcheck.h"
#include "engine/design/design_yaml.h"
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

GenerationPlan LoadPlan(const FileSystem& fs, const RunTree& tree, int generation) {
  const fs::path path = tree.plan(generation);
  if (!fs.IsFile(path)) {
    throw Error(path.string() + ": no plan for generation " + std::to_string(generation) +
                " (stage select has not run)");
  }
  return ParsePlan(fs.Read(path), path.string());
}

// status from the job records, first failure wins: invalid, then failed, then ok.
DesignResult LoadDesignResult(const FileSystem& fs, const RunTree& tree, const PlanEntry& entry,
                              int generation) {
  DesignResult r;
  r.id = entry.id;
  r.generation = generation;
  if (entry.objective != "seed" && entry.objective != "bo") {
    r.parent = entry.parent.id;
    r.parent_generation = entry.parent.generation;
  }
  const fs::path dir = tree.design(generation, entry.id);
  if (fs.IsFile(dir / "design.yaml")) {
    try {
      const Design d = ParseDesign(fs.Read(dir / "design.yaml"), (dir / "design.yaml").string());
      r.name = d.name;
      r.rationale = d.rationale;
    } catch (const Error&) {
      // an unparseable design is reported by its validation record.
    }
  }
  const auto validate = ReadRecord(fs, RunTree::Record(dir, "validate"));
  const auto synthesize = ReadRecord(fs, RunTree::Record(dir, "synthesize"));
  const auto evaluate = ReadRecord(fs, RunTree::Record(dir, "evaluate"));
  if (synthesize) r.wall_s += synthesize->wall_s;
  if (evaluate) r.wall_s += evaluate->wall_s;
  if (validate && validate->outcome != Outcome::kOk) {
    r.status = "invalid";
    r.reason = validate->message.rfind("invalid: ", 0) == 0 ? validate->message.substr(9)
                                                            : validate->message;
  } else if (synthesize && synthesize->outcome == Outcome::kFailed) {
    r.status = "failed";
    r.reason = "synthesize: " + synthesize->message;
  } else if (evaluate && evaluate->outcome == Outcome::kFailed) {
    r.status = "failed";
    r.reason = "evaluate: " + evaluate->message;
  } else if (evaluate && evaluate->outcome == Outcome::kOk && fs.IsFile(dir / "metrics.h5")) {
    try {
      r.metrics = ReadDesignMetrics(dir / "metrics.h5");
      r.status = "ok";
      if (!std::isfinite(r.metrics->J_mean) || !std::isfinite(r.metrics->R_per_step)) {
        r.status = "failed";
        r.reason = "evaluate: non-finite J or R in metrics.h5";
        r.metrics.reset();
      }
    } catch (const Error& e) {
      r.status = "failed";
      r.reason = e.what();
    }
  }
  return r;
}

std::vector<DesignResult> LoadResults(const FileSystem& fs, const RunTree& tree,
                                      int last_generation) {
  std::vector<DesignResult> results;
  for (int g = 0; g <= last_generation; ++g) {
    if (!fs.IsFile(tree.plan(g))) continue;
    for (const PlanEntry& e : LoadPlan(fs, tree, g).designs) {
      results.push_back(LoadDesignResult(fs, tree, e, g));
    }
  }
  return results;
}

Candidate ToCandidate(const DesignResult& r) {
  LEMCA_CHECK(r.metrics.has_value(), "design " + r.id + " has no metrics");
  Candidate c;
  c.id = r.id;
  c.generation = r.generation;
  c.J = r.metrics->J_mean;
  c.R = r.metrics->R_per_step;
  if (const auto it = r.metrics->task_metrics.find("success_rate");
      it != r.metrics->task_metrics.end()) {
    c.success_rate = it->second;
  }
  // clutter-nav: the target is on 1/cpt90 (J_mean is the success rate, the return).
  if (const auto it = r.metrics->task_metrics.find("inv_cpt90");
      it != r.metrics->task_metrics.end()) {
    c.J = it->second;
  }
  return c;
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
