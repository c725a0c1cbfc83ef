// The feedback block of metrics.h5 (SPEC §7 `/feedback`): what the evaluation episodes say
// about each mode of a design, for the designers (the LLM prompt's table, the offline
// designer's thresholds and sensor swaps) and the report. Computed from the rollouts by
// eval::ComputeFeedback (engine/eval/feedback.h); written inside metrics.h5 by WriteMetrics
// when MetricsSummary::feedback is set. The layout is in artifacts/README.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace lemca::io::h5 {
class Group;
class File;
}  // namespace lemca::io::h5

namespace lemca::io {

// the variable quantiles kept per mode, in the order of ModeFeedback::quantiles' rows.
inline constexpr double kFeedbackQuantiles[3] = {0.1, 0.5, 0.9};

struct ModeFeedback {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string name;
  int64_t steps = 0;                  // steps spent in the mode, all episodes
  double occupancy = 0.0;             // fraction of all steps
  double dwell_mean = kNaN;           // steps: mean length of a stay; NaN when never entered
  double switches_per_episode = 0.0;  // transitions out of the mode per episode
  double reward_rate = kNaN;          // mean reward per step in the mode; NaN when never entered
  double cost_share = 0.0;            // share of the total cost (0 when the design costs nothing)
  int64_t reward_lost = 0;            // steps in the mode where reward went from > 0 to <= 0
  // fraction of the mode's transitions (steps with a next step) where the controller's next
  // mode differs from δ on the same step; NaN for one-mode designs or when not recorded.
  double delta_disagreement = kNaN;
  // (3, V) row-major: quantiles kFeedbackQuantiles of each variable over the mode's steps
  // (NaN when never entered); empty when the rollouts recorded no variables.
  std::vector<double> quantiles;
  // (2, V) row-major: the least and the largest value of each variable over the mode's states
  // that a step with reward > 0 reached (where reward is earned; NaN when none); empty when
  // the rollouts recorded no variables or the file predates it.
  std::vector<double> rewarded_range;

  bool has_quantiles() const { return !quantiles.empty(); }
  bool has_rewarded_range() const { return !rewarded_range.empty(); }
  // quantile row q (0, 1, 2) of variable v.
  double Quantile(int q, int v) const;
  // row 0 (min) or 1 (max) of the rewarded range of variable v.
  double Rewarded(int row, int v) const;
};

struct Feedback {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> variable_names;  // (V) the task's predicate variables
  std::vector<ModeFeedback> modes;          // (M) in the design's mode order
  bool learned_switching = false;           // the controller chose the modes (learned monitors)
  int64_t episodes = 0;
  // mean over the episodes that got reward of the steps until the first reward > 0 (the step
  // that earns it counts); NaN when none did.
  double steps_to_first_reward_mean = kNaN;
  double never_rewarded_fraction = 0.0;  // episodes without any reward > 0

  // the mode with this name, or null.
  const ModeFeedback* Mode(const std::string& name) const;
  // index of a variable by name, or -1.
  int VariableIndex(const std::string& name) const;
};

// writes `feedback` as the group /feedback under `root` (inside a File::Publish).
void WriteFeedbackGroup(h5::Group& root, const Feedback& feedback);
// reads /feedback of an open metrics file, nullopt when the file has no such group (a
// metrics.h5 written before the group existed); a malformed group is an Error.
std::optional<Feedback> ReadFeedbackGroup(const h5::File& file);

// ReadFeedbackGroup of the metrics.h5 at `path` (format checked).
std::optional<Feedback> ReadFeedback(const std::filesystem::path& path);

// the "feedback:..." lines of MetricsDigest (metrics.h).
std::string FeedbackDigest(const Feedback& feedback);

}  // namespace lemca::io
