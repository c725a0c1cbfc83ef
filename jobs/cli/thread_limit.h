// LEMCA_THREADS caps the TBB threads of any lemca command (main.cc): the executors set it for
// a child job (its share of the cores, or a Slurm task's cpus_per_task), and a user may set
// it by hand (`LEMCA_THREADS=1 lemca synthesize ...`).
#pragma once

#include <tbb/global_control.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "engine/core/check.h"

namespace lemca::cli {

// The cap while the returned object lives; null when LEMCA_THREADS is unset or empty.
inline std::unique_ptr<tbb::global_control> ThreadLimit() {
  const char* env = std::getenv("LEMCA_THREADS");
  if (!env || !*env) return nullptr;
  const int n = std::atoi(env);
  if (n < 1)
    throw Error(std::string("LEMCA_THREADS must be a positive integer, got '") + env + "'");
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                               static_cast<size_t>(n));
}

}  // namespace lemca::cli
