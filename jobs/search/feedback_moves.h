// The offline designer's use of the parent's feedback (metrics.h5 /feedback, internal to
// jobs/mutations*.cc; the rules are in jobs/search/README.md):
// - splits and threshold moves take their values from the measured distribution of the
//   variable in the mode (its 10/50/90 % quantiles, and the edge of where reward accrues)
//   instead of the task card's fixed hints;
// - "cheapen" makes a mode cheaper where reward accrues with little need of sensing.
// Every function draws from MutationContext::rng only, so a proposal stays deterministic.
#pragma once

#include <string>

#include "engine/design/design.h"
#include "jobs/search/mutations.h"

namespace lemca::jobs::detail {

// share of splits (and threshold moves) that use the measured quantiles when the parent's
// feedback has them for the mode.
inline constexpr double kMeasuredShare = 0.7;
// share of those measured splits that cut at the reward edge when the mode has one: the
// largest value of a distance-like variable where reward was earned in the mode (feedback
// rewarded_range), rounded up to 2 significant digits, where it is below the mode's q90.
inline constexpr double kRewardEdgeShare = 0.5;

// The feedback of `mode` when it was entered and has quantiles, else null.
const io::ModeFeedback* MeasuredMode(const MutationContext& c, const std::string& mode);

// A split threshold of mode `mode` from its measured distribution: a variable whose q10 < q90
// (weights: 6 when a task-card hint names it, 2 distance-like, lo >= 0, else 1); with
// kRewardEdgeShare, where some such variable has a reward edge, "<" that edge; else q10
// with "<", q50 with "<" (distance-like) or either side, or q90 with ">" (distance-like:
// q10, q50, q90 with probabilities 0.4, 0.4, 0.2; else uniform). False (nothing drawn)
// without feedback, quantiles or a usable spread.
bool MeasuredSplit(const MutationContext& c, const std::string& mode, std::string* var,
                   std::string* op, double* t, std::string* source);

// A new value for the literal at `offset` of `predicate` (a condition read in mode `mode`):
// one of the mode's quantiles of the variable the predicate names last before the literal, or
// its reward edge, different from `old` and inside the variable's range. False when there is
// none to use.
bool MeasuredThreshold(const MutationContext& c, const std::string& mode,
                       const std::string& predicate, size_t offset, double old, double* next,
                       std::string* source);

// The mode "cheapen" works on: in a design of two or more modes, a mode with sensors whose
// reward rate is > 0 and at least 1.25 x that of the other modes together (reward per step
// over their steps), and whose cost share is at least max(its occupancy, 0.25); of several,
// the largest cost share x reward rate. -1 when none (or no feedback).
int CheapenTarget(const Design& d, const MutationContext& c);

// The "cheapen" mutation: the CheapenTarget mode gets a cheaper sensor parameter, loses one
// of several sensors, or (a quarter of the time, when another mode senses) goes blind.
std::string Cheapen(Design* d, const MutationContext& c);

}  // namespace lemca::jobs::detail
