// GAE against a hand-computed 3-step, 2-env example with a truncation bootstrap and a
// termination (gamma 0.9, lambda 0.5, so gamma*lambda = 0.45).
#include "engine/rl/gae.h"

#include <catch2/catch.hpp>
#include <vector>

#include "engine/rl/minibatch.h"

using Catch::Matchers::WithinAbs;

TEST_CASE("gae bootstraps truncation from the final value and termination from nothing",
          "[rl][gae]") {
  // time-major (t, env): env 0 is truncated at t=1 (final value 3), env 1 terminates at t=0
  // and is truncated at t=2 (final value 10).
  const std::vector<float> rewards = {1, 1,  //
                                      0, 1,  //
                                      2, 1};
  const std::vector<float> values = {0.5, 1,  //
                                     1.0, 2,  //
                                     2.0, 3,  //
                                     4.0, 5};
  const std::vector<float> final_values = {0, 0,  //
                                           3, 0,  //
                                           0, 10};
  const std::vector<uint8_t> terminated = {0, 1, 0, 0, 0, 0};
  const std::vector<uint8_t> truncated = {0, 0, 1, 0, 0, 1};
  lemca::rl::GaeInputs in;
  in.steps = 3;
  in.envs = 2;
  in.gamma = 0.9;
  in.lambda = 0.5;
  in.rewards = rewards.data();
  in.values = values.data();
  in.final_values = final_values.data();
  in.terminated = terminated.data();
  in.truncated = truncated.data();
  std::vector<float> adv(6), ret(6);
  lemca::rl::ComputeGae(in, adv.data(), ret.data());

  // env 0: t=2 d=2+0.9*4-2=3.6 -> A=3.6; t=1 truncated: d=0+0.9*3-1=1.7, no carry -> A=1.7;
  // t=0: d=1+0.9*1-0.5=1.4 -> A=1.4+0.45*1.7=2.165.
  CHECK_THAT(adv[4], WithinAbs(3.6, 1e-6));
  CHECK_THAT(adv[2], WithinAbs(1.7, 1e-6));
  CHECK_THAT(adv[0], WithinAbs(2.165, 1e-6));
  // env 1: t=2 truncated: d=1+0.9*10-3=7; t=1: d=1+0.9*3-2=1.7 -> A=1.7+0.45*7=4.85;
  // t=0 terminated: d=1+0-1=0, no carry -> A=0.
  CHECK_THAT(adv[5], WithinAbs(7.0, 1e-6));
  CHECK_THAT(adv[3], WithinAbs(4.85, 1e-6));
  CHECK_THAT(adv[1], WithinAbs(0.0, 1e-6));
  // returns are advantages plus values.
  for (int i = 0; i < 6; ++i) CHECK_THAT(ret[i], WithinAbs(adv[i] + values[i], 1e-6));
}

TEST_CASE("minibatch permutations are permutations and follow the seed", "[rl]") {
  lemca::Rng a(3, 1), b(3, 1), c(4, 1);
  std::vector<int32_t> pa, pb, pc;
  lemca::rl::Permutation(1000, &a, &pa);
  lemca::rl::Permutation(1000, &b, &pb);
  lemca::rl::Permutation(1000, &c, &pc);
  CHECK(pa == pb);
  CHECK(pa != pc);
  std::vector<int> seen(1000, 0);
  for (int v : pa) ++seen[v];
  for (int s : seen) CHECK(s == 1);
  CHECK(lemca::rl::NumMinibatches(1000, 300) == 3);
  CHECK(lemca::rl::NumMinibatches(100, 300) == 1);
}
