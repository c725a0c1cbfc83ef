// `lemca sweep` on an executor: the rows of a clutter-nav sweep file as jobs. Local, the rows
// run one after the other in this process (each spreads its episodes over TBB threads); on
// Slurm, the rows not done yet go out as one `sbatch --array` (stage "sweep", one task per
// row, `lemca sweep FILE --out DIR --row I` with LEMCA_THREADS = cpus_per_task) through the
// scheduler's SlurmExecutor, the way `lemca generation` sends its trainings, and the driver
// writes sweep.h5 and frontier.yaml once every row is back.
//
// A row's job: record DIR/.lemca/row_<i>.json, output rows/row_<i>.yaml, fingerprinted by the
// row's configuration, the episode count and the seed (paths relative to DIR, so a copied
// sweep folder stays done). Whether a row is done is the row file's own rule
// (tasks/clutter-nav/clutter_nav_sweep.h): a rerun, local or on Slurm, evaluates only the rows
// that are missing, and a failed task leaves the other rows kept.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "jobs/run_config.h"
#include "jobs/scheduler/job.h"
#include "tasks/clutter-nav/clutter_nav_sweep.h"

namespace lemca::jobs {

struct SweepRunOptions {
  nav::SweepOptions sweep;
  std::string executor = "local";  // local | slurm
  SlurmParams slurm;               // for slurm
  fs::path lemca_binary;           // what the array tasks run
  bool progress = true;
};

// The job of row `index` (the same spec in the driver and in the array task).
JobSpec SweepRowSpec(const fs::path& out_dir, int index, const nav::Configuration& config,
                     const nav::SweepOptions& options);

// Evaluates every row not done (locally or as one Slurm array), then writes the table, under
// the output folder's driver lock (.lemca/driver.lock: a second sweep on it is refused).
// Throws naming every row that did not finish (its Slurm task and log); finished rows stay.
std::vector<nav::SweepRow> RunSweepJobs(const fs::path& sweep_file, const fs::path& out_dir,
                                        const SweepRunOptions& options);

// One array task: row `index` as its job (record written after the row file).
void RunSweepRowJob(const fs::path& sweep_file, const fs::path& out_dir, int index,
                    const nav::SweepOptions& options);

}  // namespace lemca::jobs
