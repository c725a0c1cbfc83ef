// The phasic update on hand-built batches: a mode without rows keeps its actor, a non-finite
// value target is reported, and the per-stage learning-rate clock.
#include "engine/rl/learner.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/rl/budget.h"
#include "engine/rl/policy.h"
#include "engine/rl/rollout.h"
#include "engine/rl/schedule.h"
#include "tasks/task_registry.h"

using Catch::Matchers::WithinAbs;

namespace {

// S x E rows of random observations in mode `mode`, with a consistent log-prob.
lemca::rl::Rollout Batch(const lemca::rl::MscPolicy& policy, int mode) {
  const auto& shape = policy.shape();
  lemca::rl::Rollout r;
  r.steps = 4;
  r.envs = 128;
  r.obs_dim = policy.net_obs_dim();
  r.raw_dim = shape.obs_dim;
  r.act_dim = shape.act_dim;
  r.priv_dim = shape.priv_dim;
  const size_t n = r.rows();
  lemca::Rng rng(5, 6);
  r.obs.resize(n * r.obs_dim);
  for (auto& v : r.obs) v = static_cast<float>(rng.Normal());
  r.priv.resize(n * r.priv_dim);
  for (auto& v : r.priv) v = static_cast<float>(rng.Normal());
  r.modes.assign(n, mode);
  r.u.resize(n * r.act_dim);
  r.actions.resize(n * r.act_dim);
  r.logp.resize(n);
  r.monitor_actions.resize(policy.has_monitors() ? n * r.act_dim : 0);
  std::vector<lemca::Rng> rngs;
  for (size_t i = 0; i < n; ++i) rngs.emplace_back(7, i);
  policy.Act(r.obs.data(), r.modes.data(), static_cast<int>(n), rngs.data(), r.u.data(),
             r.actions.data(), r.logp.data(),
             r.monitor_actions.empty() ? nullptr : r.monitor_actions.data());
  r.advantages.resize(n);
  r.returns.resize(n);
  for (size_t i = 0; i < n; ++i) {
    r.advantages[i] = static_cast<float>(rng.Normal());
    r.returns[i] = static_cast<float>(10.0 * rng.Uniform());
  }
  r.next_modes.assign(n, mode);
  r.delta_next.assign(n, mode);
  return r;
}

lemca::rl::Budget SmallBudget() {
  lemca::rl::Budget b = lemca::rl::LoadBudget(lemca::TaskDir("point-to-disk"), "smoke");
  b.minibatch = 128;
  return b;
}

}  // namespace

TEST_CASE("only the actors of modes present in a minibatch are updated", "[rl][learner]") {
  const lemca::rl::Budget b = SmallBudget();
  lemca::rl::MscPolicy policy({2, 6, 2, 3}, b, 1);
  const lemca::rl::MscPolicy before = policy;
  lemca::rl::Learner learner(&policy, b);
  learner.BeginStage(512, 512, 1);
  lemca::Rng rng(1);
  const auto stats = learner.UpdatePpo(Batch(policy, 0), &rng);
  REQUIRE(stats.finite);
  CHECK(std::isfinite(stats.value_loss));
  CHECK(std::isfinite(stats.policy_loss));
  auto same = [](const lemca::nn::Mlp& a, const lemca::nn::Mlp& c) {
    return std::equal(a.params().begin(), a.params().end(), c.params().begin());
  };
  CHECK_FALSE(same(policy.actors()[0], before.actors()[0]));
  CHECK(same(policy.actors()[1], before.actors()[1]));
  CHECK_FALSE(same(policy.critic(), before.critic()));
  CHECK(same(policy.monitors()[0], before.monitors()[0]));  // stage II only
}

