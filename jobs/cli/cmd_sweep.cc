// lemca sweep SWEEP_FILE --out DIR [--episodes N] [--seed S] [--target T ...]: evaluates
// every clutter-nav monolith configuration of a sweep file (tasks/clutter-nav/sweeps/
// monolith768.csv is the paper's grid) into DIR: rows/row_<i>.yaml, sweep.h5 (archive-shaped)
// and frontier.yaml. Rerunning resumes: finished rows are kept. Local only (no Slurm arrays).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "jobs/cli/command.h"
#include "tasks/clutter-nav/clutter_nav_sweep.h"

namespace lemca::cli {
namespace {

struct SweepArgs {
  std::string file;
  std::string out;
  int episodes = 1000;
  uint64_t seed = 1;
  std::vector<double> targets = {30, 40, 50};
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
      return [a]() {
        nav::SweepOptions options;
        options.episodes = a->episodes;
        options.seed = a->seed;
        options.targets = a->targets;
        options.on_row = [](int index, double wall_s) {
          std::cerr << "sweep: row " << index << " done in " << wall_s << " s\n";
        };
        const auto rows = nav::RunSweep(a->file, AbsoluteFolder(a->out), options);
        std::cout << a->out << ": " << rows.size() << " rows, frontier.yaml, sweep.h5\n";
        return 0;
      };
    });

}  // namespace
}  // namespace lemca::cli
