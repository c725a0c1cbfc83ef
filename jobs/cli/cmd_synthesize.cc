// lemca synthesize FILE --out DIR: MSC-PPO on one design (SPEC §12); prints
// {"out": DIR, "wall_s": ...}.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "engine/rl/synthesize.h"
#include "jobs/cli/command.h"

namespace lemca::cli {
namespace {

struct SynthesizeArgs {
  std::string file, out;
  rl::SynthesisOptions options;
};

const Registrar kSynthesize(
    "synthesize", "train the mode-switching controller of a design (MSC-PPO)", [](CLI::App* sub) {
      auto a = std::make_shared<SynthesizeArgs>();
      sub->add_option("FILE", a->file, "design file (.yaml)")->required();
      sub->add_option("--out", a->out, "output folder (design.yaml, checkpoint.h5, train.h5)")
          ->required();
      sub->add_option("--budget", a->options.budget,
                      "budget name: tasks/<task>/budgets/<name>.yaml (smoke, cpu, paper)")
          ->capture_default_str();
      sub->add_option("--seeds", a->options.seeds, "independent runs (0 = the budget's)")
          ->check(CLI::Range(0, 100));
      sub->add_option("--seed", a->options.seed, "first seed; runs use S, S+1, ...")
          ->capture_default_str();
      sub->add_option("--cost-structure", a->options.cost_structure,
                      "cost structure recorded with the result (default: the task's first)");
      sub->add_flag("--quiet", a->options.quiet, "no progress line on stderr");
      return [a]() {
        const rl::SynthesisResult r = rl::Synthesize(a->file, a->options, a->out);
        nlohmann::ordered_json j;
        j["out"] = a->out;
        j["wall_s"] = r.wall_s;
        std::cout << j.dump() << "\n";
        return 0;
      };
    });

}  // namespace
}  // namespace lemca::cli
