// Fixed-chunk data parallelism: full coverage, ordered reduction, thread-count independence.
#include "engine/nn/parallel.h"

#include <tbb/global_control.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "engine/nn/mlp.h"
#include "engine/nn/two_hot.h"

namespace lemca::nn {
namespace {

TEST_CASE("ForEachChunk covers every row once with a fixed partition", "[nn][parallel]") {
  CHECK(NumChunks(0, 512) == 0);
  CHECK(NumChunks(512, 512) == 1);
  CHECK(NumChunks(513, 512) == 2);
  std::vector<std::atomic<int>> hits(1000);
  std::vector<int> begins(NumChunks(1000, 96), -1);
  ForEachChunk(1000, 96, [&](int c, int begin, int end) {
    begins[c] = begin;
    CHECK(end - begin <= 96);
    for (int r = begin; r < end; ++r) ++hits[r];
  });
  for (const auto& h : hits) CHECK(h == 1);
  for (int c = 0; c < static_cast<int>(begins.size()); ++c) CHECK(begins[c] == 96 * c);
  CHECK_THROWS_AS(ForEachChunk(1000, 96,
                               [](int c, int, int) {
                                 if (c == 3) throw std::runtime_error("chunk 3");
                               }),
                  std::runtime_error);
}

// one critic-style minibatch gradient (two-hot loss) computed chunk-parallel.
std::vector<float> ChunkedGradient(Mlp* net, const std::vector<float>& x,
                                   const std::vector<float>& target, int chunk_rows) {
  const int rows = static_cast<int>(target.size()), in = net->config().in;
  const TwoHot head(31, 10.0);
  const int chunks = NumChunks(rows, chunk_rows);
  std::vector<MlpCache<float>> caches(chunks);
  std::vector<std::vector<float>> logits(chunks), dlogits(chunks);
  GradShards<float> shards;
  shards.Reset(net->num_params(), chunks);
  ForEachChunk(rows, chunk_rows, [&](int c, int begin, int end) {
    const int n = end - begin;
    logits[c].resize(n * 31);
    dlogits[c].resize(n * 31);
    net->Forward(x.data() + begin * in, n, logits[c].data(), &caches[c]);
    head.Loss(logits[c].data(), target.data() + begin, n, 1.0f / rows, dlogits[c].data());
    net->Backward(&caches[c], dlogits[c].data(), nullptr, shards.shard(c));
  });
  net->ZeroGrad();
  shards.SumInto(net->grads());
  return {net->grads().begin(), net->grads().end()};
}

TEST_CASE("chunked gradients do not depend on the thread count", "[nn][parallel]") {
  Rng rng(8, 0);
  Mlp net({.in = 6, .out = 31, .hidden = 32, .depth = 2, .out_gain = 1.0}, &rng);
  const int rows = 1100;
  std::vector<float> x(rows * 6), target(rows);
  for (float& v : x) v = static_cast<float>(rng.Normal());
  for (float& v : target) v = static_cast<float>(50.0 * rng.Normal());

  std::vector<float> one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = ChunkedGradient(&net, x, target, 256);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = ChunkedGradient(&net, x, target, 256);
  }
  CHECK(one == two);
  // and they equal the single-chunk gradient up to float summation order.
  const std::vector<float> whole = ChunkedGradient(&net, x, target, rows);
  double scale = 0.0;
  for (float g : whole) scale = std::max(scale, double(std::abs(g)));
  REQUIRE(scale > 0.0);
  for (size_t i = 0; i < whole.size(); ++i) CHECK(one[i] == Approx(whole[i]).margin(1e-5 * scale));
}

}  // namespace
}  // namespace lemca::nn
