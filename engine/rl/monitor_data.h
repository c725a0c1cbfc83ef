// Stage II's dataset (paper, MSC-PPO stage II; our DAgger-style extension): every labelled
// row the monitors may learn from, as they read it, with the design's δ label and its
// temporally smoothed target. Rows of later rounds come from rollouts switched by the current
// monitors (labelled by δ on the states they visit), so a monitor also sees the exits its own
// switching leads to; the oldest rows are dropped past a cap.
//
// Each update draws its rows from the whole dataset, half uniformly and half balanced (every
// (mode σ_t, label) class with rows equally likely), so a rare transition (one per episode)
// is not drowned by the rows that stay.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/core/rng.h"
#include "engine/rl/policy.h"
#include "engine/rl/rollout.h"

namespace lemca::rl {

struct MonitorData {
  int in_dim = 0;               // the monitors' input width (MscPolicy::monitor_in_dim)
  int num_modes = 0;            // N
  std::vector<float> x;         // (rows, in_dim) monitor input rows
  std::vector<float> targets;   // (rows, N) smoothed δ labels
  std::vector<int32_t> modes;   // (rows) σ_t
  std::vector<int32_t> labels;  // (rows) δ(σ_t, s_{t+1})

  int64_t rows() const { return static_cast<int64_t>(modes.size()); }

  // appends the labelled rows (delta_next >= 0) of `batch` with their targets (rows, N).
  void Append(const MscPolicy& policy, const Rollout& batch, const std::vector<float>& targets);
  // drops the oldest rows so at most `max_rows` remain.
  void KeepLast(int64_t max_rows);
};

// `n` row indices of `data`: half drawn uniformly, half from uniformly drawn (σ, label)
// classes; deterministic for a given rng state.
std::vector<int32_t> DrawMonitorRows(const MonitorData& data, int64_t n, Rng* rng);

// How the learned switching of one batch compares with δ, per transition σ -> τ (σ != τ).
struct TransitionQuality {
  int from = 0, to = 0;
  int64_t support = 0;       // rows in σ whose δ label is τ
  int64_t predicted = 0;     // rows in σ whose monitor picks τ
  int64_t hits = 0;          // both
  double recall() const;     // hits / support (NaN without support)
  double precision() const;  // hits / predicted (NaN when never predicted)
};

struct SwitchQuality {
  double accuracy = 0.0;  // fraction of labelled rows whose monitor picks the δ label
  std::vector<TransitionQuality> transitions;  // those with support or predictions
  double min_recall() const;                   // over transitions with support (NaN: none)
  double min_precision() const;                // over transitions predicted (NaN: none)
};

// Compares argmax λ on `batch` (its monitor inputs) with its δ labels.
SwitchQuality MeasureSwitching(const MscPolicy& policy, const Rollout& batch);

}  // namespace lemca::rl
