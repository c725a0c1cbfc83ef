// Temporal label smoothing (paper Algorithm 2) against hand values.
#include "engine/rl/label_smoothing.h"

#include <catch2/catch.hpp>
#include <vector>

using Catch::Matchers::WithinAbs;

namespace {

// g(1)=exp(-0.5/0.81), g(2)=exp(-2/0.81), g(3)=exp(-4.5/0.81).
constexpr double kG1 = 0.5394075;
constexpr double kG2 = 0.0846580;
constexpr double kG3 = 0.0038659;

std::vector<float> Smooth(const std::vector<int32_t>& labels, const std::vector<uint8_t>& ends) {
  lemca::rl::SmoothingInputs in;
  in.steps = static_cast<int>(labels.size());
  in.envs = 1;
  in.num_modes = 2;
  in.labels = labels.data();
  in.episode_end = ends.data();
  std::vector<float> out(labels.size() * 2);
  lemca::rl::SmoothModeLabels(in, lemca::rl::GaussianKernel(7, 0.9), out.data());
  return out;
}

}  // namespace

TEST_CASE("the smoothing kernel is the paper's gaussian over linspace(-3, 3, 7)", "[rl]") {
  const auto g = lemca::rl::GaussianKernel(7, 0.9);
  REQUIRE(g.size() == 7);
  const double expect[7] = {kG3, kG2, kG1, 1.0, kG1, kG2, kG3};
  for (int i = 0; i < 7; ++i) CHECK_THAT(g[i], WithinAbs(expect[i], 1e-6));
}

TEST_CASE("a two-mode switch is blended over +-3 steps and renormalised", "[rl]") {
  // labels 0 0 0 0 1 1 1 1, one episode.
  const auto y = Smooth({0, 0, 0, 0, 1, 1, 1, 1}, {0, 0, 0, 0, 0, 0, 0, 0});
  // t=0: every neighbour inside the window is mode 0 -> [1, 0].
  CHECK_THAT(y[0], WithinAbs(1.0, 1e-6));
  CHECK_THAT(y[1], WithinAbs(0.0, 1e-6));
  // t=2: mode 0 gets g2+g1+1+g1 (t=0..3), mode 1 gets g2+g3 (t=4, 5).
  const double m0 = kG2 + kG1 + 1 + kG1, m1 = kG2 + kG3;
  CHECK_THAT(y[2 * 2 + 1], WithinAbs(m1 / (m0 + m1), 1e-6));
  // t=3, the last step before the switch: mode 1 gets g1+g2+g3, mode 0 gets 1+g1+g2+g3.
  const double n0 = 1 + kG1 + kG2 + kG3, n1 = kG1 + kG2 + kG3;
  CHECK_THAT(y[3 * 2 + 0], WithinAbs(n0 / (n0 + n1), 1e-6));
  CHECK_THAT(y[3 * 2 + 1], WithinAbs(n1 / (n0 + n1), 1e-6));
  // symmetric: t=4 mirrors t=3.
  CHECK_THAT(y[4 * 2 + 1], WithinAbs(n0 / (n0 + n1), 1e-6));
  // every row is a distribution.
  for (int t = 0; t < 8; ++t) CHECK_THAT(y[t * 2] + y[t * 2 + 1], WithinAbs(1.0, 1e-6));
}

TEST_CASE("labels do not leak across an episode end, unlabelled rows are empty", "[rl]") {
  // episode ends after t=1; the new episode starts in mode 1.
  const auto y = Smooth({0, 0, 1, 1}, {0, 1, 0, 0});
  CHECK_THAT(y[1 * 2 + 0], WithinAbs(1.0, 1e-6));
  CHECK_THAT(y[2 * 2 + 1], WithinAbs(1.0, 1e-6));
  // an unlabelled row neither receives nor gives mass.
  const auto z = Smooth({0, -1, 1, 1}, {0, 0, 0, 0});
  CHECK(z[1 * 2 + 0] == 0.0f);
  CHECK(z[1 * 2 + 1] == 0.0f);
  // t=0: mode 0 gets 1, mode 1 gets g2 (t=2) + g3 (t=3).
  CHECK_THAT(z[1], WithinAbs((kG2 + kG3) / (1 + kG2 + kG3), 1e-6));
}
