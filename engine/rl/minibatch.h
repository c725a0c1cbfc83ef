// Minibatch order for the phasic updates: a fresh random permutation of the batch rows per
// epoch, drawn from a recorded lemca::Rng stream, cut into consecutive minibatches of M rows
// (the last, shorter piece is dropped so every step sees M rows).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/core/rng.h"

namespace lemca::rl {

// Fisher-Yates shuffle of 0..n-1.
inline void Permutation(int n, Rng* rng, std::vector<int32_t>* perm) {
  perm->resize(n);
  for (int i = 0; i < n; ++i) (*perm)[i] = i;
  for (int i = n - 1; i > 0; --i) {
    const int j = static_cast<int>(rng->Below(static_cast<uint64_t>(i) + 1));
    std::swap((*perm)[i], (*perm)[j]);
  }
}

// Number of full minibatches of size m in n rows (at least 1 when n > 0).
inline int NumMinibatches(int n, int m) { return n <= 0 ? 0 : (n < m ? 1 : n / m); }

}  // namespace lemca::rl
