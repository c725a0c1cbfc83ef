// The deterministic design log (the offline designer's CompactSummary): after each
// generation, a short markdown page of measured trade-offs recomputed from the whole archive,
// so it stays compact however long the run: the best feasible design, the cheapest design
// per performance level, the Pareto front, this generation's offspring against their parents,
// and which mutations helped.
#pragma once

#include <string>

#include "jobs/search/designer.h"

namespace lemca::jobs {

std::string DeterministicDesignLog(const SummaryContext& context);

}  // namespace lemca::jobs