TEST_CASE("monitors learn their own mode's rows toward the smoothed targets", "[rl][learner]") {
  const lemca::rl::Budget b = SmallBudget();
  lemca::rl::MscPolicy policy({2, 6, 2, 3}, b, 1);
  const lemca::rl::MscPolicy before = policy;
  lemca::rl::Learner learner(&policy, b);
  learner.BeginStage(512, 512, 1);
  lemca::Rng rng(1);
  auto batch = Batch(policy, 1);
  std::vector<float> targets(batch.rows() * 2, 0.0f);
  for (int64_t i = 0; i < batch.rows(); ++i) targets[i * 2 + 0] = 1.0f;  // always switch to 0
  lemca::rl::MonitorData data;
  data.Append(policy, batch, targets);
  std::vector<int32_t> all(batch.rows());
  for (int32_t i = 0; i < static_cast<int32_t>(all.size()); ++i) all[i] = i;
  auto picks_zero = [&] {
    std::vector<int32_t> next(batch.rows());
    policy.NextModes(batch.obs.data(), batch.monitor_actions.data(), nullptr, batch.modes.data(),
                     static_cast<int>(batch.rows()), next.data());
    return std::count(next.begin(), next.end(), 0) / static_cast<double>(next.size());
  };
  const double untrained = picks_zero();
  double first = 0.0, last = 0.0;
  for (int k = 0; k < 20; ++k) {
    const auto s = learner.UpdateMonitors(data, all, &rng);
    REQUIRE(s.finite);
    if (k == 0) first = s.monitor_loss;
    last = s.monitor_loss;
  }
  CHECK(last < 0.5 * first);
  CHECK(std::equal(policy.monitors()[0].params().begin(), policy.monitors()[0].params().end(),
                   before.monitors()[0].params().begin()));
  CHECK(untrained < 0.9);
  CHECK(picks_zero() > 0.95);
}

TEST_CASE("a non-finite value target is reported as a critic NaN", "[rl][learner]") {
  const lemca::rl::Budget b = SmallBudget();
  lemca::rl::MscPolicy policy({1, 6, 2, 3}, b, 1);
  lemca::rl::Learner learner(&policy, b);
  learner.BeginStage(512, 512, 1);
  lemca::Rng rng(1);
  auto batch = Batch(policy, 0);
  batch.returns[17] = std::numeric_limits<float>::quiet_NaN();
  const auto stats = learner.UpdatePpo(batch, &rng);
  CHECK_FALSE(stats.finite);
  CHECK(std::string(stats.bad) == "critic loss");
}

TEST_CASE("each stage warms up, holds, and cools off over its last steps", "[rl][schedule]") {
  lemca::rl::MscPolicy policy({1, 2, 1, 1}, SmallBudget(), 1);
  lemca::nn::AdamConfig config;
  lemca::rl::StagedOptimizer opt(config, 10, 10, policy.critic().block());
  opt.BeginStage(100);
  CHECK_THAT(opt.Factor(0), WithinAbs(0.1, 1e-12));
  CHECK_THAT(opt.Factor(9), WithinAbs(1.0, 1e-12));
  CHECK_THAT(opt.Factor(50), WithinAbs(1.0, 1e-12));
  CHECK_THAT(opt.Factor(89), WithinAbs(1.0, 1e-12));
  // the cosine over the last 10 ticks runs one tick long: 0.5 (1 + cos(π (t - 89) / 11)).
  CHECK_THAT(opt.Factor(90), WithinAbs(0.5 * (1 + std::cos(std::numbers::pi / 11)), 1e-12));
  CHECK_THAT(opt.Factor(99), WithinAbs(0.5 * (1 + std::cos(std::numbers::pi * 10 / 11)), 1e-12));
  // a new stage restarts the warm-up; steps in it follow the stage's clock.
  for (int t = 0; t < 100; ++t) {
    const auto s = opt.Step(t);
    CHECK_THAT(s.lr, WithinAbs(config.lr * opt.Factor(t), 1e-12));
  }
  opt.BeginStage(30);
  CHECK_THAT(opt.Factor(0), WithinAbs(0.1, 1e-12));
  CHECK_THAT(opt.Step(0).lr, WithinAbs(config.lr * 0.1, 1e-12));
  CHECK_THAT(opt.Factor(20), WithinAbs(0.5 * (1 + std::cos(std::numbers::pi / 11)), 1e-12));
  // without a cool-off the peak holds, even past the stage's expected length.
  lemca::rl::StagedOptimizer flat(config, 10, 0, policy.critic().block());
  flat.BeginStage(30);
  CHECK_THAT(flat.Factor(29), WithinAbs(1.0, 1e-12));
  CHECK_THAT(flat.Step(500).lr, WithinAbs(config.lr, 1e-12));
}

