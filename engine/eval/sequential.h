// Sequential feasibility decisions (issue 29): an evaluation looks at its episodes every
// `look` episodes and stops as soon as a confidence bound settles the feasibility of the
// design, up to the configured episode count. Feasibility is a set of binomial proportions,
// each required to reach a bar (TaskEnv::FeasibilityTests; clutter-nav: success rate >= 0.8,
// and the fraction of episodes with collision rate <= 1 / target >= 0.9, which is cpt90 <=
// 1 / target by the order statistics of the collision rates).
//
// At each look every test gets a two-sided Clopper-Pearson interval at level 1 - alpha_i,
// alpha_i = (1 - confidence) / (looks x tests) (Bonferroni over the looks and the tests), so
// with probability >= confidence no interval of any look misses its true proportion:
//   feasible    every interval lies above its bar (lo > bar)
//   infeasible  some interval lies below its bar (hi < bar)
//   undecided   otherwise; after the last look the point estimates decide (the paper's rule).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/sim/task_env.h"

namespace lemca::eval {

// A run config's early-stopping rule (evaluation.stop_early).
struct StopRule {
  double confidence = 0.95;  // in [kMinConfidence, kMaxConfidence]
  int look = 100;            // episodes between looks, in [1, the evaluation's episodes]
};

inline constexpr double kMinConfidence = 0.5, kMaxConfidence = 0.9999;

// Throws lemca::Error "<where>: ..." when confidence or look is out of range for `episodes`.
void CheckStopRule(const StopRule& rule, int episodes, const std::string& where);

struct Interval {
  double lo = 0, hi = 1;
};

// The two-sided Clopper-Pearson interval of a proportion at level 1 - alpha (0 <= hits <= n).
Interval ClopperPearson(int64_t hits, int64_t n, double alpha);

enum class Verdict { kUndecided, kFeasible, kInfeasible };
const char* VerdictName(Verdict verdict);  // "undecided" | "feasible" | "infeasible"

struct LookDecision {
  Verdict verdict = Verdict::kUndecided;
  std::vector<Interval> intervals;  // per test, at level 1 - alpha
};

// The decision of one look; alpha is the per-interval level (see above).
LookDecision DecideLook(const std::vector<ProportionTest>& tests, double alpha);

// Looks of an evaluation of `episodes` episodes, one every `look`: ceil(episodes / look).
int NumLooks(int episodes, int look);

}  // namespace lemca::eval
