// nn benchmarks (SPEC §11): the machine's SGEMM FLOP/s (lemca_nn's own Eigen GEMM, 1 and 2
// threads) and MLP training / inference FLOP/s for the paper's network sizes, each reported as a
// ratio of the GEMM FLOP/s measured in the same run on the same thread count.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <string>
#include <vector>

#include "engine/core/rng.h"
#include "engine/nn/adamw.h"
#include "engine/nn/layers.h"
#include "engine/nn/mlp.h"
#include "engine/nn/parallel.h"
#include "engine/nn/two_hot.h"
#include "tests/bench/bench.h"

namespace lemca::bench {
namespace {

using nn::Mlp;
using nn::MlpCache;

std::vector<float> Random(int64_t n, Rng* rng) {
  std::vector<float> v(n);
  for (float& e : v) e = static_cast<float>(rng->Normal());
  return v;
}

// c = a b with a (m, k), b (k, n), its rows split over `threads` tbb tasks.
double GemmFlops(int m, int k, int n, int threads) {
  Rng rng(1, 0);
  const auto a = Random(int64_t{m} * k, &rng), b = Random(int64_t{k} * n, &rng);
  std::vector<float> c(int64_t{m} * n);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const int reps = std::max(1, static_cast<int>(2e9 / (2.0 * m * k * n)));
  const double s = BestSeconds(5, [&] {
    for (int i = 0; i < reps; ++i) {
      tbb::parallel_for(0, threads, [&](int t) {
        const int r0 = m * t / threads, r1 = m * (t + 1) / threads;
        nn::MatMul(a.data() + int64_t{r0} * k, b.data(), r1 - r0, k, n, c.data() + int64_t{r0} * n);
      });
    }
  });
  return 2.0 * m * k * n * reps / s;
}

std::vector<Result> Gemm() {
  std::vector<Result> out;
  struct Shape {
    int m, k, n;
  };
  for (Shape sh : {Shape{512, 512, 512}, Shape{4096, 256, 256}, Shape{4096, 64, 64}}) {
    Result r;
    r.notes["shape"] =
        std::to_string(sh.m) + "x" + std::to_string(sh.k) + "x" + std::to_string(sh.n);
    r.metrics["gflops_1t"] = GemmFlops(sh.m, sh.k, sh.n, 1) / 1e9;
    r.metrics["gflops_2t"] = GemmFlops(sh.m, sh.k, sh.n, 2) / 1e9;
    r.metrics["scaling_1_to_2"] = r.metrics["gflops_2t"] / r.metrics["gflops_1t"];
    out.push_back(r);
  }
  return out;
}

// GEMM FLOPs of one row's forward + backward: dW and dx per Linear, no dx for the input layer.
double TrainFlopsPerRow(const Mlp& net) {
  const nn::MlpConfig& c = net.config();
  return 3.0 * net.ForwardFlopsPerRow() - 2.0 * c.in * (c.depth > 0 ? c.hidden : c.out);
}

struct NetCase {
  std::string name;
  nn::MlpConfig config;
  int minibatch;
};

// one minibatch update as MSC-PPO runs it: chunked forward, loss gradient, backward, ordered
// shard sum, NAdamW step. The loss is two-hot for 255-wide outputs, else a fixed dy.
std::vector<Result> Train() {
  const std::vector<NetCase> cases{
      {"p2d_actor_3x64", {.in = 24, .out = 4, .hidden = 64, .depth = 3}, 4096},
      {"p2d_critic_3x256", {.in = 8, .out = 255, .hidden = 256, .depth = 3}, 4096},
      {"rfdmc_critic_4x512", {.in = 32, .out = 255, .hidden = 512, .depth = 4}, 1024},
      // the RF-DMC `cpu` budget's nets: an actor on C_h4_n10's 10 rays x 4 steps, the critic
      // on cartpole's 5-wide privileged state, a two-mode monitor.
      {"rfdmc_cpu_actor_3x128", {.in = 40, .out = 2, .hidden = 128, .depth = 3}, 1024},
      {"rfdmc_cpu_critic_3x128", {.in = 5, .out = 255, .hidden = 128, .depth = 3}, 1024},
      {"rfdmc_cpu_monitor_3x64", {.in = 5, .out = 2, .hidden = 64, .depth = 3}, 1024},
  };
  const double gemm_1t = GemmFlops(4096, 256, 256, 1), gemm_2t = GemmFlops(4096, 256, 256, 2);
  std::vector<Result> out;
  for (const NetCase& nc : cases) {
    Rng rng(2, 0);
    Mlp net(nc.config, &rng);
    nn::AdamW opt({}, {}, {net.block()});
    const nn::TwoHot head;
    const int m = nc.minibatch, in = nc.config.in, o = nc.config.out;
    const auto x = Random(int64_t{m} * in, &rng), target = Random(m, &rng);
    const auto dy_fixed = Random(int64_t{m} * o, &rng);
    std::vector<float> y(int64_t{m} * o), dy(int64_t{m} * o);
    const int chunks = nn::NumChunks(m, nn::kChunkRows);
    std::vector<MlpCache<float>> caches(chunks);
    nn::GradShards<float> shards;
    auto step = [&] {
      shards.Reset(net.num_params(), chunks);
      nn::ForEachChunk(m, nn::kChunkRows, [&](int c, int b, int e) {
        net.Forward(x.data() + int64_t{b} * in, e - b, y.data() + int64_t{b} * o, &caches[c]);
        const float* d = dy_fixed.data() + int64_t{b} * o;
        if (o == head.bins()) {
          head.Loss(y.data() + int64_t{b} * o, target.data() + b, e - b, 1.0f / m,
                    dy.data() + int64_t{b} * o);
          d = dy.data() + int64_t{b} * o;
        }
        net.Backward(&caches[c], d, nullptr, shards.shard(c));
      });
      net.ZeroGrad();
      shards.SumInto(net.grads());
      opt.Step({net.block()});
    };
    auto infer = [&] {
      nn::ForEachChunk(m, nn::kChunkRows, [&](int, int b, int e) {
        net.Forward(x.data() + int64_t{b} * in, e - b, y.data() + int64_t{b} * o, nullptr);
      });
    };
    Result r;
    r.notes["net"] = nc.name;
    r.metrics["minibatch"] = m;
    r.metrics["params"] = static_cast<double>(net.num_params());
    for (int threads : {1, 2}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      const int reps = 20;
      const double ts = BestSeconds(3,
                                    [&] {
                                      for (int i = 0; i < reps; ++i) step();
                                    }) /
                        reps;
      const double ti = BestSeconds(3,
                                    [&] {
                                      for (int i = 0; i < reps; ++i) infer();
                                    }) /
                        reps;
      const std::string t = std::to_string(threads) + "t";
      const double train = TrainFlopsPerRow(net) * m / ts, fwd = net.ForwardFlopsPerRow() * m / ti;
      const double gemm = threads == 1 ? gemm_1t : gemm_2t;
      r.metrics["update_ms_" + t] = 1e3 * ts;
      r.metrics["train_gflops_" + t] = train / 1e9;
      r.metrics["train_vs_gemm_" + t] = train / gemm;
      r.metrics["infer_gflops_" + t] = fwd / 1e9;
      r.metrics["infer_vs_gemm_" + t] = fwd / gemm;
    }
    r.metrics["gemm_gflops_1t"] = gemm_1t / 1e9;
    r.metrics["gemm_gflops_2t"] = gemm_2t / 1e9;
    r.notes["what"] = "update = fwd+loss+bwd+shard sum+nadamw; flops count gemms only";
    out.push_back(r);
  }
  return out;
}

BenchRegistrar gemm("nn/sgemm", Gemm);
BenchRegistrar train("nn/mlp_train", Train);

}  // namespace
}  // namespace lemca::bench
