// lemca export DIR --minari OUT: the evaluation of design folder DIR as a Minari dataset
// OUT/<dataset_id>/data (jobs/minari_export.h); prints {"dataset_id", "path", "episodes",
// "total_steps"} as JSON.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "engine/eval/evaluate.h"
#include "jobs/cli/command.h"
#include "jobs/minari_export.h"

namespace lemca::cli {
namespace {

struct ExportArgs {
  std::string dir, minari;
  jobs::MinariExportOptions options;
};

const Registrar kExport(
    "export", "write a design's evaluation as a Minari dataset", [](CLI::App* sub) {
      auto a = std::make_shared<ExportArgs>();
      sub->add_option("DIR", a->dir, "design folder evaluated by lemca evaluate (rollouts.h5)")
          ->required();
      sub->add_option("--minari", a->minari,
                      "datasets root: writes OUT/<dataset_id>/data (MINARI_DATASETS_PATH=OUT)")
          ->required();
      sub->add_option("--episodes", a->options.episodes,
                      "the first N episodes of the evaluation (default: all)")
          ->check(CLI::Range(1, eval::kMaxEpisodes));
      sub->add_option("--dataset-id", a->options.dataset_id,
                      "(namespace/)name-v<version> (default: lemca/<task>/<design>-v0)");
      return [a]() {
        const jobs::MinariExportResult r = jobs::ExportMinari(a->dir, a->minari, a->options);
        nlohmann::ordered_json j;
        j["dataset_id"] = r.dataset_id;
        j["path"] = r.data_dir.string();
        j["episodes"] = r.episodes;
        j["total_steps"] = r.total_steps;
        std::cout << j.dump() << "\n";
        return 0;
      };
    });

}  // namespace
}  // namespace lemca::cli
