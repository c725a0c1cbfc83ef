// The run report (SPEC §9): artifacts/<run>/report/ with index.html (opens offline), the
// performance-resource plane (seeds as the monolith frontier, designs coloured by generation,
// the target line), the best design per generation, mode occupancy and the genealogy as PNGs
// (scripts/plot_report.py with Debian's matplotlib), and every design's YAML and diff.
#pragma once

#include <filesystem>

namespace lemca::jobs {

// Writes the report of the run at `run_dir` into `out_dir` (default <run>/report) and
// returns that folder; the run itself is only read, so it may be read-only. Without
// matplotlib the page is still written, with a note where the plots would be. A clutter-nav
// sweep (`sweep_dir`, else <run>/sweep when it exists) adds its section (sweep_section.h).
std::filesystem::path WriteReport(const std::filesystem::path& run_dir,
                                  const std::filesystem::path& sweep_dir = {},
                                  const std::filesystem::path& out_dir = {});

}  // namespace lemca::jobs