TEST_CASE("a KL target ends the actor's epochs once the policy has moved past it",
          "[rl][learner]") {
  auto run = [](double target_kl, lemca::rl::UpdateStats* stats) {
    lemca::rl::Budget b = SmallBudget();
    b.target_kl = target_kl;
    lemca::rl::MscPolicy policy({1, 6, 2, 3}, b, 1);
    lemca::rl::Learner learner(&policy, b);
    learner.BeginStage(512, 512, 1);
    lemca::Rng rng(1);
    *stats = learner.UpdatePpo(Batch(policy, 0), &rng);
    REQUIRE(stats->finite);
    return policy;
  };
  lemca::rl::UpdateStats off_stats, loose_stats, tight_stats;
  const lemca::rl::MscPolicy off = run(0.0, &off_stats);
  const lemca::rl::MscPolicy loose = run(10.0, &loose_stats);
  const lemca::rl::MscPolicy tight = run(1e-6, &tight_stats);
  const lemca::rl::MscPolicy start({1, 6, 2, 3}, SmallBudget(), 1);
  auto params = [](const lemca::rl::MscPolicy& p) { return p.actors()[0].params(); };

  // a target never reached changes nothing, to the bit.
  CHECK(std::equal(params(off).begin(), params(off).end(), params(loose).begin()));
  CHECK(loose_stats.approx_kl == off_stats.approx_kl);

  // a tight one lets the first minibatch (still the rollout policy, KL ~ 0) step and stops
  // the next: the actor moves, less than all epochs move it, and the critic is untouched by it.
  auto distance = [&](const lemca::rl::MscPolicy& p) {
    double d = 0.0;
    for (size_t i = 0; i < params(p).size(); ++i) {
      const double z = params(p)[i] - params(start)[i];
      d += z * z;
    }
    return std::sqrt(d);
  };
  CHECK(distance(tight) > 0.0);
  CHECK(distance(tight) < 0.5 * distance(off));
  CHECK(tight_stats.approx_kl < 1.5e-6);
  CHECK(off_stats.approx_kl > 1.5e-6);
  CHECK(std::equal(tight.critic().params().begin(), tight.critic().params().end(),
                   off.critic().params().begin()));
}

TEST_CASE("an auxiliary state loss teaches each actor to predict the privileged state",
          "[rl][learner]") {
  lemca::rl::Budget b = SmallBudget();
  b.aux_state = 1.0;
  lemca::rl::MscPolicy policy({1, 6, 2, 3}, b, 1);
  REQUIRE(policy.aux_dim() == 3);
  REQUIRE(policy.actor_out_dim() == 2 * 2 + 3);
  REQUIRE(policy.actors()[0].config().out == 7);
  // a batch whose privileged state is a function of the observation.
  lemca::rl::Rollout batch = Batch(policy, 0);
  for (size_t i = 0; i < batch.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      batch.priv[i * 3 + k] =
          batch.obs[i * batch.obs_dim + k] - 0.5f * batch.obs[i * batch.obs_dim + k + 3];
    }
  }
  auto aux_mse = [&] {
    const int n = static_cast<int>(batch.rows()), w = policy.actor_out_dim();
    std::vector<float> out(static_cast<size_t>(n) * w);
    policy.actors()[0].Forward(batch.obs.data(), n, out.data(), nullptr);
    double e = 0.0;
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) {
        const double d = out[static_cast<size_t>(i) * w + 4 + k] - batch.priv[i * 3 + k];
        e += d * d;
      }
    return e / (3.0 * n);
  };
  const double before = aux_mse();
  lemca::rl::Learner learner(&policy, b);
  learner.BeginStage(512, 512, 20);
  lemca::Rng rng(1);
  for (int it = 0; it < 20; ++it) REQUIRE(learner.UpdatePpo(batch, &rng).finite);
  CHECK(aux_mse() < 0.25 * before);
  // acting still reads the head's 2A columns of the wider row.
  std::vector<float> u(batch.rows() * 2), a(batch.rows() * 2), logp(batch.rows());
  std::vector<lemca::Rng> rngs;
  for (size_t i = 0; i < batch.rows(); ++i) rngs.emplace_back(9, i);
  policy.Act(batch.obs.data(), batch.modes.data(), static_cast<int>(batch.rows()), rngs.data(),
             u.data(), a.data(), logp.data());
  for (float v : a) CHECK(std::abs(v) < 1.0f);
  for (float v : logp) CHECK(std::isfinite(v));
}
