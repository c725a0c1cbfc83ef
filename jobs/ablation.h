// The search-variant ablation as one experiment (`lemca ablation`, the paper's appendix
// "Alternative LLM-in-the-loop mechanisms"): the five variants x run seeds on one task and
// target, each a normal run folder <out>/<variant>_s<seed>/ started from the base config with
// its variant and seed replaced (configs/<variant>_s<seed>.yaml beside them), then the
// comparison page (<out>/report/) with the ablation curves. With the offline designer it is
// our no-LLM ablation; with an endpoint (designer auto or llm), the paper's. Resumable: each
// run resumes like `lemca generation`.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace lemca::jobs {

struct AblationOptions {
  std::filesystem::path out;
  std::filesystem::path config_file;  // the base run config
  int seeds = 3;                      // run seeds: base seed, base seed + 1, ...
  int generation = -1;                // -1: the config's `generations`
  std::vector<std::string> variants;  // [] = all five
  std::string executor;               // "" = the config's
  std::filesystem::path lemca_binary;
  bool progress = true;
};

// Runs (or resumes) every run, seeds outermost so a stopped experiment has every variant for
// its first seeds; returns the run folders in order. Throws lemca::Error naming the run
// that did not finish.
std::vector<std::filesystem::path> RunAblation(const AblationOptions& options);

// "ga+log_s1"
std::string AblationRunName(const std::string& variant, uint64_t seed);

}  // namespace lemca::jobs
