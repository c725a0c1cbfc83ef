// lemca ablation --config RUN.yaml [--seeds 3 --gen G --variants a,b --out DIR]: the five
// search variants x run seeds (jobs/ablation.h), then the comparison page of the runs.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "jobs/ablation.h"
#include "jobs/cli/command.h"
#include "jobs/report/compare.h"

namespace lemca::cli {
namespace {

struct AblationArgs {
  std::string config;
  int seeds = 3;
  int gen = -1;
  std::vector<std::string> variants;
  std::string out;
  std::string executor;
  bool quiet = false;
};

const Registrar kAblation(
    "ablation", "run the search variants x seeds on one task and target, then compare them",
    [](CLI::App* sub) {
      auto a = std::make_shared<AblationArgs>();
      sub->add_option("--config", a->config, "base run config (task, target, budget, designer)")
          ->required()
          ->check(CLI::ExistingFile);
      sub->add_option("--seeds", a->seeds, "run seeds per variant (default 3)")
          ->check(CLI::PositiveNumber);
      sub->add_option("--gen", a->gen, "generation to reach (default: the config's generations)")
          ->check(CLI::NonNegativeNumber);
      sub->add_option("--variants", a->variants, "variants to run (default: all five)")
          ->delimiter(',');
      sub->add_option("--out", a->out, "experiment folder (default artifacts/ablation)")
          ->transform(AbsoluteFolder);
      sub->add_option("--executor", a->executor, "where training runs (default: the config's)")
          ->check(CLI::IsMember({"local", "slurm"}));
      sub->add_flag("--quiet", a->quiet, "no live progress on stderr");
      return [a]() {
        jobs::AblationOptions o;
        o.out = a->out.empty() ? std::filesystem::absolute("artifacts/ablation")
                               : std::filesystem::path(a->out);
        o.config_file = a->config;
        o.seeds = a->seeds;
        o.generation = a->gen;
        o.variants = a->variants;
        o.executor = a->executor;
        o.lemca_binary = std::filesystem::read_symlink("/proc/self/exe");
        o.progress = !a->quiet;
        const auto runs = jobs::RunAblation(o);
        std::cout << "report: "
                  << (jobs::WriteComparison(runs, o.out / "report") / "index.html").string()
                  << "\n";
        return 0;
      };
    });

}  // namespace
}  // namespace lemca::cli
