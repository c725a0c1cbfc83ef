// The run config (YAML, strict): what a run searches for and how. The first use of a run
// folder freezes it into artifacts/<run>/run.yaml; a later, different config is refused with
// the keys that differ. Executor settings are not frozen: they change where work runs, not
// what it computes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/eval/sequential.h"
#include "engine/sim/synthesizer.h"
#include "jobs/scheduler/slurm_params.h"
#include "tasks/task_registry.h"

namespace lemca::jobs {

// The paper's designer-loop hyperparameters (Algorithm 3, its table).
struct GaParams {
  int population = 20;         // N
  int offspring = 3;           // N_new per generation
  int tournament = 5;          // T
  int inspirations = 3;        // K
  double explore = 0.2;        // rho: probability of the explore objective
  int validation_retries = 1;  // max_retries of the LLM designer
};

struct ExecutorParams {
  std::string kind = "local";  // local | slurm
  int max_parallel = 0;        // local: concurrent children; 0 = nproc
  SlurmParams slurm;
};

struct RunConfig {
  std::string task{kDefaultTask};  // tasks/task_registry.h
  std::string cost_structure;      // resolved: the task's default when omitted
  double target = 0.0;             // epsilon: J_target
  std::string designer = "auto";   // auto | offline | llm
  std::string variant =
      "ga+log";  // ga+log | ga | refine-best+log | refine-latest+log | single-chat
  // the settings of the task's synthesizer: its block `<kind>: {...}` (msc-ppo: budget,
  // seeds, monitor_input; mppi: none), parsed by the kind; null: the kind's defaults.
  std::shared_ptr<const SynthesizerOptions> synthesizer;
  int generations = 3;  // default --gen
  uint64_t seed = 1;    // selection, proposals and synthesis derive from it
  GaParams ga;
  int eval_episodes = 1000;
  uint64_t eval_seed = 12345;
  // evaluation.stop_early: decide feasibility at `target` with a confidence bound every
  // `look` episodes (engine/eval/sequential.h); nullopt = every design runs eval_episodes.
  std::optional<eval::StopRule> stop_early;
  std::vector<std::string> seeds;  // seed designs, relative to the task folder; [] = seeds/*.yaml
  ExecutorParams executor;
  std::string source;  // the file it came from (not part of the config)

  bool uses_log() const { return variant != "ga" && variant != "single-chat"; }
};

extern const std::vector<std::string> kVariants;
extern const std::vector<std::string> kDesigners;

// Parses and checks a run config (unknown keys, domains, task, cost structure, budget file);
// throws lemca::Error "file:line:col: message".
RunConfig ParseRunConfig(std::string_view text, const std::string& path);
RunConfig LoadRunConfig(const std::filesystem::path& path);

// Canonical YAML with every key (what run.yaml holds).
std::string SaveRunConfig(const RunConfig& config);

// evaluation.stop_early as flow YAML ("{confidence: 0.95, look: 100}"), or "off".
std::string StopEarlyText(const RunConfig& config);

// Every setting as "dotted.key" -> canonical value text, in file order.
std::vector<std::pair<std::string, std::string>> FlattenRunConfig(const RunConfig& config,
                                                                  bool with_executor = true);

// The frozen settings that differ: "target: 300 (frozen) != 200 (given)"; executor ignored.
std::vector<std::string> DiffRunConfigs(const RunConfig& frozen, const RunConfig& given);

// The seed design files of a run, absolute, in order.
std::vector<std::filesystem::path> SeedFiles(const RunConfig& config);

// The run's options of its task's synthesizer: config.synthesizer, or the kind's defaults for
// the task when it is null.
std::shared_ptr<const SynthesizerOptions> SynthesizerOptionsOf(const RunConfig& config);

// One setting of the synthesizer's block by key ("budget"), nullopt when the kind has none.
std::optional<std::string> SynthesizerSetting(const RunConfig& config, const std::string& key);

// Sets one setting of the synthesizer's block (`lemca bo --budget`), checked by the kind as
// if the block said it; `origin` names where the value came from in an error.
void SetSynthesizerSetting(RunConfig* config, const std::string& key, const std::string& value,
                           const std::string& origin);

}  // namespace lemca::jobs
