// LEMCA_THREADS caps the TBB threads of any lemca command (main.cc): the executors set it for
// a child job (its share of the cores, or a Slurm task's cpus_per_task), and a user may set
// it by hand (`LEMCA_THREADS=1 lemca synthesize ...`).
#pragma once

#include <tbb/global_control.h>

#include <charconv>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>

#include "engine/core/check.h"

namespace lemca::cli {

inline constexpr int kMaxThreads = 1024;  // as executor.slurm.cpus_per_task

// The thread count LEMCA_THREADS holds: digits only (no sign, blank, exponent or suffix),
// in [1, kMaxThreads]; else lemca::Error quoting the value.
inline int ParseThreadCount(std::string_view text) {
  int n = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == text.npos;
  if (!digits || ec != std::errc() || end != text.data() + text.size() || n < 1 ||
      n > kMaxThreads) {
    throw Error("LEMCA_THREADS must be a whole number in [1, " + std::to_string(kMaxThreads) +
                "], got '" + std::string(text) + "'");
  }
  return n;
}

// The cap while the returned object lives; null when LEMCA_THREADS is unset or empty.
inline std::unique_ptr<tbb::global_control> ThreadLimit() {
  const char* env = std::getenv("LEMCA_THREADS");
  if (!env || !*env) return nullptr;
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                               static_cast<size_t>(ParseThreadCount(env)));
}

}  // namespace lemca::cli
