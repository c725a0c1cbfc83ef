// Bulk normal draws (engine/planners/normal_batch.h): moments, tails and the density of a
// standard normal over a million draws, and the same draws from the same stream.
#include "engine/planners/normal_batch.h"

#include <catch2/catch.hpp>
#include <cmath>

using lemca::planners::FillNormals;

TEST_CASE("bulk normal draws are standard normal", "[planners][normal]") {
  const int n = 1 << 20;
  std::vector<float> z(n);
  std::vector<uint64_t> bits;
  lemca::Rng rng(1, 2);
  FillNormals(&rng, n, &bits, z.data());
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0, beyond2 = 0, beyond3 = 0, peak = 0;
  for (float v : z) {
    m1 += v;
    m2 += double(v) * v;
    m3 += double(v) * v * v;
    m4 += double(v) * v * v * v;
    beyond2 += std::abs(v) > 2 ? 1 : 0;
    beyond3 += std::abs(v) > 3 ? 1 : 0;
    peak += std::abs(v) < 0.1 ? 1 : 0;
  }
  // standard errors at n = 2^20: mean 0.001, variance 0.0014, third 0.0024, fourth 0.01.
  CHECK(m1 / n == Approx(0.0).margin(0.005));
  CHECK(m2 / n == Approx(1.0).margin(0.007));
  CHECK(m3 / n == Approx(0.0).margin(0.012));
  CHECK(m4 / n == Approx(3.0).margin(0.05));
  CHECK(beyond2 / n == Approx(0.04550).margin(0.001));
  CHECK(beyond3 / n == Approx(0.00270).margin(0.0003));
  CHECK(peak / n == Approx(0.07966).margin(0.0015));  // P(|z| < 0.1)
  // the same stream gives the same draws; an odd count fills every value.
  lemca::Rng a(9), b(9);
  std::vector<float> x(7, NAN), y(7, NAN);
  FillNormals(&a, 7, &bits, x.data());
  FillNormals(&b, 7, &bits, y.data());
  CHECK(x == y);
  for (float v : x) CHECK(std::isfinite(v));
}
