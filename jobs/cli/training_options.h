// The options lemca synthesize and lemca oracle share (budget, seeds, first seed, quiet),
// and the JSON line both print when training ends.
#pragma once

#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/sim/synthesizer.h"

namespace lemca::cli {

inline void AddTrainingOptions(CLI::App* sub, SynthesisOptions* options) {
  sub->add_option("--budget", options->budget,
                  "budget name: tasks/<task>/budgets/<name>.yaml (smoke, cpu, paper)")
      ->capture_default_str();
  sub->add_option("--seeds", options->seeds, "independent runs (0 = the budget's)")
      ->check(CLI::Range(0, 100));
  sub->add_option("--seed", options->seed, "first seed; runs use S, S+1, ...")
      ->capture_default_str();
  sub->add_flag("--quiet", options->quiet, "no progress line on stderr");
}

// {"out": DIR, "wall_s": ...} on stdout.
inline int PrintTrainingResult(const std::string& out, const SynthesisResult& r) {
  nlohmann::ordered_json j;
  j["out"] = out;
  j["wall_s"] = r.wall_s;
  std::cout << j.dump() << "\n";
  return 0;
}

}  // namespace lemca::cli
