// Running observation statistics: merged batches equal one-shot statistics; normalisation.
#include "engine/nn/running_norm.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "engine/core/check.h"
#include "engine/core/rng.h"

namespace lemca::nn {
namespace {

std::vector<float> Data(int rows, int dim, Rng* rng) {
  std::vector<float> x(rows * dim);
  for (int r = 0; r < rows; ++r)
    for (int j = 0; j < dim; ++j)
      x[r * dim + j] = static_cast<float>(3.0 * j + (j + 1) * rng->Normal());
  return x;
}

TEST_CASE("running norm: batches and merges equal the one-shot statistics", "[nn][norm]") {
  Rng rng(7, 0);
  const int dim = 3, rows = 1000;
  const auto x = Data(rows, dim, &rng);
  // one-shot moments in double.
  std::vector<double> mean(dim, 0.0), var(dim, 0.0);
  for (int r = 0; r < rows; ++r)
    for (int j = 0; j < dim; ++j) mean[j] += x[r * dim + j] / double(rows);
  for (int r = 0; r < rows; ++r)
    for (int j = 0; j < dim; ++j) var[j] += std::pow(x[r * dim + j] - mean[j], 2) / rows;

  RunningNorm one(dim), pieces(dim), left(dim), right(dim);
  one.Update(x.data(), rows);
  for (int begin = 0; begin < rows; begin += 137) {
    pieces.Update(x.data() + begin * dim, std::min(137, rows - begin));
  }
  left.Update(x.data(), 300);
  right.Update(x.data() + 300 * dim, rows - 300);
  left.Merge(right);
  for (const RunningNorm* n : {&one, &pieces, &left}) {
    CHECK(n->count() == rows);
    for (int j = 0; j < dim; ++j) {
      CHECK(n->mean()[j] == Approx(mean[j]).epsilon(1e-12));
      CHECK(n->var()[j] == Approx(var[j]).epsilon(1e-10));
    }
  }
  RunningNorm wrong(dim + 1);
  CHECK_THROWS_AS(one.Merge(wrong), Error);
}

TEST_CASE("running norm: normalise, clip, identity before data, restore", "[nn][norm]") {
  RunningNorm norm(2, 5.0);
  const std::vector<float> probe{1.5f, -40.0f};
  std::vector<float> y(2);
  norm.Normalize(probe.data(), 1, y.data());
  CHECK(y[0] == Approx(1.5f));
  CHECK(y[1] == -5.0f);                                // clipped
  const std::vector<float> x{1.0f, 0.0f, 3.0f, 0.0f};  // feature 1 always 0 (zero padding)
  norm.Update(x.data(), 2);
  CHECK(norm.mean()[0] == 2.0);
  CHECK(norm.var()[0] == 1.0);
  norm.Normalize(x.data(), 2, y.data());
  CHECK(y[0] == Approx(-1.0f));
  CHECK(y[1] == 0.0f);  // a constant zero feature stays 0
  std::vector<float> z = x;
  norm.Normalize(z.data(), 2, z.data());  // in place
  CHECK(z[2] == Approx(1.0f));

  RunningNorm restored(2, 5.0);
  const std::vector<double> var = norm.var();
  restored.Load(norm.mean(), var, norm.count());
  restored.Update(x.data(), 2);
  norm.Update(x.data(), 2);
  CHECK(restored.mean()[0] == norm.mean()[0]);
  CHECK(restored.var()[0] == Approx(norm.var()[0]));
  CHECK_THROWS_WITH(restored.Load(norm.mean(), std::vector<double>{1.0}, 2.0),
                    Catch::Contains("expected 2"));
}

}  // namespace
}  // namespace lemca::nn

TEST_CASE("running norm: winsorized statistics keep the scale of the ordinary readings",
          "[nn][norm]") {
  // a range sensor's feature: N(0.3, 0.01²) readings, 3 % of them spurious at 1.0.
  lemca::Rng rng(11, 0);
  const int n = 20000;
  std::vector<float> x(n);
  for (float& v : x)
    v = rng.Uniform() < 0.03 ? 1.0f : static_cast<float>(0.3 + 0.01 * rng.Normal());
  lemca::nn::RunningNorm plain(1), robust(1, lemca::nn::RunningNorm::kClip, 3.0);
  for (int b = 0; b < 4; ++b) {
    plain.Update(x.data() + b * (n / 4), n / 4);
    robust.Update(x.data() + b * (n / 4), n / 4);
  }
  // the plain std is the outliers' (~0.12); the winsorized one stays within 20 % of 0.01.
  CHECK(std::sqrt(plain.var()[0]) > 0.1);
  CHECK(std::sqrt(robust.var()[0]) > 0.009);
  CHECK(std::sqrt(robust.var()[0]) < 0.012);
  CHECK(std::abs(robust.mean()[0] - 0.3) < 0.002);
  // the outliers still come through, clipped, and the readings are spread over unit scale.
  float y[2];
  const float in[2] = {1.0f, 0.31f};
  robust.Normalize(in, 2, y);
  CHECK(y[0] == static_cast<float>(lemca::nn::RunningNorm::kClip));
  CHECK(std::abs(y[1] - 1.0f) < 0.25f);
  CHECK_THROWS_WITH(lemca::nn::RunningNorm(1, 10.0, -1.0), Catch::Contains("winsor >= 0"));
}
