// Evaluation of any synthesized controller (SPEC §7, §12 `lemca evaluate`): fresh episodes
// of the task under the controller of a design folder, written as rollouts.h5 and metrics.h5
// (both published atomically), plus the J_oracle reference of a task (oracle.yaml).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/design/limits.h"
#include "engine/eval/episodes.h"
#include "engine/eval/sequential.h"
#include "engine/io/metrics.h"
#include "engine/sim/synthesizer.h"

namespace lemca::eval {

// The cap on evaluation episodes (a rollouts.h5 of ~20 MB per 1000 point-to-disk episodes),
// engine/design/limits.h's; Evaluate also caps episodes x horizon (CheckEvaluationSize).
inline constexpr int kMaxEpisodes = kMaxEvalEpisodes;

// Throws lemca::Error "evaluate: episodes must be in [1, kMaxEpisodes], got n".
void CheckEpisodes(int episodes);

struct EvaluationOptions {
  int episodes = 1000;
  uint64_t seed = 12345;
  std::string cost_structure;  // "" = the one the controller was synthesized with
  int keep_observations = 5;   // episodes whose observations rollouts.h5 keeps
  // stop once the task's feasibility at `target` is settled (sequential.h); episodes then run
  // in batches of stop->look and `episodes` is the most it runs. nullopt: every episode.
  std::optional<StopRule> stop;
  double target = 0.0;
  // BatchConfig::final_observation: each episode also records o_T, σ_T and s_T (the Minari
  // export); no stream and no result changes with it.
  bool final_observation = false;
};

// J_oracle of a task, from its oracle.yaml.
struct OracleReference {
  double J_mean = 0.0, J_std = 0.0;
  std::string budget, date, code_version;
  int episodes = 0;
};
// Reads `file` (strict), or nullopt when it does not exist.
std::optional<OracleReference> LoadOracleReference(const std::filesystem::path& file);

// The episodes of an evaluation, as recorded: per-episode totals, the records (observations
// of the first options.keep_observations episodes) and the widths and names of the batch.
struct RecordedEvaluation {
  EpisodeStats stats;
  std::vector<io::EpisodeRecord> episodes;         // (options.episodes) by episode index
  io::RolloutsInfo info;                           // task, design_id are left empty
  std::vector<double> mode_costs;                  // (num_modes) per-step cost of each mode
  std::vector<int> mode_obs_widths;                // (num_modes) each mode's part of the obs row
  std::optional<io::SequentialRecord> sequential;  // the early stop's decision, when stopping
};

// Runs `controller` on options.episodes fresh episodes in batches of 1024 (of
// options.stop->look when stopping early, up to options.episodes); batch b's environments
// draw from StreamKey(seed, b). Writes nothing. Throws lemca::Error for an
// unknown cost structure, a bad episode count or a NaN in an episode.
RecordedEvaluation RecordEvaluation(const TaskHandle& task, LoadedController* controller,
                                    const EvaluationOptions& options);

// RecordEvaluation of `controller` (loaded from `dir`), summarized: writes dir/rollouts.h5 and
// dir/metrics.h5 (/sequential records an early stop's decision) and returns what metrics.h5
// holds. Throws as RecordEvaluation.
io::MetricsSummary Evaluate(const TaskHandle& task, LoadedController* controller,
                            const std::filesystem::path& dir, const EvaluationOptions& options,
                            const std::optional<OracleReference>& oracle);

}  // namespace lemca::eval
