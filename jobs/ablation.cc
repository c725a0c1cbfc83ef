#include "jobs/ablation.h"

#include <algorithm>

#include "engine/core/check.h"
#include "engine/core/spellcheck.h"
#include "jobs/generation.h"
#include "jobs/run_config.h"
#include "jobs/scheduler/file_system.h"

namespace lemca::jobs {

std::string AblationRunName(const std::string& variant, uint64_t seed) {
  return variant + "_s" + std::to_string(seed);
}

std::vector<fs::path> RunAblation(const AblationOptions& o) {
  LEMCA_CHECK(o.seeds >= 1, "lemca ablation: --seeds must be >= 1");
  const RunConfig base = LoadRunConfig(o.config_file);  // a bad config: no folder made
  std::vector<std::string> variants = o.variants.empty() ? kVariants : o.variants;
  for (const std::string& v : variants) {
    if (std::find(kVariants.begin(), kVariants.end(), v) == kVariants.end()) {
      throw Error("lemca ablation: " + UnknownName("variant", v, kVariants));
    }
  }
  RealFileSystem fs;
  fs.MakeDirs(o.out / "configs");
  std::vector<fs::path> runs;
  for (int k = 0; k < o.seeds; ++k) {
    for (const std::string& variant : variants) {
      RunConfig config = base;
      config.variant = variant;
      config.seed = base.seed + static_cast<uint64_t>(k);
      const std::string name = AblationRunName(variant, config.seed);
      const fs::path file = o.out / "configs" / (name + ".yaml");
      fs.Write(file, "# lemca ablation: " + base.source + " with variant " + variant +
                         " and seed " + std::to_string(config.seed) + "\n" + SaveRunConfig(config));
      DriverOptions d;
      d.run_dir = o.out / name;
      d.generation = o.generation;
      d.config_file = file;
      d.executor = o.executor;
      d.lemca_binary = o.lemca_binary;
      d.progress = o.progress;
      try {
        RunGenerations(d);
      } catch (const Error& e) {
        throw Error("lemca ablation: run " + d.run_dir.string() + " did not finish:\n" + e.what());
      }
      runs.push_back(d.run_dir);
    }
  }
  return runs;
}

}  // namespace lemca::jobs
