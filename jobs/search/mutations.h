// Typed mutations and crossover of design files (SPEC §6, the offline designer): each edits a
// design within its task's domains (TaskInfo ParamSpecs, variable ranges) and says what it did
// in one line ("split: mode 'monolith' at r < 0.01; new mode 'r_low' is blind"). A mutation
// may not apply to a design (nothing to merge in a one-mode design); it then returns "".
// Whether the result is valid is ValidateDesign's call; the offline designer retries.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/core/rng.h"
#include "engine/design/design.h"
#include "engine/design/task_info.h"
#include "engine/io/feedback.h"

namespace lemca::jobs {

struct MutationContext {
  const TaskInfo* task = nullptr;
  std::string cost_structure;         // prices the "cheaper" / "richer" direction
  std::vector<const Design*> donors;  // inspirations, for crossover
  // -1: prefer changes that make modes cheaper (the parent meets the target), +1: richer
  // sensing (it does not), 0: either (explore).
  int direction = 0;
  Rng* rng = nullptr;
  // the parent's measured feedback (metrics.h5 /feedback), null when not recorded: splits and
  // threshold moves then draw from its quantiles, and "cheapen" can apply (feedback_moves.h).
  const io::Feedback* feedback = nullptr;
};

using MutationFn = std::string (*)(Design* design, const MutationContext& context);

struct MutationOp {
  std::string name;  // the first word of its description
  MutationFn apply;
};

// perturb split merge threshold swap crossover history bands sensor cheapen, in that order.
const std::vector<MutationOp>& MutationOps();
const MutationOp& FindMutation(std::string_view name);

// Draw weights over MutationOps() for a parent: a one-mode parent favours split; explore
// favours structural changes; cheapen only when `can_cheapen` (its feedback names a mode).
std::vector<double> MutationWeights(const Design& parent, bool explore, bool has_donors,
                                    bool can_cheapen = false);

// Thresholds a task's variable docs suggest: "inside the disk when r < 0.01" gives
// {r, "<", 0.01}. Splits try the mode's measured quantiles first (when its feedback has
// them), then these (scaled), then random thresholds.
struct ThresholdHint {
  std::string variable;
  std::string op;  // "<" or ">"
  double value = 0.0;
};
std::vector<ThresholdHint> ThresholdHints(const TaskInfo& task);

// Numeric literals of a predicate: (offset, length, value) per literal, in order.
struct Literal {
  size_t offset = 0;
  size_t length = 0;
  double value = 0.0;
};
std::vector<Literal> FindLiterals(const std::string& predicate);

// `x` rounded to 3 significant digits (thresholds and real parameters stay readable).
double RoundSignificant(double x, int digits = 3);

}  // namespace lemca::jobs
