// Softmax, soft-target cross-entropy (monitors) and argmax.
#include "engine/nn/softmax.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "tests/engine/nn/grad_check.h"

namespace lemca::nn {
namespace {

using testing::CheckGradient;
using testing::RandomVector;

TEST_CASE("softmax rows are distributions, also for huge logits", "[nn][softmax]") {
  const std::vector<float> logits{1.0f, 2.0f, 3.0f, 1000.0f, 1000.0f, -1000.0f};
  std::vector<float> p(6);
  Softmax(logits.data(), 2, 3, p.data());
  CHECK(p[0] + p[1] + p[2] == Approx(1.0f));
  CHECK(p[2] / p[1] == Approx(std::exp(1.0f)));
  CHECK(p[3] == 0.5f);
  CHECK(p[4] == 0.5f);
  CHECK(p[5] == 0.0f);
}

TEST_CASE("soft-target cross-entropy: values and gradient", "[nn][softmax]") {
  Rng rng(5, 0);
  const int batch = 4, n = 5;
  auto logits = RandomVector(batch * n, &rng, 2.0);
  // smoothed targets, a one-hot row, and a row that does not sum to one.
  std::vector<double> t(batch * n, 0.0);
  for (int k = 0; k < n; ++k) t[k] = 1.0 / n;
  t[n + 2] = 1.0;
  t[2 * n + 0] = 0.7;
  t[2 * n + 1] = 0.2;
  t[2 * n + 4] = 0.1;
  t[3 * n + 3] = 0.5;
  const double norm = 0.25;
  std::vector<double> d(logits.size()), p(logits.size());
  const double loss = SoftmaxCrossEntropy(logits.data(), t.data(), batch, n, norm, d.data());
  Softmax(logits.data(), batch, n, p.data());
  double want = 0.0;
  for (int i = 0; i < batch * n; ++i) want -= t[i] * std::log(p[i]);
  CHECK(loss == Approx(want * norm));
  auto f = [&] {
    return SoftmaxCrossEntropy(logits.data(), t.data(), batch, n, norm,
                               static_cast<double*>(nullptr));
  };
  const auto c = CheckGradient(f, logits, d);
  INFO(c.Describe());
  CHECK(c.ok);
}

TEST_CASE("argmax picks the first largest logit", "[nn][softmax]") {
  const std::vector<float> logits{0.1f, 0.9f, 0.3f, 2.0f, 2.0f, -1.0f, -3.0f, -2.0f, -5.0f};
  std::vector<int> idx(3);
  Argmax(logits.data(), 3, 3, idx.data());
  CHECK(idx == std::vector<int>{1, 0, 1});
}

}  // namespace
}  // namespace lemca::nn
