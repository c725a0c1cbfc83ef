// Fixed-chunk parallel loops and ordered gradient reduction.
#include "engine/nn/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>

#include "engine/core/check.h"

namespace lemca::nn {

void ForEachChunk(int rows, int chunk_rows, const std::function<void(int, int, int)>& fn) {
  LEMCA_CHECK(chunk_rows > 0, "chunk_rows must be positive");
  const int chunks = NumChunks(rows, chunk_rows);
  if (chunks == 1) {
    fn(0, 0, rows);
    return;
  }
  tbb::parallel_for(
      tbb::blocked_range<int>(0, chunks, 1),
      [&](const tbb::blocked_range<int>& r) {
        for (int c = r.begin(); c < r.end(); ++c) {
          fn(c, c * chunk_rows, std::min(rows, (c + 1) * chunk_rows));
        }
      },
      tbb::simple_partitioner());
}

template <typename T>
void GradShards<T>::Reset(int64_t num_params, int num_shards) {
  num_params_ = num_params;
  num_shards_ = num_shards;
  data_.assign(static_cast<size_t>(num_params) * num_shards, T(0));
}

template <typename T>
void GradShards<T>::SumInto(std::span<T> grads) const {
  LEMCA_CHECK(static_cast<int64_t>(grads.size()) == num_params_,
              "gradient buffer has " + std::to_string(grads.size()) + " values, shards have " +
                  std::to_string(num_params_));
  // each element's sum runs over the shards in order, whatever thread owns its range.
  constexpr int64_t kRange = 16384;
  const int64_t ranges = (num_params_ + kRange - 1) / kRange;
  tbb::parallel_for(
      tbb::blocked_range<int64_t>(0, ranges, 1),
      [&](const tbb::blocked_range<int64_t>& r) {
        for (int64_t k = r.begin(); k < r.end(); ++k) {
          const int64_t lo = k * kRange, hi = std::min(num_params_, lo + kRange);
          for (int s = 0; s < num_shards_; ++s) {
            const T* src = data_.data() + static_cast<int64_t>(s) * num_params_;
            for (int64_t i = lo; i < hi; ++i) grads[i] += src[i];
          }
        }
      },
      tbb::simple_partitioner());
}

template class GradShards<float>;
template class GradShards<double>;

}  // namespace lemca::nn
