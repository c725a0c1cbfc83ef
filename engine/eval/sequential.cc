#include "engine/eval/sequential.h"

#include <cmath>

#include "engine/core/check.h"
#include "engine/core/yaml_io.h"

namespace lemca::eval {
namespace {

// P(X <= k) for X ~ Binomial(n, p), summed in log space.
double BinomialCdf(int64_t k, int64_t n, double p) {
  if (k < 0) return 0.0;
  if (k >= n) return 1.0;
  if (p <= 0) return 1.0;
  if (p >= 1) return 0.0;
  const double lp = std::log(p), lq = std::log1p(-p);
  const double ln_n = std::lgamma(double(n) + 1);
  double total = 0.0;
  for (int64_t i = 0; i <= k; ++i) {
    total += std::exp(ln_n - std::lgamma(double(i) + 1) - std::lgamma(double(n - i) + 1) + i * lp +
                      (n - i) * lq);
  }
  return std::min(total, 1.0);
}

// the p in [0, 1] where f (decreasing in p) crosses `level`, by bisection.
template <typename F>
double Solve(F f, double level) {
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > level ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

void CheckStopRule(const StopRule& rule, int episodes, const std::string& where) {
  if (!(rule.confidence >= kMinConfidence && rule.confidence <= kMaxConfidence)) {
    throw Error(where + ": confidence must be in [" + FormatNumber(kMinConfidence) + ", " +
                FormatNumber(kMaxConfidence) + "], got " + FormatNumber(rule.confidence));
  }
  if (rule.look < 1 || rule.look > episodes) {
    throw Error(where + ": look must be in [1, " + std::to_string(episodes) +
                "] (the evaluation's episodes), got " + std::to_string(rule.look));
  }
}

Interval ClopperPearson(int64_t hits, int64_t n, double alpha) {
  LEMCA_CHECK(n >= 1 && hits >= 0 && hits <= n && alpha > 0 && alpha < 1,
              "clopper-pearson of a proportion out of range");
  Interval out;
  // lo: P(X >= hits | lo) = alpha / 2, i.e. P(X <= hits - 1 | lo) = 1 - alpha / 2.
  if (hits > 0) {
    out.lo = Solve([&](double p) { return BinomialCdf(hits - 1, n, p); }, 1 - alpha / 2);
  }
  // hi: P(X <= hits | hi) = alpha / 2.
  if (hits < n) out.hi = Solve([&](double p) { return BinomialCdf(hits, n, p); }, alpha / 2);
  return out;
}

const char* VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kFeasible:
      return "feasible";
    case Verdict::kInfeasible:
      return "infeasible";
    default:
      return "undecided";
  }
}

LookDecision DecideLook(const std::vector<ProportionTest>& tests, double alpha) {
  LookDecision d;
  bool all_above = !tests.empty(), any_below = false;
  for (const ProportionTest& t : tests) {
    const Interval i = ClopperPearson(t.hits, t.n, alpha);
    d.intervals.push_back(i);
    all_above = all_above && i.lo > t.bar;
    any_below = any_below || i.hi < t.bar;
  }
  d.verdict =
      any_below ? Verdict::kInfeasible : (all_above ? Verdict::kFeasible : Verdict::kUndecided);
  return d;
}

int NumLooks(int episodes, int look) { return (episodes + look - 1) / look; }

}  // namespace lemca::eval
