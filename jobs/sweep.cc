#include "jobs/sweep.h"

#include <fmt/format.h>

#include "engine/core/check.h"
#include "engine/core/text.h"
#include "jobs/scheduler/executor.h"
#include "jobs/scheduler/file_lock.h"
#include "jobs/scheduler/progress.h"

namespace lemca::jobs {

JobSpec SweepRowSpec(const fs::path& out_dir, int index, const nav::Configuration& config,
                     const nav::SweepOptions& options) {
  JobSpec spec;
  spec.stage = "sweep";
  spec.generation = -1;
  spec.design = fmt::format("grid_{}", index);
  spec.record = out_dir / ".lemca" / fmt::format("row_{}.json", index);
  spec.outputs = {nav::SweepRowFile(out_dir, index)};
  spec.config = {{"row", nav::ConfigurationText(config)},
                 {"episodes", std::to_string(options.episodes)},
                 {"seed", std::to_string(options.seed)}};
  spec.roots = {{"sweep", out_dir}};
  return spec;
}

void RunSweepRowJob(const fs::path& sweep_file, const fs::path& out_dir, int index,
                    const nav::SweepOptions& options) {
  const std::vector<nav::Configuration> configs = nav::ReadSweepFile(sweep_file);
  if (index < 0 || index >= static_cast<int>(configs.size())) {
    throw Error(fmt::format("{}: no row {} (the file has rows 0..{})", sweep_file.string(), index,
                            static_cast<int>(configs.size()) - 1));
  }
  RealFileSystem fs;
  RunJob(
      &fs, SweepRowSpec(out_dir, index, configs[index], options),
      [&]() -> BodyResult {
        nav::RunSweepRow(configs, index, out_dir, options);
        return {};
      },
      /*force=*/false);
}

std::vector<nav::SweepRow> RunSweepJobs(const fs::path& sweep_file, const fs::path& out_dir,
                                        const SweepRunOptions& options) {
  // one driver per output folder, as for a run: a second one would compute every row again.
  fs::create_directories(out_dir / ".lemca");
  const FileLock lock(out_dir / ".lemca" / "driver.lock", "sweep " + out_dir.string(),
                      /*wait_s=*/1.0);
  if (options.executor == "local") return nav::RunSweep(sweep_file, out_dir, options.sweep);
  LEMCA_CHECK(options.executor == "slurm",
              "unknown executor '" + options.executor + "' (local or slurm)");
  if (options.sweep.episodes < 1) throw Error("sweep: episodes must be >= 1");
  const std::vector<nav::Configuration> configs = nav::ReadSweepFile(sweep_file);
  const std::vector<int> pending = nav::PendingRows(configs, out_dir, options.sweep);
  Progress progress(options.progress);
  if (!pending.empty()) {
    // one array task per row that is not done: `lemca sweep FILE --out DIR --row I`.
    std::vector<Job> jobs;
    for (int i : pending) {
      Job job;
      job.spec = SweepRowSpec(out_dir, i, configs[i], options.sweep);
      job.command = {options.lemca_binary.string(),
                     "sweep",
                     fs::absolute(sweep_file).string(),
                     "--out",
                     out_dir.string(),
                     "--episodes",
                     std::to_string(options.sweep.episodes),
                     "--seed",
                     std::to_string(options.sweep.seed),
                     "--row",
                     std::to_string(i)};
      job.heavy = true;
      jobs.push_back(std::move(job));
    }
    progress.Note(fmt::format("sweep {}: {} of {} rows to evaluate on slurm", out_dir.string(),
                              pending.size(), configs.size()));
    RealFileSystem fs;
    SlurmExecutor executor(&fs, options.slurm, out_dir / "logs" / "slurm", &progress);
    const std::vector<std::string> errors = executor.Run(std::move(jobs));
    if (!errors.empty()) {
      throw Error(
          fmt::format("sweep {}: {} rows did not finish (the others are kept; rerun to "
                      "resume):\n  {}",
                      out_dir.string(), errors.size(), text::Join(errors, "\n  ")));
    }
  }
  return nav::WriteSweepTable(configs, out_dir, options.sweep);
}

}  // namespace lemca::jobs
