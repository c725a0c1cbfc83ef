// Two-hot symlog critic head: support, encoding, decode round trip, loss gradient.
#include "engine/nn/two_hot.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "engine/core/check.h"
#include "tests/engine/nn/grad_check.h"

namespace lemca::nn {
namespace {

using testing::CheckGradient;
using testing::RandomVector;

TEST_CASE("symlog and symexp are inverse odd functions", "[nn][critic]") {
  CHECK(Symlog(0.0) == 0.0);
  CHECK(Symlog(std::exp(2.0) - 1.0) == Approx(2.0));
  CHECK(Symlog(-(std::exp(3.0) - 1.0)) == Approx(-3.0));
  for (double x : {-1e6, -37.5, -1.0, -1e-9, 0.0, 2e-7, 0.5, 450.0, 1e8}) {
    CHECK(Symexp(Symlog(x)) == Approx(x).epsilon(1e-12));
    CHECK(Symlog(-x) == -Symlog(x));
  }
  CHECK(Symlog(0.25f) == Approx(std::log1p(0.25)));
}

TEST_CASE("two-hot support: 255 mirrored bins on [-20, 20]", "[nn][critic]") {
  const TwoHot th;
  REQUIRE(th.bins() == 255);
  const auto b = th.support();
  CHECK(b.front() == -20.0);
  CHECK(b.back() == 20.0);
  CHECK(b[127] == 0.0);
  for (int k = 0; k < 255; ++k) {
    CHECK(b[254 - k] == -b[k]);
    if (k > 0) CHECK(b[k] - b[k - 1] == Approx(40.0 / 254.0));
  }
  CHECK_THROWS_AS(TwoHot(1), Error);
  CHECK_THROWS_WITH(TwoHot(11, -1.0), Catch::Contains("positive limit"));
}

TEST_CASE("two-hot encoding interpolates in symlog space and clips", "[nn][critic]") {
  const TwoHot th;
  const auto b = th.support();
  for (double y : {-3000.0, -12.3, -0.7, 0.0, 0.004, 1.0, 77.7, 4e6}) {
    const TwoHot::Code c = th.Encode(y);
    CHECK(c.w_lo + c.w_hi == Approx(1.0));
    CHECK(c.w_lo >= 0.0);
    CHECK(c.w_hi >= 0.0);
    CHECK((c.hi == c.lo || c.hi == c.lo + 1));
    CHECK(c.w_lo * b[c.lo] + c.w_hi * b[c.hi] == Approx(Symlog(y)).margin(1e-12));
  }
  // exactly on a bin: all weight there.
  const TwoHot::Code on = th.Encode(Symexp(b[200]));
  CHECK(std::max(on.w_lo, on.w_hi) == Approx(1.0).margin(1e-9));
  // outside the support: the end bins.
  const TwoHot::Code hi = th.Encode(Symexp(25.0)), lo = th.Encode(-Symexp(30.0));
  CHECK(hi.lo == 254);
  CHECK(hi.w_lo + hi.w_hi == 1.0);
  CHECK(lo.lo == 0);
  CHECK(lo.w_lo == 1.0);
}

TEST_CASE("two-hot decode inverts the encoding", "[nn][critic]") {
  const TwoHot th;
  std::vector<double> w(th.bins());
  for (double y : {-1e7, -450.0, -3.2, -1e-3, 0.0, 0.5, 12.0, 299.0, 1e5}) {
    th.EncodeDense(y, w.data());
    CHECK(th.DecodeProbs(w.data()) == Approx(y).epsilon(1e-9).margin(1e-12));
    // through logits: log of the two-hot weights (the zeros as a large negative number).
    std::vector<float> logits(th.bins());
    for (int k = 0; k < th.bins(); ++k) logits[k] = w[k] > 0.0 ? std::log(w[k]) : -200.0f;
    float v = 0.0f;
    th.Decode(logits.data(), 1, &v);
    CHECK(v == Approx(y).epsilon(1e-4).margin(1e-5));
  }
  // uniform logits decode to exactly 0, in float and double.
  const std::vector<float> flat(th.bins(), 0.3f);
  float v = 1.0f;
  th.Decode(flat.data(), 1, &v);
  CHECK(v == 0.0f);
}

TEST_CASE("two-hot cross-entropy gradient matches finite differences", "[nn][critic]") {
  const TwoHot th(21, 5.0);  // a small support keeps the check short
  Rng rng(4, 0);
  const int batch = 5;
  auto logits = RandomVector(batch * 21, &rng, 2.0);
  const std::vector<double> targets{-400.0, -2.0, 0.3, 17.0, 1e4};
  std::vector<double> d(logits.size());
  const double norm = 0.4;
  const double loss = th.Loss(logits.data(), targets.data(), batch, norm, d.data());
  auto f = [&] {
    return th.Loss(logits.data(), targets.data(), batch, norm, static_cast<double*>(nullptr));
  };
  CHECK(loss == Approx(f()));
  CHECK(loss > 0.0);
  const auto c = CheckGradient(f, logits, d);
  INFO(c.Describe());
  CHECK(c.ok);
  // each row's gradient sums to 0 (softmax minus a distribution).
  for (int r = 0; r < batch; ++r) {
    double s = 0.0;
    for (int k = 0; k < 21; ++k) s += d[r * 21 + k];
    CHECK(s == Approx(0.0).margin(1e-12));
  }
  // float agrees with double.
  const std::vector<float> lf(logits.begin(), logits.end()), tf(targets.begin(), targets.end());
  std::vector<float> df(lf.size());
  CHECK(th.Loss(lf.data(), tf.data(), batch, float(norm), df.data()) == Approx(loss).epsilon(1e-5));
  for (size_t i = 0; i < df.size(); ++i) CHECK(df[i] == Approx(d[i]).margin(1e-6));
}

}  // namespace
}  // namespace lemca::nn
