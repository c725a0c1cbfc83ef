// The comparison page of several runs (`lemca report RUN1 RUN2 ...`, or an experiment folder
// such as `lemca ablation`'s): the experiment-grid table (one row per run: variant or BO
// template, seed, target, budget, designer, evaluations, returned design), the ablation
// curves (1/R of the best feasible design vs generation per variant, seeds faint, median bold)
// and the BO-MSC curves (1/R of the best feasible vs evaluations per template, the GA runs'
// best as a band). Each run's own report is written too and linked. Runs of different tasks
// are refused.
#pragma once

#include <filesystem>
#include <vector>

namespace lemca::jobs {

// The run folders an argument names: itself when it holds run.yaml, else its sub-folders that
// do (sorted). Throws lemca::Error when it names none.
std::vector<std::filesystem::path> ExpandRuns(const std::filesystem::path& dir);

// Writes out_dir/index.html (+ compare.json, ablation.png, bo.png) and returns out_dir.
std::filesystem::path WriteComparison(const std::vector<std::filesystem::path>& runs,
                                      const std::filesystem::path& out_dir);

}  // namespace lemca::jobs
