// The `make bench` harness (SPEC §11): each tests/bench/bench_<area>.cc registers benchmarks
// with a static BenchRegistrar; build/lemca_bench runs them (optionally filtered by a
// substring argument) and prints one JSON object per line on stdout.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace lemca::bench {

// One result line: {"bench": name, <metrics...>, <notes...>}.
struct Result {
  std::map<std::string, double> metrics;  // e.g. env_steps_per_s, ratio_vs_mj_step
  std::map<std::string, std::string> notes;
};

using BenchFn = std::function<std::vector<Result>()>;

struct BenchEntry {
  std::string name;
  BenchFn fn;
};

std::vector<BenchEntry>& Benches();

struct BenchRegistrar {
  BenchRegistrar(std::string name, BenchFn fn) {
    Benches().push_back({std::move(name), std::move(fn)});
  }
};

// Wall-clock seconds of the best of `reps` runs of fn (the machine is shared and noisy).
inline double BestSeconds(int reps, const std::function<void()>& fn) {
  double best = 1e300;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s < best) best = s;
  }
  return best;
}

}  // namespace lemca::bench
