// The early-stopping decision of an evaluation (engine/eval/sequential.h): Clopper-Pearson
// intervals against known values, the verdict of one look, the rule's domain.
#include "engine/eval/sequential.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "engine/core/check.h"

using namespace lemca;
using namespace lemca::eval;

TEST_CASE("clopper-pearson intervals match known values", "[eval][sequential]") {
  // 8 of 10 at 95 %: [0.4439, 0.9748] (scipy.stats.binomtest(8, 10).proportion_ci()).
  const Interval a = ClopperPearson(8, 10, 0.05);
  CHECK(a.lo == Approx(0.4439045).epsilon(1e-6));
  CHECK(a.hi == Approx(0.9747893).epsilon(1e-6));
  // the ends have closed forms: 0 of n -> hi = 1 - (alpha / 2)^(1 / n); n of n -> lo = (alpha
  // / 2)^(1 / n).
  const Interval none = ClopperPearson(0, 10, 0.05), all = ClopperPearson(10, 10, 0.05);
  CHECK(none.lo == 0);
  CHECK(none.hi == Approx(1 - std::pow(0.025, 0.1)).epsilon(1e-9));
  CHECK(all.lo == Approx(std::pow(0.025, 0.1)).epsilon(1e-9));
  CHECK(all.hi == 1);
  // 800 of 1000 at 99 %: the beta quantiles Beta(0.005; 800, 201) and Beta(0.995; 801, 200),
  // computed apart by the regularized incomplete beta's continued fraction.
  const Interval big = ClopperPearson(800, 1000, 0.01);
  CHECK(big.lo == Approx(0.7655114007).epsilon(1e-8));
  CHECK(big.hi == Approx(0.8315814451).epsilon(1e-8));
  // k of n and n - k of n mirror each other.
  const Interval mirror = ClopperPearson(200, 1000, 0.01);
  CHECK(mirror.lo == Approx(1 - big.hi).epsilon(1e-9));
  CHECK(mirror.hi == Approx(1 - big.lo).epsilon(1e-9));
  // a lower level gives a wider interval.
  const Interval wide = ClopperPearson(8, 10, 0.001);
  CHECK(wide.lo < a.lo);
  CHECK(wide.hi > a.hi);
}

TEST_CASE("one look decides feasible, infeasible or neither", "[eval][sequential]") {
  const double alpha = 0.05 / (10 * 2);
  // 100 of 100 on both: the lower bounds clear 0.8 and 0.9.
  CHECK(DecideLook({{"success", 100, 100, 0.8}, {"c", 100, 100, 0.9}}, alpha).verdict ==
        Verdict::kFeasible);
  // one clearly below its bar is enough to stop.
  const LookDecision below = DecideLook({{"success", 40, 100, 0.8}, {"c", 100, 100, 0.9}}, alpha);
  CHECK(below.verdict == Verdict::kInfeasible);
  REQUIRE(below.intervals.size() == 2);
  CHECK(below.intervals[0].hi < 0.8);
  // near the bar it waits for more episodes.
  CHECK(DecideLook({{"success", 82, 100, 0.8}, {"c", 100, 100, 0.9}}, alpha).verdict ==
        Verdict::kUndecided);
  CHECK(DecideLook({}, alpha).verdict == Verdict::kUndecided);
  CHECK(NumLooks(1000, 100) == 10);
  CHECK(NumLooks(1000, 300) == 4);
  CHECK(NumLooks(1, 1) == 1);
  CHECK(std::string(VerdictName(Verdict::kInfeasible)) == "infeasible");
}

TEST_CASE("a stop rule out of range is named", "[eval][sequential]") {
  CHECK_NOTHROW(CheckStopRule({0.95, 100}, 1000, "evaluate"));
  CHECK_THROWS_WITH(CheckStopRule({1.0, 100}, 1000, "evaluate"),
                    Catch::StartsWith("evaluate: confidence must be in [0.5, 0.9999], got 1"));
  CHECK_THROWS_WITH(CheckStopRule({0.95, 0}, 1000, "evaluate"),
                    Catch::StartsWith("evaluate: look must be in [1, 1000]"));
  CHECK_THROWS_WITH(CheckStopRule({0.95, 2000}, 1000, "evaluate"), Catch::Contains("got 2000"));
}
