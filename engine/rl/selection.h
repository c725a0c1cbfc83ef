// Which evaluated checkpoint a synthesis keeps (within a seed's stage III, and across seeds).
// Without a target: the higher evaluation return J. With the run's target J_target (the
// design objective of the GA, SPEC §6): a feasible checkpoint (J >= J_target) beats an
// infeasible one, the cheaper (resource cost per step R) of two feasible ones wins, and of two
// infeasible ones the higher J; ties go to the higher J. A J-only choice keeps the checkpoint
// whose actors steered away from the cheap mode whenever that scores a little higher.
#pragma once

#include <optional>

namespace lemca::rl {

struct Score {
  double J = 0.0;  // evaluation return
  double R = 0.0;  // resource cost per step
};

inline bool Better(const Score& a, const Score& b, std::optional<double> target) {
  if (target) {
    const bool fa = a.J >= *target, fb = b.J >= *target;
    if (fa != fb) return fa;
    if (fa && a.R != b.R) return a.R < b.R;
  }
  return a.J > b.J;
}

}  // namespace lemca::rl
