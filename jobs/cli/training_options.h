// The options lemca synthesize and lemca oracle share (first seed, quiet, and the task's
// synthesizer's own settings: --budget, --seeds), and the JSON line both print when training
// ends.
#pragma once

#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/sim/synthesizer.h"

namespace lemca::cli {

// flags that set a key of the synthesizer's run.yaml block; the kind checks them.
struct SynthesizerFlags {
  std::string budget;         // "" = not given
  int seeds = -1;             // -1 = not given
  std::string monitor_input;  // "" = not given

  // the flags given, as the block `msc-ppo: {...}` of a run.yaml would say them.
  YAML::Node Block() const {
    YAML::Node block(YAML::NodeType::Map);
    if (!budget.empty()) block["budget"] = budget;
    if (seeds >= 0) block["seeds"] = seeds;
    if (!monitor_input.empty()) block["monitor_input"] = monitor_input;
    // plain scalars, as a file's unquoted values are (the kind reads numbers only from those).
    for (auto entry : block) entry.second.SetTag("?");
    return block;
  }
};

inline void AddTrainingOptions(CLI::App* sub, SynthesisOptions* options, SynthesizerFlags* flags) {
  sub->add_option("--budget", flags->budget,
                  "msc-ppo budget name: tasks/<task>/budgets/<name>.yaml (smoke, cpu, paper; "
                  "default cpu)");
  sub->add_option("--seeds", flags->seeds, "msc-ppo independent runs (0 = the budget's)")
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
