// The measured values of one design (SPEC §7 metrics.h5): one record from the evaluation
// (eval::Evaluate fills and returns it) through metrics.h5 to its readers (the designers, the
// archive, the report) and to the digest that fingerprints it. A new /summary value is a
// member and a row of kSummaryFields (metrics.cc); its units go beside it in artifacts/README.md
// and field_docs.cc. No HDF5 header is needed to use the record (engine/sim carries its per-seed
// rows).
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/io/feedback.h"

namespace lemca::io {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One training seed of a controller (metrics.h5 /per_seed; MSC-PPO's checkpoint.h5 carries the
// same rows): the small evaluation that picked the seed's checkpoint.
struct SeedMetrics {
  int64_t seed = 0;
  double J_mean = kNaN;
  double J_std = kNaN;
  double R_per_step_mean = kNaN;
  int64_t best_iter = -1;  // iteration of the kept checkpoint

  bool operator==(const SeedMetrics&) const = default;
};

// How an evaluation that stops early decided (engine/eval/sequential.h): metrics.h5
// /sequential. Absent from evaluations that run every episode, and from older files.
struct ProportionBound {
  std::string name;  // the task's test, e.g. "success"
  int64_t hits = 0, n = 0;
  double bar = kNaN;            // feasibility needs the proportion >= bar
  double lo = kNaN, hi = kNaN;  // its interval at the last look (per-interval level)

  bool operator==(const ProportionBound&) const = default;
};

struct SequentialRecord {
  double confidence = kNaN;  // of the whole decision (all looks and tests)
  int64_t look = 0;          // episodes between looks
  int64_t max_episodes = 0;  // what the evaluation would have run
  double alpha = kNaN;       // per-interval level: (1 - confidence) / (looks x tests)
  std::string verdict;       // feasible | infeasible (by the bounds) | undecided (all run)
  std::vector<ProportionBound> tests;

  bool operator==(const SequentialRecord&) const = default;
};

struct MetricsSummary {
  std::string task;            // registry key
  std::string cost_structure;  // e.g. "CostlyGPS"
  double J_mean = kNaN;
  double J_std = kNaN;
  double R_per_step_mean = kNaN;
  double R_per_step_std = kNaN;
  double R_per_episode_mean = kNaN;
  int64_t episodes = 0;
  std::vector<std::string> mode_names;
  std::vector<double> mode_occupancy;    // (num_modes) fraction of steps in each mode
  std::optional<double> J_oracle_ratio;  // when the task has an oracle reference
  // the task's own summary metrics (TaskEnv::SummarizeEpisodes), as /summary attributes
  // beside the standard ones: clutter-nav's success_rate and inv_cpt90.
  std::map<std::string, double> task_metrics;
  std::vector<SeedMetrics> per_seed;
  // the rollout-derived /feedback group (feedback.h); nullopt when not computed, and when
  // read from a metrics.h5 written before the group existed.
  std::optional<Feedback> feedback;
  // the early-stopping decision; nullopt when every episode was run by design.
  std::optional<SequentialRecord> sequential;
};

void WriteMetrics(const std::filesystem::path& path, const MetricsSummary& metrics);
MetricsSummary ReadMetrics(const std::filesystem::path& path);

// The measured values as canonical text, one "key=value" line each (what a stage fingerprint
// hashes: a file's bytes also hold when it was written). The text of a record never changes
// with the code: fingerprints of existing runs hash it (tests/jobs/tree_test.cc pins it).
std::string MetricsDigest(const MetricsSummary& metrics);

}  // namespace lemca::io
