// The synthesis progress line on stderr: stage, iteration/total, env steps, last evaluation
// J and an ETA. On a terminal the line is rewritten in place (\r) at most a few times a
// second; otherwise one full line is printed every few seconds, so logs stay readable.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace lemca::rl {

class Progress {
 public:
  // `quiet` prints nothing; `total_batches` counts every batch of every stage and seed (ETA).
  Progress(bool quiet, int64_t total_batches);
  ~Progress();  // ends a pending \r line with a newline

  // Reports batch `iter` of `total` in `stage` (e.g. "seed 1/2 stage I"); `done_batches`
  // counts batches finished over the whole run. Throttled; `force` prints regardless.
  void Update(const std::string& stage, int iter, int total, int64_t env_steps, double last_j,
              int64_t done_batches, bool force = false);

 private:
  using Clock = std::chrono::steady_clock;
  bool quiet_;
  bool tty_;
  bool pending_cr_ = false;
  int64_t total_batches_;
  Clock::time_point start_;
  Clock::time_point last_print_;
};

}  // namespace lemca::rl
