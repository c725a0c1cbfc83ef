// Layer kernels: forward values against plain loops, backward against finite differences.
#include "engine/nn/layers.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <utility>
#include <vector>

#include "tests/engine/nn/grad_check.h"

namespace lemca::nn {
namespace {

using testing::CheckGradient;
using testing::Dot;
using testing::RandomVector;
using Pair = std::pair<std::vector<double>*, std::vector<double>*>;

TEST_CASE("MatMul and LinearForward match plain loops", "[nn][layers]") {
  Rng rng(1, 0);
  const int n = 7, in = 5, out = 3;
  const auto x = RandomVector(n * in, &rng), w = RandomVector(in * out, &rng),
             b = RandomVector(out, &rng);
  std::vector<double> y(n * out), c(n * out);
  LinearForward(x.data(), w.data(), b.data(), n, in, out, y.data());
  MatMul(x.data(), w.data(), n, in, out, c.data());
  for (int r = 0; r < n; ++r) {
    for (int j = 0; j < out; ++j) {
      double s = 0.0;
      for (int k = 0; k < in; ++k) s += x[r * in + k] * w[k * out + j];
      CHECK(c[r * out + j] == Approx(s).epsilon(1e-12));
      CHECK(y[r * out + j] == Approx(s + b[j]).epsilon(1e-12));
    }
  }
}

TEST_CASE("LinearBackward matches finite differences and accumulates", "[nn][layers]") {
  Rng rng(1, 1);
  const int n = 6, in = 4, out = 3;
  auto x = RandomVector(n * in, &rng), w = RandomVector(in * out, &rng),
       b = RandomVector(out, &rng);
  const auto wy = RandomVector(n * out, &rng);  // objective Σ wy y
  std::vector<double> y(n * out), dx(n * in), dw(in * out, 0.0), db(out, 0.0);
  auto f = [&] {
    LinearForward(x.data(), w.data(), b.data(), n, in, out, y.data());
    return Dot(wy, y);
  };
  LinearBackward(x.data(), w.data(), wy.data(), n, in, out, dx.data(), dw.data(), db.data());
  for (auto [param, grad] : {Pair{&x, &dx}, Pair{&w, &dw}, Pair{&b, &db}}) {
    const auto c = CheckGradient(f, *param, *grad);
    INFO(c.Describe());
    CHECK(c.ok);
  }
  // a second call adds the same parameter gradients again; dx is overwritten, not added.
  const auto dw1 = dw, dx1 = dx;
  LinearBackward(x.data(), w.data(), wy.data(), n, in, out, dx.data(), dw.data(), db.data());
  for (size_t i = 0; i < dw.size(); ++i) CHECK(dw[i] == Approx(2.0 * dw1[i]));
  CHECK(dx == dx1);
  // dx may be skipped (the first layer of a network).
  LinearBackward(x.data(), w.data(), wy.data(), n, in, out, static_cast<double*>(nullptr),
                 dw.data(), db.data());
}

TEST_CASE("SiLU forward values and backward", "[nn][layers]") {
  Rng rng(1, 2);
  const int n = 5, d = 19;  // 19: packets and a scalar tail in every row
  auto z = RandomVector(n * d, &rng, 3.0);
  z[0] = -30.0;  // deep in the tail
  z[1] = 25.0;
  std::vector<float> zf(z.begin(), z.end()), sf(n * d);
  SiluForward(zf.data(), n, d, sf.data());
  for (int i = 0; i < n * d; ++i) {
    const double want = z[i] / (1.0 + std::exp(-z[i]));
    CHECK(sf[i] == Approx(want).epsilon(2e-6).margin(1e-12));
  }
  std::vector<double> s(n * d), dz(n * d);
  const auto ws = RandomVector(n * d, &rng);
  auto f = [&] {
    SiluForward(z.data(), n, d, s.data());
    return Dot(ws, s);
  };
  SiluBackward(z.data(), ws.data(), n, d, dz.data());
  const auto c = CheckGradient(f, z, dz);
  INFO(c.Describe());
  CHECK(c.ok);
}

TEST_CASE("LayerNorm normalises rows and its backward matches finite differences", "[nn][layers]") {
  Rng rng(1, 3);
  const int n = 4, d = 21;
  auto x = RandomVector(n * d, &rng, 2.0);
  for (int j = 0; j < d; ++j) x[d + j] += 5.0;  // an offset row
  std::vector<double> g(d, 1.0), beta(d, 0.0), y(n * d), xhat(n * d), rstd(n);
  LayerNormForward(x.data(), g.data(), beta.data(), n, d, y.data(), xhat.data(), rstd.data());
  for (int r = 0; r < n; ++r) {
    double mean = 0.0, sq = 0.0;
    for (int j = 0; j < d; ++j) mean += y[r * d + j] / d;
    for (int j = 0; j < d; ++j) sq += (y[r * d + j] - mean) * (y[r * d + j] - mean) / d;
    CHECK(mean == Approx(0.0).margin(1e-12));
    CHECK(sq == Approx(1.0).epsilon(1e-4));  // var / (var + eps)
  }
  // inference form (no xhat) gives the same values, in place.
  auto y2 = x;
  LayerNormForward(y2.data(), g.data(), beta.data(), n, d, y2.data(), static_cast<double*>(nullptr),
                   static_cast<double*>(nullptr));
  CHECK(y2 == y);

  g = RandomVector(d, &rng);
  beta = RandomVector(d, &rng);
  const auto wy = RandomVector(n * d, &rng);
  std::vector<double> dx(n * d), dg(d, 0.0), dbeta(d, 0.0);
  auto f = [&] {
    LayerNormForward(x.data(), g.data(), beta.data(), n, d, y.data(), xhat.data(), rstd.data());
    return Dot(wy, y);
  };
  f();
  LayerNormBackward(xhat.data(), rstd.data(), g.data(), wy.data(), n, d, dx.data(), dg.data(),
                    dbeta.data());
  for (auto [param, grad] : {Pair{&x, &dx}, Pair{&g, &dg}, Pair{&beta, &dbeta}}) {
    const auto c = CheckGradient(f, *param, *grad);
    INFO(c.Describe());
    CHECK(c.ok);
  }
}

}  // namespace
}  // namespace lemca::nn
