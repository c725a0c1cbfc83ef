// A run's results read back from its tree: the plan of a generation, and what is known of
// each of its designs (records, design file, metrics.h5), for the stages, the designers and
// the drivers alike.
#pragma once

#include <vector>

#include "jobs/scheduler/file_system.h"
#include "jobs/search/plan_io.h"
#include "jobs/search/selection.h"
#include "jobs/tree.h"

namespace lemca::jobs {

// The plan of generation g (plan.yaml, written by select); throws when it is missing.
GenerationPlan LoadPlan(const FileSystem& fs, const RunTree& tree, int generation);

// What is known about design `id` of generation g: status from its job records, name and
// rationale from its design file, metrics from metrics.h5.
DesignResult LoadDesignResult(const FileSystem& fs, const RunTree& tree, const PlanEntry& entry,
                              int generation);
// Every design of generations 0..g, in order.
std::vector<DesignResult> LoadResults(const FileSystem& fs, const RunTree& tree,
                                      int last_generation);

// A result as selection sees it (status must be ok).
Candidate ToCandidate(const DesignResult& result);

}  // namespace lemca::jobs
