// `lemca export --minari`: a design's evaluation as a Minari dataset, in the layout of
// Minari's HDF5 storage (minari.load_dataset(id) with MINARI_DATASETS_PATH=OUT reads it):
//   OUT/<dataset_id>/data/metadata.json   total_episodes, total_steps, the observation and
//                                         action spaces, env_spec, dataset_id, minari_version
//   OUT/<dataset_id>/data/main_data.hdf5  /episode_<k>, k in [0, N): observations (T+1, W),
//                                         actions (T, A), rewards, terminations, truncations
//                                         (T), infos/{mode, cost, privileged} (T+1), attrs
//                                         id, seed, total_steps
// The episodes are the evaluation's own: its rollouts.h5 names the seed, the episode count and
// the cost structure; the evaluation is run again, whole, with final observations kept
// (BatchConfig::final_observation, which changes no result), and each exported episode must
// give the steps and return rollouts.h5 recorded, or nothing is written.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace lemca::jobs {

struct MinariExportOptions {
  int episodes = 0;        // the first N episodes of the evaluation; 0 = all of them
  std::string dataset_id;  // "" = lemca/<task>/<design>-v0
};

struct MinariExportResult {
  std::string dataset_id;
  std::filesystem::path data_dir;  // OUT/<dataset_id>/data
  int episodes = 0;
  int64_t total_steps = 0;
};

// "lemca/<task>/<design>-v0", characters outside [-_A-Za-z0-9] of the names made '_'.
std::string DefaultDatasetId(const std::string& task, const std::string& design_id);

// Throws lemca::Error unless `id` is "(namespace/)name-v<version>" as Minari parses it.
void CheckDatasetId(const std::string& id);

// Exports the evaluation in design_dir (design.yaml, the controller, rollouts.h5) under out.
// Refuses, before any episode runs: a folder without rollouts.h5, an episode count outside
// [1, the evaluation's], a malformed dataset id and an existing OUT/<dataset_id>. The
// dataset is built beside its place and renamed there, so a failure leaves nothing behind.
MinariExportResult ExportMinari(const std::filesystem::path& design_dir,
                                const std::filesystem::path& out,
                                const MinariExportOptions& options);

}  // namespace lemca::jobs
