// Data-parallel training on the CPU: a minibatch is cut into fixed row chunks, each chunk runs
// forward, loss and backward on its own (a TBB task, single-threaded Eigen inside) into its own
// gradient shard, and the shards are summed in chunk order. The partition depends only on
// (rows, chunk_rows), never on the thread count, so gradients are bit-identical on 1 or many
// threads. Typical use (a critic step):
//
//   shards.Reset(critic.num_params(), NumChunks(m, kChunkRows));
//   ForEachChunk(m, kChunkRows, [&](int c, int begin, int end) {
//     critic.Forward(x + begin * in, end - begin, logits[c], &caches[c]);
//     loss[c] = two_hot.Loss(logits[c], target + begin, end - begin, 1.f / m, dlogits[c]);
//     critic.Backward(&caches[c], dlogits[c], nullptr, shards.shard(c));
//   });
//   shards.SumInto(critic.grads());
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace lemca::nn {

// Rows per chunk that keeps the GEMMs efficient and 2 cores busy at minibatch 1024..4096.
inline constexpr int kChunkRows = 512;

// Number of chunks of at most chunk_rows rows covering rows rows (0 when rows is 0).
inline int NumChunks(int rows, int chunk_rows) {
  return rows <= 0 ? 0 : (rows + chunk_rows - 1) / chunk_rows;
}

// Calls fn(chunk, begin, end) for chunk c = [c chunk_rows, min(rows, (c + 1) chunk_rows)),
// chunks in parallel under the current TBB arena; exceptions propagate to the caller.
void ForEachChunk(int rows, int chunk_rows, const std::function<void(int, int, int)>& fn);

// Per-chunk gradient buffers summed in a fixed order.
template <typename T>
class GradShards {
 public:
  // Sizes num_shards buffers of num_params and zeroes them (keeps capacity).
  void Reset(int64_t num_params, int num_shards);
  T* shard(int i) { return data_.data() + static_cast<int64_t>(i) * num_params_; }
  int num_shards() const { return num_shards_; }
  // grads += shard 0 + shard 1 + ... (left to right), parallel over parameter ranges.
  void SumInto(std::span<T> grads) const;

 private:
  int64_t num_params_ = 0;
  int num_shards_ = 0;
  std::vector<T> data_;  // (num_shards, num_params)
};

}  // namespace lemca::nn
