// lemca oracle TASK --out DIR: the task's full-state reference controller, trained like a
// design (SPEC §12); prints {"out": DIR, "wall_s": ...}. Evaluate it with lemca evaluate DIR.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "engine/rl/synthesize.h"
#include "jobs/cli/command.h"

namespace lemca::cli {
namespace {

struct OracleArgs {
  std::string task, out;
  rl::SynthesisOptions options;
};

const Registrar kOracle(
    "oracle", "train the task's full-state reference controller (J_oracle)", [](CLI::App* sub) {
      auto a = std::make_shared<OracleArgs>();
      sub->add_option("TASK", a->task, "task, e.g. point-to-disk")->required();
      sub->add_option("--out", a->out, "output folder")->required();
      sub->add_option("--budget", a->options.budget, "budget name (smoke, cpu, paper)")
          ->capture_default_str();
      sub->add_option("--seeds", a->options.seeds, "independent runs (0 = the budget's)")
          ->check(CLI::Range(0, 100));
      sub->add_option("--seed", a->options.seed, "first seed")->capture_default_str();
      sub->add_flag("--quiet", a->options.quiet, "no progress line on stderr");
      return [a]() {
        const rl::SynthesisResult r = rl::Oracle(a->task, a->out, a->options);
        nlohmann::ordered_json j;
        j["out"] = a->out;
        j["wall_s"] = r.wall_s;
        std::cout << j.dump() << "\n";
        return 0;
      };
    });

}  // namespace
}  // namespace lemca::cli
