// What a run report says, apart from how it is shown: the designs, the best design after
// each generation (the archive argmin the run returns), the verdict against the monolith
// frontier at the target (or, for BO-MSC, the cheapest feasible candidate), the learning
// curves of the trainings and the LLM usage. The run page (report.cc), the CLI summary of
// `lemca generation` and the comparison page (compare.cc) all read it.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "jobs/run_config.h"
#include "jobs/scheduler/file_system.h"
#include "jobs/search/llm_usage.h"
#include "jobs/tree.h"

namespace lemca::jobs {

// the design that ranks first (feasible first, then cheapest; selection.h) among `results`
// with metrics, or nullptr when none has any.
const DesignResult* ArchiveArgmin(const std::vector<DesignResult>& results, double target);

// one training seed's evaluations (train.h5 /iterations rows with a J_eval).
struct SeedCurve {
  int64_t seed = 0;
  std::vector<int64_t> env_steps;
  std::vector<double> cpu_s;  // process CPU seconds; empty in logs written before it existed
  std::vector<double> J_eval;
};

// an LLM designer's proposal of one design: its usage and the saved exchange.
struct ProposalUsage {
  llm::UsageTotals usage;
  std::vector<std::filesystem::path> prompts;  // proposal/call_<n>.prompt.md, call order
  std::vector<std::filesystem::path> replies;  // proposal/call_<n>.reply.md
};

struct ReportDesign {
  const DesignResult* result = nullptr;
  std::filesystem::path dir;         // the design folder
  bool feasible = false;             // ok, with metrics, and J meets the target
  std::vector<SeedCurve> curves;     // empty when train.h5 is absent (a planner, not trained)
  std::optional<ProposalUsage> llm;  // an LLM designer's proposal
};

// the question a GA run answers: does an offspring meet the target more cheaply than the
// cheapest seed monolith that meets it?
struct FrontierVerdict {
  const DesignResult* cheapest_seed = nullptr;       // feasible generation-0 design, cheapest
  const DesignResult* cheapest_offspring = nullptr;  // feasible later design, cheapest
  bool beaten() const;
  double saving() const;  // 1 - R(offspring) / R(seed), when beaten
};

// a BO-MSC run: its template and the cheapest feasible candidate, with when it was found.
struct BoVerdict {
  std::string template_name;
  int per_round = 0;
  int evaluations = 0;
  const DesignResult* best = nullptr;
  int found_at = 0;  // 1-based evaluation index of `best`
};

struct ReportModel {
  // the designs and verdicts point into `results`: a model moves, it is never copied.
  ReportModel() = default;
  ReportModel(ReportModel&&) = default;
  ReportModel(const ReportModel&) = delete;
  ReportModel& operator=(const ReportModel&) = delete;

  std::filesystem::path run;
  RunConfig config;
  int last = -1;  // last generation with a plan
  std::vector<DesignResult> results;
  std::vector<ReportDesign> designs;  // one per result, same order
  // the best design among everything evaluated up to generation g (nullptr while none).
  std::vector<const DesignResult*> best_per_generation;
  // the best design after each evaluated design (evaluation order), for the best-so-far curve
  std::vector<const DesignResult*> best_so_far;
  std::optional<BoVerdict> bo;                // a BO-MSC run
  FrontierVerdict frontier;                   // GA runs
  std::optional<llm::UsageTotals> llm_usage;  // the run's usage.json, when the designer is an LLM

  // the design the run returns: the archive argmin after the last generation.
  const DesignResult* returned() const;
  bool Feasible(const DesignResult& r) const;
};

// Reads the run at `tree` (its frozen config, every design's results, train logs and usage).
// Throws lemca::Error when the folder is not a run or no generation has started.
ReportModel LoadReportModel(const FileSystem& fs, const RunTree& tree);

}  // namespace lemca::jobs
