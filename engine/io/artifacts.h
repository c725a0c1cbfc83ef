// The typed HDF5 artifacts of a design directory and of a run: metrics.h5 (the record in
// metrics.h), rollouts.h5, train.h5, archive.h5 and (in checkpoint.h) checkpoint.h5. Plain
// structs filled by MSC-PPO and the jobs; every file is published atomically and stamped with its
// format (h5.h). The full layout is in artifacts/README.md. Attribute names follow SPEC §7
// verbatim, which is why some members are not lower_case.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/io/checkpoint.h"
#include "engine/io/feedback.h"
#include "engine/io/h5.h"
#include "engine/io/metrics.h"

namespace lemca::io {

inline const h5::Format kMetricsFormat{"lemca-metrics", 1};
inline const h5::Format kRolloutsFormat{"lemca-rollouts", 1};
inline const h5::Format kTrainFormat{"lemca-train", 1};
inline const h5::Format kArchiveFormat{"lemca-archive", 1};

// ---- rollouts.h5: evaluation episodes, Minari-shaped -------------------------------------

struct RolloutsInfo {
  std::string task;
  std::string design_id;
  std::string cost_structure;
  std::vector<std::string> mode_names;
  int64_t action_dim = 0;      // A
  int64_t privileged_dim = 0;  // P
  int64_t obs_width = 0;       // O: the design's zero-padded observation width
  // (V) the task's predicate variables (the columns of EpisodeRecord::variables); may be empty
  std::vector<std::string> variable_names;
  // the controller chose the next modes (learned monitors), not δ
  bool learned_switching = false;
};

// One episode of T steps; row t is the step taken from observation t. Flat row-major buffers.
struct EpisodeRecord {
  int64_t index = 0;                // episode id; the group is /episode_<index>
  int64_t seed = 0;                 // the seed its stream was derived from
  std::vector<float> actions;       // (T, A)
  std::vector<float> rewards;       // (T)
  std::vector<int32_t> modes;       // (T) mode index after the step's transition
  std::vector<float> costs;         // (T) per-step resource cost of the visited mode
  std::vector<float> privileged;    // (T, P)
  std::vector<float> observations;  // (T, O), empty when not kept
  // (T, V) the predicate variables of the state step t starts from; empty when not recorded
  // (files written before they were).
  std::vector<float> variables;
  // (T) δ(σ_t, s_{t+1}): the mode the design's transitions choose on step t, -1 on the
  // episode's last step (no transition); empty when not recorded.
  std::vector<int32_t> delta_modes;
  bool terminated = false;    // ended by the task (not by the horizon)
  bool truncated = false;     // ended by the horizon
  double episode_return = 0;  // sum of rewards
  double total_cost = 0;      // sum of costs
  // the key of the episode's reset stream (BatchEnv::reset_key): its s_0 is the task's Reset
  // on Rng(reset_key); 0 when not recorded.
  uint64_t reset_key = 0;
  // the state the last step reached, recorded when the evaluation kept final observations
  // (BatchConfig::final_observation; the Minari export, not rollouts.h5): o_T (O, with the
  // observations kept, else empty), σ_T (-1 when not recorded) and s_T (P, else empty).
  std::vector<float> final_observation;
  int32_t final_mode = -1;
  std::vector<float> final_privileged;

  int64_t steps() const { return static_cast<int64_t>(rewards.size()); }
};

// Writes episodes as /episode_<index> groups (indices must be unique). Buffers are checked
// against T = rewards.size() and the widths in `info`. The file is sized first: more than
// kMaxRolloutBytes (engine/design/limits.h) is an Error, more than the free space of its
// filesystem an EnvironmentError (ENOSPC), both before anything is written.
void WriteRollouts(const std::filesystem::path& path, const RolloutsInfo& info,
                   const std::vector<EpisodeRecord>& episodes);

class RolloutsReader {
 public:
  explicit RolloutsReader(const std::filesystem::path& path);
  const RolloutsInfo& info() const { return info_; }
  int64_t count() const { return static_cast<int64_t>(indices_.size()); }
  const std::vector<int64_t>& indices() const { return indices_; }  // ascending
  // reads the episode with the given index (not position); a missing one is an error.
  EpisodeRecord Read(int64_t index) const;

 private:
  h5::File file_;
  RolloutsInfo info_;
  std::vector<int64_t> indices_;
};

// ---- train.h5: one row per training iteration -------------------------------------------

struct TrainRow {
  int64_t seed = 0;
  int64_t stage = 1;  // MSC-PPO stage 1, 2 or 3
  int64_t iter = 0;
  int64_t env_steps = 0;
  double wall_s = 0;  // second since training began
  // cpu seconds of the training process since training began (user + system, every thread)
  double cpu_s = kNaN;
  double J_eval = kNaN;  // NaN when this iteration was not evaluated
  double R_per_step = kNaN;
  double policy_loss = kNaN;
  double value_loss = kNaN;
  double monitor_loss = kNaN;
  double entropy = kNaN;
  double approx_kl = kNaN;
  double clip_frac = kNaN;
  double monitor_acc = kNaN;
  // stage II, on the fresh batch before its update: the worst recall and the worst precision
  // over the transitions σ -> τ (σ != τ) the batch's δ labels contain.
  double monitor_recall = kNaN;
  double monitor_precision = kNaN;
  double R_eval = kNaN;  // the evaluation's resource cost per step, with J_eval
  // stage III evaluations: total-variation distance of the evaluation's mode occupancy from
  // the stage-I best evaluation's (under δ); 0 = the learned switching keeps δ's split.
  double occ_drift = kNaN;
  std::vector<double> occupancy;  // (num_modes) columns occ_<mode>
};

struct TrainLog {
  std::string config_yaml;  // the resolved training config
  std::string design_fingerprint;
  std::vector<std::string> mode_names;
  std::vector<TrainRow> rows;
};

// Publishes the whole log (call it every few iterations; each call replaces the file).
void WriteTrainLog(const std::filesystem::path& path, const TrainLog& log);
TrainLog ReadTrainLog(const std::filesystem::path& path);

// ---- archive.h5: one row per evaluated design of a run ----------------------------------

struct ArchiveRow {
  int64_t generation = 0;
  std::string design_id;
  std::string parent_id;           // empty for seeds
  int64_t parent_generation = -1;  // generation of the parent; -1 for seeds
  double J_mean = kNaN;
  double J_std = kNaN;
  double R_per_step = kNaN;
  double R_per_episode = kNaN;
  bool feasible = false;
  bool valid = false;
  std::string status;  // "ok", "invalid", "failed: ...", ...
  double wall_s = kNaN;
  std::map<std::string, double> extra;  // more numeric columns; NaN where a row lacks one
};

// Publishes the archive and its CSV copy beside it (`<stem>.csv`: archive.csv).
void WriteArchive(const std::filesystem::path& path, const std::vector<ArchiveRow>& rows);
std::vector<ArchiveRow> ReadArchive(const std::filesystem::path& path);
// Reads the archive (when it exists), replaces rows with the same (generation, design_id) and
// adds the others, then republishes; reruns of a stage are idempotent. Serialised between
// processes by an flock on "<path>.lock".
void AppendArchive(const std::filesystem::path& path, const std::vector<ArchiveRow>& rows);

}  // namespace lemca::io
