// lemca evaluate DIR: runs the synthesized controller of DIR on fresh episodes, writes
// rollouts.h5 and metrics.h5 there (SPEC §7, §12) and prints the summary as JSON.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "jobs/cli/command.h"
#include "jobs/synthesis.h"

namespace lemca::cli {
namespace {

struct EvaluateArgs {
  std::string dir;
  eval::EvaluationOptions options;
};

const Registrar kEvaluate(
    "evaluate", "evaluate a synthesized controller (rollouts.h5, metrics.h5)", [](CLI::App* sub) {
      auto a = std::make_shared<EvaluateArgs>();
      sub->add_option("DIR", a->dir, "folder written by lemca synthesize or lemca oracle")
          ->required();
      sub->add_option("--episodes", a->options.episodes, "evaluation episodes")
          ->capture_default_str()
          ->check(CLI::Range(1, eval::kMaxEpisodes));
      sub->add_option("--seed", a->options.seed, "seed of the evaluation episodes")
          ->capture_default_str();
      sub->add_option("--cost-structure", a->options.cost_structure,
                      "cost structure to price the modes with (default: the synthesis one)");
      return [a]() {
        const io::MetricsSummary r = jobs::EvaluateDesign(a->dir, a->options);
        nlohmann::ordered_json j;
        j["J_mean"] = r.J_mean;
        j["J_std"] = r.J_std;
        if (r.J_oracle_ratio) j["J_oracle_ratio"] = *r.J_oracle_ratio;
        j["R_per_step"] = r.R_per_step_mean;
        j["R_per_episode"] = r.R_per_episode_mean;
        nlohmann::ordered_json occ = nlohmann::ordered_json::object();
        for (size_t m = 0; m < r.mode_names.size(); ++m) occ[r.mode_names[m]] = r.mode_occupancy[m];
        j["mode_occupancy"] = occ;
        j["episodes"] = r.episodes;
        for (const auto& [name, value] : r.task_metrics) j[name] = value;
        std::cout << j.dump() << "\n";
        return 0;
      };
    });

}  // namespace
}  // namespace lemca::cli
