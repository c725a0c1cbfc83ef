#include "engine/rl/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "engine/core/text.h"

namespace lemca::rl {
namespace {

constexpr double kTtyPeriod = 0.25;  // second between in-place updates
constexpr double kLogPeriod = 5.0;   // second between lines when stderr is not a terminal

}  // namespace

Progress::Progress(bool quiet, int64_t total_batches)
    : quiet_(quiet),
      tty_(isatty(STDERR_FILENO) != 0),
      total_batches_(total_batches),
      start_(Clock::now()),
      last_print_(Clock::now() - std::chrono::hours(1)) {}

Progress::~Progress() {
  if (pending_cr_) std::fputc('\n', stderr);
}

void Progress::Update(const std::string& stage, int iter, int total, int64_t env_steps,
                      double last_j, int64_t done_batches, bool force) {
  if (quiet_) return;
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (!force && since < (tty_ ? kTtyPeriod : kLogPeriod)) return;
  last_print_ = now;

  // eta from the mean time per finished batch.
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta =
      done_batches > 0 ? elapsed / done_batches * (total_batches_ - done_batches) : NAN;
  char j[32];
  if (std::isfinite(last_j)) {
    std::snprintf(j, sizeof(j), "%.1f", last_j);
  } else {
    std::snprintf(j, sizeof(j), "-");
  }
  std::fprintf(stderr, "%s%s %d/%d  env steps %.3gM  eval J %s  elapsed %s  eta %s%s",
               tty_ ? "\r\033[K" : "", stage.c_str(), iter, total, env_steps / 1e6, j,
               text::Duration(elapsed).c_str(), text::Duration(eta).c_str(), tty_ ? "" : "\n");
  std::fflush(stderr);
  pending_cr_ = tty_;
}

}  // namespace lemca::rl
