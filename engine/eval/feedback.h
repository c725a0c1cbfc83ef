// The designers' feedback (metrics.h5 /feedback, engine/io/feedback.h) from the evaluation
// episodes: one pure function over EpisodeRecords, so Evaluate and `lemca feedback` (which
// recomputes it from a rollouts.h5) give the same numbers.
//
// Definitions (per mode m; a "step in m" is a step t with modes[t] == m):
//   occupancy             steps in m / all steps
//   dwell_mean            steps in m / stays in m (a stay: a maximal run of steps in m)
//   switches_per_episode  steps t in m with modes[t+1] != m, divided by the episodes
//   reward_rate           mean reward of the steps in m
//   cost_share            summed cost of the steps in m / summed cost of all steps
//   reward_lost           steps t in m with rewards[t] <= 0 < rewards[t-1]
//   delta_disagreement    over the steps t in m with t + 1 < T: the fraction where
//                         modes[t+1] != delta_modes[t] (multi-mode designs only)
//   quantiles             10/50/90 % of each variable over the steps in m (numpy's linear rule)
//   rewarded_range        min and max of each variable over the steps t in m with
//                         rewards[t-1] > 0: the states a rewarded step reached
// and per episode: steps to the first reward > 0 (mean over the episodes that get one) and the
// fraction of episodes that never get one.
#pragma once

#include <filesystem>
#include <vector>

#include "engine/io/artifacts.h"
#include "engine/io/feedback.h"

namespace lemca::eval {

// The feedback of `episodes` (mode indices in info.mode_names, variables in
// info.variable_names). Episodes without variables or δ modes (older rollouts) leave the
// quantiles empty and the disagreement NaN. Throws lemca::Error for a mode index out of range.
io::Feedback ComputeFeedback(const io::RolloutsInfo& info,
                             const std::vector<io::EpisodeRecord>& episodes);

// ComputeFeedback of every episode of a rollouts.h5.
io::Feedback FeedbackFromRollouts(const std::filesystem::path& rollouts_h5);

// The q-quantile (q in [0, 1]) of `values` by linear interpolation between order statistics
// (numpy's default), in linear time; NaN for no values. Reorders `values`.
double Quantile(std::vector<float>* values, double q);

}  // namespace lemca::eval
