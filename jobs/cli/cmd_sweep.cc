// lemca sweep SWEEP_FILE --out DIR [--episodes N] [--seed S] [--target T ...]
//   [--executor local|slurm] [--config RUN_CONFIG] [--row I]: evaluates every clutter-nav
// monolith configuration of a sweep file (tasks/clutter-nav/sweeps/monolith768.csv is the
// paper's grid) into DIR: rows/row_<i>.yaml, sweep.h5 (archive-shaped) and frontier.yaml.
// Rerunning resumes: finished rows are kept. On Slurm the rows not done go out as one job
// array (jobs/sweep.h), with the executor.slurm settings of --config; --row I is one task.
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

#include "engine/core/check.h"
#include "jobs/cli/command.h"
#include "jobs/run_config.h"
#include "jobs/sweep.h"

namespace lemca::cli {
namespace {

struct SweepArgs {
  std::string file;
  std::string out;
  int episodes = 1000;
  uint64_t seed = 1;
  std::vector<double> targets = {30, 40, 50};
  std::string executor = "local";
  std::string config;
  int row = -1;
  bool quiet = false;
};

const Registrar kSweep(
    "sweep", "evaluate a grid of clutter-nav monolith configurations (resumable)",
    [](CLI::App* sub) {
      auto a = std::make_shared<SweepArgs>();
      sub->add_option("SWEEP_FILE", a->file,
                      "sweep CSV (R0,max_range,fov,n_samples,n_iters,"
                      "horizon,period)")
          ->required();
      sub->add_option("--out", a->out, "output folder")->required();
      sub->add_option("--episodes", a->episodes, "episodes per configuration (default 1000)");
      sub->add_option("--seed", a->seed, "seed of the worlds and planners (default 1)");
      sub->add_option("--target", a->targets, "1/cpt90 targets of frontier.yaml (30 40 50)");
      sub->add_option("--executor", a->executor, "where rows run: local (default) or slurm")
          ->check(CLI::IsMember({"local", "slurm"}));
      sub->add_option("--config", a->config,
                      "run config whose executor.slurm settings the array uses "
                      "(e.g. tasks/clutter-nav/runs/default.yaml)");
      sub->add_option("--row", a->row, "evaluate only row I (what one slurm array task runs)");
      sub->add_flag("--quiet", a->quiet, "no progress lines");
      return [a]() {
        const std::string out = AbsoluteFolder(a->out);
        jobs::SweepRunOptions options;
        options.sweep.episodes = a->episodes;
        options.sweep.seed = a->seed;
        options.sweep.targets = a->targets;
        if (!a->quiet) {
          options.sweep.on_row = [](int index, double wall_s) {
            std::cerr << "sweep: row " << index << " done in " << wall_s << " s\n";
          };
        }
        if (a->row >= 0) {
          jobs::RunSweepRowJob(a->file, out, a->row, options.sweep);
          return 0;
        }
        options.executor = a->executor;
        if (!a->config.empty()) options.slurm = jobs::LoadRunConfig(a->config).executor.slurm;
        options.lemca_binary = std::filesystem::read_symlink("/proc/self/exe");
        options.progress = !a->quiet;
        const auto rows = jobs::RunSweepJobs(a->file, out, options);
        std::cout << a->out << ": " << rows.size() << " rows, frontier.yaml, sweep.h5\n";
        return 0;
      };
    });

}  // namespace
}  // namespace lemca::cli
