// MLP layout, initialisation, forward paths and full backward against finite differences.
#include "engine/nn/mlp.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "engine/core/check.h"
#include "tests/engine/nn/grad_check.h"

namespace lemca::nn {
namespace {

using testing::CheckGradient;
using testing::Dot;
using testing::RandomVector;

TEST_CASE("MLP layout tiles the flat buffer with tagged slices", "[nn][mlp]") {
  Rng rng(2, 0);
  const MlpConfig config{.in = 3, .out = 5, .hidden = 8, .depth = 3};
  Mlp net(config, &rng);
  // (3·8 + 8 + 8 + 8) + 2 (8·8 + 8 + 8 + 8) + (8·5 + 5)
  CHECK(net.num_params() == 48 + 2 * 88 + 45);
  CHECK(net.grads().size() == net.params().size());
  int64_t next = 0;
  int weights = 0;
  for (const ParamSlice& s : net.slices()) {
    CHECK(s.offset == next);
    next += s.size();
    if (s.kind == ParamKind::kWeight) ++weights;
  }
  CHECK(next == net.num_params());
  CHECK(weights == 4);
  CHECK(net.slices().front().name == "hidden0.weight");
  CHECK(net.output_bias().name == "out.bias");
  CHECK(net.output_bias().size() == 5);
  CHECK(net.ForwardFlopsPerRow() == 2 * (3 * 8 + 8 * 8 + 8 * 8 + 8 * 5));

  const MlpConfig plain{.in = 3, .out = 5, .hidden = 8, .depth = 2, .layer_norm = false};
  CHECK(Mlp(plain, &rng).num_params() == (24 + 8) + (64 + 8) + (40 + 5));
}

TEST_CASE("MLP init: orthogonal weights, unit scales, seeded", "[nn][mlp]") {
  const MlpConfig config{.in = 4, .out = 3, .hidden = 16, .depth = 2, .out_gain = 0.5};
  Rng rng(2, 1);
  const Mlp net(config, &rng);
  auto params = net.params();
  for (const ParamSlice& s : net.slices()) {
    if (s.kind == ParamKind::kWeight) {
      const double gain = s.name == "out.weight" ? 0.5 : std::sqrt(2.0);
      // the narrow side is orthonormal: WᵀW (cols ≤ rows) or WWᵀ, times gain².
      const bool tall = s.rows >= s.cols;
      const int k = tall ? s.cols : s.rows, len = tall ? s.rows : s.cols;
      for (int a = 0; a < k; ++a) {
        for (int b = 0; b < k; ++b) {
          double dot = 0.0;
          for (int i = 0; i < len; ++i) {
            const int64_t ia = tall ? i * s.cols + a : a * s.cols + i;
            const int64_t ib = tall ? i * s.cols + b : b * s.cols + i;
            dot += params[s.offset + ia] * params[s.offset + ib];
          }
          CHECK(dot == Approx(a == b ? gain * gain : 0.0).margin(1e-5));
        }
      }
    } else {
      const float want = s.kind == ParamKind::kNormScale ? 1.0f : 0.0f;
      for (int64_t i = 0; i < s.size(); ++i) CHECK(params[s.offset + i] == want);
    }
  }
  Rng same(2, 1), other(2, 2);
  CHECK(Mlp(config, &same).params()[0] == params[0]);
  const Mlp b(config, &other);
  CHECK(std::vector<float>(b.params().begin(), b.params().end()) !=
        std::vector<float>(params.begin(), params.end()));
  // a zero output gain zeroes the output weights (e.g. a critic's logits start uniform).
  MlpConfig zero = config;
  zero.out_gain = 0.0;
  const Mlp z(zero, &rng);
  const ParamSlice& ow = z.slices()[z.slices().size() - 2];
  for (int64_t i = 0; i < ow.size(); ++i) CHECK(z.params()[ow.offset + i] == 0.0f);
}

TEST_CASE("MLP config errors name the field", "[nn][mlp]") {
  Rng rng(2, 3);
  CHECK_THROWS_WITH(Mlp(MlpConfig{.in = 0, .out = 2}, &rng), Catch::Contains("in must be"));
  CHECK_THROWS_WITH(Mlp(MlpConfig{.in = 2, .out = 0}, &rng), Catch::Contains("out must be"));
  CHECK_THROWS_WITH(Mlp(MlpConfig{.in = 2, .out = 2, .hidden = 0}, &rng),
                    Catch::Contains("hidden must be"));
  CHECK_THROWS_AS(Mlp(MlpConfig{.in = 2, .out = 2, .depth = -1}, &rng), Error);
}

void CheckMlpGradient(const MlpConfig& config, int batch) {
  Rng rng(2, 4);
  BasicMlp<double> net(config, &rng);
  // random biases, scales and shifts, so no gradient term is trivially zero.
  for (const ParamSlice& s : net.slices()) {
    if (s.kind == ParamKind::kWeight) continue;
    for (int64_t i = 0; i < s.size(); ++i) net.params()[s.offset + i] += 0.5 * rng.Normal();
  }
  auto x = RandomVector(int64_t{batch} * config.in, &rng);
  const auto wy = RandomVector(int64_t{batch} * config.out, &rng);
  std::vector<double> y(wy.size()), dx(x.size());
  MlpCache<double> cache;
  net.Forward(x.data(), batch, y.data(), &cache);
  net.ZeroGrad();
  net.Backward(&cache, wy.data(), dx.data());
  auto f = [&] {
    net.Forward(x.data(), batch, y.data(), nullptr);
    return Dot(wy, y);
  };
  const std::vector<double> grads(net.grads().begin(), net.grads().end());
  const auto cp = CheckGradient(f, net.params(), grads);
  INFO("params " << cp.Describe());
  CHECK(cp.ok);
  const auto cx = CheckGradient(f, x, dx);
  INFO("input " << cx.Describe());
  CHECK(cx.ok);
}

TEST_CASE("MLP backward matches finite differences", "[nn][mlp]") {
  SECTION("layer norm") { CheckMlpGradient({.in = 3, .out = 4, .hidden = 6, .depth = 2}, 5); }
  SECTION("no layer norm") {
    CheckMlpGradient({.in = 3, .out = 2, .hidden = 5, .depth = 3, .layer_norm = false}, 4);
  }
  SECTION("depth 0") { CheckMlpGradient({.in = 4, .out = 3, .depth = 0}, 3); }
  SECTION("wide input") { CheckMlpGradient({.in = 9, .out = 2, .hidden = 4, .depth = 1}, 6); }
}

TEST_CASE("float MLP gradients agree with the double MLP", "[nn][mlp]") {
  const MlpConfig config{.in = 10, .out = 7, .hidden = 32, .depth = 3, .out_gain = 1.0};
  Rng rng(2, 5);
  Mlp fnet(config, &rng);
  BasicMlp<double> dnet(config, &rng);
  for (int64_t i = 0; i < fnet.num_params(); ++i) dnet.params()[i] = fnet.params()[i];
  const int batch = 33;
  const auto xd = RandomVector(batch * config.in, &rng),
             wd = RandomVector(batch * config.out, &rng);
  const std::vector<float> xf(xd.begin(), xd.end()), wf(wd.begin(), wd.end());
  std::vector<float> yf(batch * config.out), dxf(xf.size());
  std::vector<double> yd(batch * config.out), dxd(xd.size());
  MlpCache<float> cf;
  MlpCache<double> cd;
  fnet.Forward(xf.data(), batch, yf.data(), &cf);
  dnet.Forward(xd.data(), batch, yd.data(), &cd);
  fnet.Backward(&cf, wf.data(), dxf.data());
  dnet.Backward(&cd, wd.data(), dxd.data());
  for (size_t i = 0; i < yd.size(); ++i) CHECK(yf[i] == Approx(yd[i]).margin(1e-4));
  double scale = 0.0;
  for (double g : dnet.grads()) scale = std::max(scale, std::abs(g));
  for (int64_t i = 0; i < fnet.num_params(); ++i) {
    CHECK(fnet.grads()[i] == Approx(dnet.grads()[i]).epsilon(1e-3).margin(1e-4 * scale));
  }
  for (size_t i = 0; i < dxd.size(); ++i)
    CHECK(dxf[i] == Approx(dxd[i]).epsilon(1e-3).margin(1e-4));
}

TEST_CASE("MLP forward: bit-identical across paths and buffer addresses", "[nn][mlp]") {
  const MlpConfig config{.in = 5, .out = 4, .hidden = 64, .depth = 3};
  Rng rng(2, 6);
  Mlp net(config, &rng);
  for (int batch : {1, 3, 50}) {
    const auto xd = RandomVector(batch * config.in, &rng);
    // the same input at two offsets (64-byte packets see different alignments).
    std::vector<float> x1(xd.begin(), xd.end()), x2(xd.size() + 3);
    std::copy(x1.begin(), x1.end(), x2.begin() + 3);
    std::vector<float> a(batch * config.out), b(batch * config.out + 1), c(batch * config.out);
    MlpCache<float> cache;
    net.Forward(x1.data(), batch, a.data(), &cache);
    net.Forward(x2.data() + 3, batch, b.data() + 1, nullptr);
    net.Forward(x2.data() + 3, batch, c.data(), &cache);
    CHECK(a == std::vector<float>(b.begin() + 1, b.end()));
    CHECK(a == c);
  }
  // a row's value may change in the last bits with the batch size (GEMM kernels differ by
  // row count), never by more.
  const int batch = 50;
  const auto xd = RandomVector(batch * config.in, &rng);
  const std::vector<float> x(xd.begin(), xd.end());
  std::vector<float> a(batch * config.out), b(7 * config.out);
  net.Forward(x.data(), batch, a.data(), nullptr);
  net.Forward(x.data(), 7, b.data(), nullptr);
  for (size_t i = 0; i < b.size(); ++i) CHECK(b[i] == Approx(a[i]).epsilon(1e-5).margin(1e-7));
  // an empty batch is a no-op.
  MlpCache<float> cache;
  net.Forward(x.data(), 0, a.data(), &cache);
  net.Backward(&cache, a.data(), nullptr);
}

}  // namespace
}  // namespace lemca::nn
