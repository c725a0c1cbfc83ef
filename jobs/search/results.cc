#include "jobs/search/results.h"

#include <cmath>

#include "engine/core/check.h"
#include "engine/design/design_yaml.h"
#include "jobs/scheduler/job.h"

namespace lemca::jobs {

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
  if (synthesize && synthesize->outcome == Outcome::kOk) r.note = synthesize->message;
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
      r.metrics = io::ReadMetrics(dir / "metrics.h5");
      r.status = "ok";
      if (!std::isfinite(r.metrics->J_mean) || !std::isfinite(r.metrics->R_per_step_mean)) {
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
  c.R = r.metrics->R_per_step_mean;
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

}  // namespace lemca::jobs
