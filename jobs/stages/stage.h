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
#include "jobs/search/results.h"
#include "jobs/tree.h"

namespace lemca::jobs {

class RoundPlanner;

struct StageContext {
  RunTree tree{""};
  const RunConfig* config = nullptr;
  const TaskInfo* task = nullptr;
  int generation = 0;
  std::string design;  // per-design stages
  FileSystem* fs = nullptr;
  Designer* designer = nullptr;           // propose and summarize only
  bool quiet = false;                     // no progress lines from training
  Progress* progress = nullptr;           // the driver's live lines (in-process jobs; may be null)
  const RoundPlanner* planner = nullptr;  // select and propose: null = the GA's (designer)
};

// Plans the rounds of a run whose designs do not come from the GA's designers: BO-MSC
// (jobs/bo) plans each round with its optimiser. The select stage and the propose stage of a
// planned candidate hand over to it; the driver of such a run (and `lemca stage` on one) sets
// StageContext::planner, so the stages know nothing of the planner's folder.
class RoundPlanner {
 public:
  virtual ~RoundPlanner() = default;
  // select: round c.generation's plan.yaml (and what the planner keeps beside it).
  virtual JobSpec PlanSpec(const StageContext& c) const = 0;
  virtual BodyResult Plan(const StageContext& c) const = 0;
  // propose: the inputs of candidate c.design (added to `inputs`), then its design.yaml.
  virtual void CandidateInputs(const StageContext& c, std::vector<fs::path>* inputs) const = 0;
  virtual BodyResult WriteCandidate(const StageContext& c) const = 0;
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

// Makes archive.h5 hold one row per design of every summarized generation (and of
// generation `including`, being summarized), rewriting it only when it is missing,
// unreadable or its results differ. Returns what was done ("" when nothing was).
std::string RebuildArchive(const FileSystem& fs, const RunTree& tree, double target,
                           int including = -1);

// Whether design `other` of generation c.generation is the same controller as c.design (the
// same design file but for name and rationale, both validated) and the task trains its
// controllers (MSC-PPO: training is deterministic in the design and the run's settings, so
// the two trainings would be identical). synthesize then reuses the earlier one's training.
bool SameControllerAs(const StageContext& c, const std::string& other);

}  // namespace lemca::jobs
