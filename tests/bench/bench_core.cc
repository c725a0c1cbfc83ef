// baseline benchmarks: a fixed-work spin loop on 1 and 2 threads tells how noisy the host is.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>

#include "engine/core/rng.h"
#include "tests/bench/bench.h"

namespace lemca::bench {
namespace {

double Spin(int64_t n) {
  double acc = 0.0;
  for (int64_t i = 0; i < n; ++i) acc += std::sqrt(static_cast<double>(i) + acc * 1e-9);
  return acc;
}

std::vector<Result> SpinBaseline() {
  const int64_t work = 20'000'000;
  std::atomic<double> sink{0.0};
  const double t1 = BestSeconds(3, [&] { sink = sink + Spin(2 * work); });
  double t2 = 0.0;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    t2 = BestSeconds(3, [&] { tbb::parallel_for(0, 2, [&](int) { sink = sink + Spin(work); }); });
  }
  Result r;
  r.metrics["one_thread_s"] = t1;
  r.metrics["two_thread_s"] = t2;
  r.metrics["scaling_1_to_2"] = t1 / t2;
  r.notes["what"] = "fixed work split over 2 tbb threads; ~2.0 means the host is idle";
  return {r};
}

std::vector<Result> RngThroughput() {
  Rng rng(1, 2);
  double acc = 0.0;
  const int n = 10'000'000;
  const double t = BestSeconds(3, [&] {
    for (int i = 0; i < n; ++i) acc += rng.Normal();
  });
  Result r;
  r.metrics["normals_per_s"] = n / t;
  r.notes["checksum"] = std::to_string(acc > 0);
  return {r};
}

BenchRegistrar spin("core/spin_baseline", SpinBaseline);
BenchRegistrar rng("core/rng_normal", RngThroughput);

}  // namespace
}  // namespace lemca::bench
