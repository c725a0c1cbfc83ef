// The generation driver behind `lemca generation` (SPEC §8): resolves and freezes the run
// config, then runs generation G, first any earlier generation that is missing. Each
// generation: select here, then propose/validate/synthesize/evaluate per design and
// summarize/survive on the chosen executor. Done work is skipped by fingerprint, so a
// rerun of a finished generation does nothing, and a killed run resumes where it stopped.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "jobs/run_config.h"
#include "jobs/scheduler/executor.h"
#include "jobs/scheduler/file_system.h"
#include "jobs/scheduler/progress.h"
#include "jobs/stages/stage.h"
#include "jobs/tree.h"

namespace lemca::jobs {

struct DriverOptions {
  std::filesystem::path run_dir;
  int generation = -1;  // -1: the config's `generations`
  std::optional<std::filesystem::path> config_file;
  std::string executor;                // "" = the config's executor.kind
  std::filesystem::path lemca_binary;  // the executable children run (`lemca stage`)
  bool progress = true;                // live progress on stderr
};

// The config file a new run uses when none is given: tasks/point-to-disk/runs/<run name>.yaml
// when it exists (so `make generation RUN=smoke` picks the smoke config), else default.yaml.
std::filesystem::path DefaultConfigFile(const std::filesystem::path& run_dir);

// The config a new run takes without --config: tasks/point-to-disk/runs/<run name>.yaml;
// an Error listing the configs there when there is none.
std::filesystem::path NamedRunConfig(const RunTree& tree);

// The run's config: the frozen run.yaml when there is one (a given config must equal it,
// else an error lists the differing keys), else the given config, frozen now. A new run
// without a config takes tasks/point-to-disk/runs/<run name>.yaml and says so on stderr;
// when there is no such file it is an error that lists the configs there (a mistyped
// `make generation RUN=smok` starts nothing).
RunConfig ResolveRunConfig(FileSystem* fs, const RunTree& tree,
                           const std::optional<std::filesystem::path>& config_file);

// The frozen config of an existing run; throws when the run has none.
RunConfig LoadFrozenConfig(const FileSystem& fs, const RunTree& tree);

struct GenerationOutcome {
  int generation = 0;
  std::vector<DesignResult> designs;
  double wall_s = 0.0;  // second
};

// Runs generations 0..G as needed; returns every generation's outcome (done ones included).
// Throws lemca::Error listing the jobs that errored.
std::vector<GenerationOutcome> RunGenerations(const DriverOptions& options);

// What one kind of round brings to the driver loop (RunRounds): the GA's generations
// (RunGenerations, a designer proposes, summarize and survive close each generation) and
// BO-MSC's rounds (bo::RunBo, a planner plans and proposes) differ only here.
struct RoundSource {
  std::string noun;                       // "generation", "bo round" (messages)
  Designer* designer = nullptr;           // the GA's designer
  const RoundPlanner* planner = nullptr;  // BO-MSC's optimiser; set: no summarize or survive
  // after the round's jobs ran, also when some did not finish (the LLM usage totals).
  std::function<void(int round)> after_jobs;
  // appended to the unfinished-jobs error when a job stopped on a run-wide limit.
  std::function<std::string()> limit_note;
  // a finished round (its notes): false stops the loop after it. An empty plan (nothing left
  // to try) is told here too, then stops the loop and is not returned.
  std::function<bool(const GenerationOutcome& outcome)> finished;
};

// The driver loop of both: rounds 0..last of the run (its tree and resolved config), each its
// select job here, then its jobs on the run's executor (children run `lemca_binary`), then
// its designs' results. Throws lemca::Error listing the jobs that did not finish.
std::vector<GenerationOutcome> RunRounds(FileSystem* fs, const RunTree& tree,
                                         const RunConfig& config, Progress* progress, int last,
                                         const std::filesystem::path& lemca_binary,
                                         const RoundSource& source);

// The executor a run's config asks for: Slurm job arrays (logs under `slurm_logs`) or local
// children.
std::unique_ptr<Executor> MakeExecutor(FileSystem* fs, const ExecutorParams& params,
                                       const std::filesystem::path& slurm_logs, Progress* progress);

// One generation's (or BO round's) work on the run's executor: the select stage here, then
// the jobs `build` makes for the plan it wrote (given the threads each job may use), counted
// as two jobs per design in `base.progress`. Returns the plan and the jobs that did not finish.
struct PlanRun {
  GenerationPlan plan;
  std::vector<std::string> errors;
  bool limit_reached = false;  // a job stopped on a run-wide limit (the LLM usage budget)
};
PlanRun RunPlan(const StageContext& base,
                const std::function<std::vector<Job>(const GenerationPlan&, int threads)>& build);

// "<what>: N job(s) did not finish:" and one line a job.
std::string UnfinishedJobs(const std::string& what, const std::vector<std::string>& errors);

// The summary table of a generation: id, parent, J, R, feasible, status.
std::string SummaryTable(const std::vector<DesignResult>& designs, double target);

}  // namespace lemca::jobs
