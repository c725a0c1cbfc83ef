// The dense monolith sweep in a run report (clutter-nav; paper appendix, "Experimental
// Setup"): the rows of `lemca sweep`'s sweep.h5 as points in (1/cpt90, R per step), its
// Pareto frontier among rows with success >= 0.8 (nav::ParetoFrontier), the cheapest row at
// each 1/cpt90 target, and the run's evaluated designs over it. scripts/plot_report.py draws
// data["sweep"] as sweep.png.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "jobs/tree.h"

namespace lemca::jobs {

struct SweepSection {
  nlohmann::ordered_json data;  // data.json's "sweep": rows, frontier, designs, targets
  std::string html;             // the report's section (heading, table of the frontier)
};

// The sweep folder a report of `run_dir` draws: `sweep_dir` when given, else <run>/sweep
// when it holds a sweep.h5; nullopt when there is none.
std::optional<std::filesystem::path> FindSweep(const std::filesystem::path& run_dir,
                                               const std::filesystem::path& sweep_dir);

// Reads <sweep_dir>/sweep.h5 (throws naming the file when it is not one) and places the
// designs that report inv_cpt90 over it; `target` is the run's 1/cpt90 target.
SweepSection MakeSweepSection(const std::filesystem::path& sweep_dir,
                              const std::vector<DesignResult>& designs, double target);

}  // namespace lemca::jobs
