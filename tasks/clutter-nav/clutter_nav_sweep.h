// The dense monolith sweep of clutter-nav (paper appendix clutter-nav, "Experimental Setup"):
// evaluate every Configuration of a sweep file as a one-mode design and write the table and
// the Pareto frontier. tasks/clutter-nav/sweeps/monolith768.csv is the paper's 768-point grid
// (nav::MonolithGrid() order).
//
// Sweep file: CSV, header `R0,max_range,fov,n_samples,n_iters,horizon,period`, one
// configuration per line; '#' starts a comment line. A bad row is a lemca::Error
// "FILE:LINE: ..." (column count, a number, a parameter outside its domain).
//
// Out folder (resumable like a generation: a row is done when its result file exists and
// names the same configuration; a killed sweep keeps its finished rows):
//   rows/row_<i>.yaml   one evaluated row (published atomically)
//   sweep.h5            archive-shaped table (io::WriteArchive): design_id grid_<i>, J_mean =
//                       success rate, R_per_step, feasible at the target, extra columns
//                       success_rate inv_cpt90 cpt90 episodes and the 7 parameters
//   frontier.yaml       Pareto frontier over (R per step low, 1/cpt90 high) among rows with
//                       success >= 0.8, and the cheapest row reaching each target
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "tasks/clutter-nav/clutter_nav_info.h"

namespace lemca::nav {

struct SweepOptions {
  int episodes = 1000;  // per configuration
  uint64_t seed = 1;
  std::vector<double> targets = {30, 40, 50};  // 1/cpt90 targets of the frontier file
  // called after each row evaluated here (not for rows found done); for progress and tests.
  std::function<void(int index, double wall_s)> on_row;
};

struct SweepRow {
  int index = 0;
  Configuration config;
  double cost = 0;  // per step
  double success_rate = 0, cpt90 = 0, inv_cpt90 = 0;
  int episodes = 0;
  double wall_s = 0;
};

// Reads a sweep file; throws "FILE:LINE: message" at the first bad row.
std::vector<Configuration> ReadSweepFile(const std::filesystem::path& path);

// The sweep file text of a list of configurations (what monolith768.csv holds).
std::string SweepFileText(const std::vector<Configuration>& configs);

// rows/row_<index>.yaml under `out_dir`.
std::filesystem::path SweepRowFile(const std::filesystem::path& out_dir, int index);

// One line naming every parameter of a configuration (what a row's job fingerprints).
std::string ConfigurationText(const Configuration& config);

// Indices of the rows whose result file is missing or names another configuration or count.
std::vector<int> PendingRows(const std::vector<Configuration>& configs,
                             const std::filesystem::path& out_dir, const SweepOptions& options);

// Evaluates row `index` into its row file unless it is done; returns whether it ran. This is
// what one Slurm array task of `lemca sweep --executor slurm` does (`lemca sweep --row I`).
bool RunSweepRow(const std::vector<Configuration>& configs, int index,
                 const std::filesystem::path& out_dir, const SweepOptions& options);

// Writes sweep.h5 and frontier.yaml from the row files; throws naming the first row that is
// not evaluated. Returns all rows.
std::vector<SweepRow> WriteSweepTable(const std::vector<Configuration>& configs,
                                      const std::filesystem::path& out_dir,
                                      const SweepOptions& options);

// Evaluates every row not done yet, then writes sweep.h5 and frontier.yaml. Returns all rows.
std::vector<SweepRow> RunSweep(const std::filesystem::path& sweep_file,
                               const std::filesystem::path& out_dir, const SweepOptions& options);

// Indices (into rows) of the Pareto frontier among rows with success >= 0.8, by cost.
std::vector<int> ParetoFrontier(const std::vector<SweepRow>& rows);

}  // namespace lemca::nav
