// The stages of a generation (SPEC §8): select -> propose -> validate -> synthesize ->
// evaluate -> summarize -> survive. Each is a job per design (propose, validate, synthesize,
// evaluate) or per generation (select, summarize, survive) with declared inputs and outputs,
// rerunnable alone (`lemca stage NAME --run R --gen G [--design ID]`).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/design/task_info.h"
#include "jobs/run_config.h"
#include "jobs/scheduler/file_system.h"
#include "jobs/scheduler/job.h"
#include "jobs/scheduler/progress.h"
#include "jobs/search/designer.h"
#include "jobs/search/plan_io.h"
#include "jobs/tree.h"

namespace lemca::jobs {

struct StageContext {
  RunTree tree{""};
  const RunConfig* config = nullptr;
  const TaskInfo* task = nullptr;
  int generation = 0;
  std::string design;  // per-design stages
  FileSystem* fs = nullptr;
  Designer* designer = nullptr;  // propose and summarize only
  bool quiet = false;            // no progress lines from training
  Progress* progress = nullptr;  // the driver's live lines (in-process jobs; may be null)
};

class Stage {
 public:
  virtual ~Stage() = default;
  virtual std::string_view name() const = 0;
  virtual bool per_design() const = 0;
  // training and evaluation: run as child processes (local) or Slurm array tasks.
  virtual bool heavy() const { return false; }
  virtual JobSpec Spec(const StageContext& context) const = 0;
  // Does the work. A per-design failure that is a result (an invalid design, a training
  // that diverged) is returned as kFailed; infrastructure errors throw.
  virtual BodyResult Run(const StageContext& context) const = 0;
};

// The seven stages in pipeline order.
const std::vector<const Stage*>& Stages();
// The stage called `name`; throws lemca::Error with did-you-mean.
const Stage& GetStage(std::string_view name);

// The plan of generation g (plan.yaml, written by select); throws when it is missing.
GenerationPlan LoadPlan(const FileSystem& fs, const RunTree& tree, int generation);

// What is known about design `id` of generation g: status from its job records, name and
// rationale from its design file, metrics from metrics.h5.
DesignResult LoadDesignResult(const FileSystem& fs, const RunTree& tree, const PlanEntry& entry,
                              int generation);
// Every design of generations 0..g, in order.
std::vector<DesignResult> LoadResults(const FileSystem& fs, const RunTree& tree,
                                      int last_generation);

// Makes archive.h5 hold one row per design of every summarized generation (and of
// generation `including`, being summarized), rewriting it only when it is missing,
// unreadable or its results differ. Returns what was done ("" when nothing was).
std::string RebuildArchive(const FileSystem& fs, const RunTree& tree, double target,
                           int including = -1);

// A result as selection sees it (status must be ok).
Candidate ToCandidate(const DesignResult& result);

}  // namespace lemca::jobs
