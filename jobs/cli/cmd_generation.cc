// lemca generation --run DIR --gen G [--config FILE] [--executor local|slurm] (SPEC §8, §12).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "engine/core/check.h"
#include "jobs/cli/command.h"
#include "jobs/generation.h"
#include "jobs/report/report.h"
#include "jobs/report/report_model.h"
#include "jobs/search/selection.h"
#include "jobs/stages/stage.h"

namespace lemca::cli {
namespace {

struct GenerationArgs {
  std::string run;
  int gen = -1;
  std::string config;
  std::string executor;
  bool no_report = false;
  bool quiet = false;
};

const Registrar kGeneration(
    "generation", "run generation G of a run, first any missing earlier one", [](CLI::App* sub) {
      auto args = std::make_shared<GenerationArgs>();
      sub->add_option("--run", args->run, "run folder, e.g. artifacts/default")
          ->required()
          ->transform(AbsoluteFolder);
      sub->add_option("--gen", args->gen, "generation to reach (default: the config's generations)")
          ->check(CLI::NonNegativeNumber);
      sub->add_option("--config", args->config,
                      "run config YAML; the first use of a run folder freezes it into run.yaml")
          ->check(CLI::ExistingFile);
      sub->add_option("--executor", args->executor, "where training runs (default: the config's)")
          ->check(CLI::IsMember({"local", "slurm"}));
      sub->add_flag("--no-report", args->no_report, "do not write the report at the end");
      sub->add_flag("--quiet", args->quiet, "no live progress on stderr");
      return [args]() {
        jobs::DriverOptions options;
        options.run_dir = args->run;
        options.generation = args->gen;
        if (!args->config.empty()) options.config_file = args->config;
        options.executor = args->executor;
        options.lemca_binary = std::filesystem::read_symlink("/proc/self/exe");
        options.progress = !args->quiet;
        const auto outcomes = jobs::RunGenerations(options);
        const auto& last = outcomes.back();
        const jobs::RunConfig config = jobs::LoadRunConfig(jobs::RunTree(args->run).run_yaml());
        std::cout << "generation " << last.generation << " of " << args->run << "\n"
                  << jobs::SummaryTable(last.designs, config.target);
        // the design the run returns: the archive argmin so far (as the report's).
        std::vector<jobs::DesignResult> all;
        for (const auto& outcome : outcomes) {
          all.insert(all.end(), outcome.designs.begin(), outcome.designs.end());
        }
        const jobs::DesignResult* best = jobs::ArchiveArgmin(all, config.target);
        if (best) {
          // J as selection sees it (clutter-nav: inv_cpt90), then the task's metrics by name.
          std::cout << "best: " << best->id << " (gen " << best->generation << ") J "
                    << jobs::ToCandidate(*best).J;
          for (const auto& [name, value] : best->metrics->task_metrics) {
            std::cout << " " << name << " " << value;
          }
          std::cout << " R/step " << best->metrics->R_per_step_mean
                    << (jobs::Feasible(jobs::ToCandidate(*best), config.target) ? " feasible"
                                                                                : " infeasible")
                    << "\n";
        }
        if (!args->no_report) {
          try {
            std::cout << "report: " << (jobs::WriteReport(args->run) / "index.html").string()
                      << "\n";
          } catch (const Error& e) {
            std::cerr << "lemca: warning: no report: " << e.what() << "\n";
          }
        }
        return 0;
      };
    });

}  // namespace
}  // namespace lemca::cli
