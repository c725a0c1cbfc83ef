// Tanh-Gaussian actor head: log-probabilities, sampling, and the PPO loss and its gradient.
#include "engine/nn/tanh_gaussian.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/core/check.h"
#include "tests/engine/nn/grad_check.h"

namespace lemca::nn {
namespace {

using testing::CheckGradient;
using testing::RandomVector;

// log π(tanh u) by the textbook formula (fine for moderate u).
double NaiveLogProb(const TanhGaussian& head, const double* out, const double* u) {
  double lp = 0.0;
  for (int i = 0; i < head.action_dim; ++i) {
    const double ls = head.LogStd(out[head.action_dim + i]), sd = std::exp(ls);
    const double z = (u[i] - out[i]) / sd;
    lp += -0.5 * z * z - ls - 0.5 * std::log(2.0 * std::numbers::pi) -
          std::log(1.0 - std::tanh(u[i]) * std::tanh(u[i]));
  }
  return lp;
}

TEST_CASE("tanh-gaussian log-std squash and its inverse", "[nn][actor]") {
  const TanhGaussian head{.action_dim = 2};
  CHECK(head.out_dim() == 4);
  CHECK(head.LogStd(-50.0) == Approx(-5.0));
  CHECK(head.LogStd(50.0) == Approx(2.0));
  CHECK(head.LogStd(0.0) == Approx(-1.5));
  for (double ls : {-4.9, -1.0, 0.0, 1.5}) {
    CHECK(head.LogStd(head.RawForLogStd(ls)) == Approx(ls).margin(1e-12));
  }
  CHECK_THROWS_WITH(head.RawForLogStd(2.0), Catch::Contains("outside"));
}

TEST_CASE("tanh-gaussian log-prob: textbook values, stable tails", "[nn][actor]") {
  const TanhGaussian head{.action_dim = 3};
  Rng rng(3, 0);
  const int batch = 6;
  const auto out = RandomVector(batch * 6, &rng);
  const auto u = RandomVector(batch * 3, &rng, 1.5);
  std::vector<double> lp(batch);
  LogProb(head, out.data(), u.data(), batch, lp.data());
  for (int r = 0; r < batch; ++r) {
    CHECK(lp[r] == Approx(NaiveLogProb(head, &out[r * 6], &u[r * 3])).epsilon(1e-10));
  }
  // far in the tails tanh saturates (1 - tanh² underflows); the stable form stays finite.
  const std::vector<double> o{0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, far{30.0, -40.0, 0.0};
  double lpf = 0.0;
  LogProb(head, o.data(), far.data(), 1, &lpf);
  CHECK(std::isfinite(lpf));
  // log(1 - tanh² u) = 2 log 2 - 2|u| - 2 log1p(e^-2|u|), the gaussian part at σ = e^-1.5.
  double want = 0.0;
  for (double v : far) {
    const double z = v / std::exp(-1.5);
    want +=
        -0.5 * z * z + 1.5 - 0.5 * std::log(2.0 * std::numbers::pi) -
        (2.0 * std::log(2.0) - 2.0 * std::abs(v) - 2.0 * std::log1p(std::exp(-2.0 * std::abs(v))));
  }
  CHECK(lpf == Approx(want).epsilon(1e-12));
}

TEST_CASE("tanh-gaussian sampling: moments, actions, matching log-prob", "[nn][actor]") {
  const TanhGaussian head{.action_dim = 2};
  const float mean0 = 0.3f, mean1 = -0.8f, raw0 = 0.2f, raw1 = -0.4f;
  const int n = 20000;
  std::vector<float> out(n * 4), u(n * 2), a(n * 2), lp(n), again(n);
  for (int r = 0; r < n; ++r) {
    out[r * 4 + 0] = mean0;
    out[r * 4 + 1] = mean1;
    out[r * 4 + 2] = raw0;
    out[r * 4 + 3] = raw1;
  }
  std::vector<Rng> rngs;
  for (int r = 0; r < n; ++r) rngs.emplace_back(3, 1, r);
  Sample(head, out.data(), n, rngs.data(), u.data(), a.data(), lp.data());
  LogProb(head, out.data(), u.data(), n, again.data());
  double s0 = 0, s1 = 0, q0 = 0, q1 = 0;
  for (int r = 0; r < n; ++r) {
    s0 += u[r * 2];
    s1 += u[r * 2 + 1];
    q0 += (u[r * 2] - mean0) * (u[r * 2] - mean0);
    q1 += (u[r * 2 + 1] - mean1) * (u[r * 2 + 1] - mean1);
    CHECK(a[r * 2] == std::tanh(u[r * 2]));
    CHECK(std::abs(a[r * 2 + 1]) < 1.0f);
    CHECK(lp[r] == again[r]);
  }
  const double sd0 = std::exp(head.LogStd(raw0)), sd1 = std::exp(head.LogStd(raw1));
  CHECK(s0 / n == Approx(mean0).margin(4.0 * sd0 / std::sqrt(n)));
  CHECK(s1 / n == Approx(mean1).margin(4.0 * sd1 / std::sqrt(n)));
  CHECK(std::sqrt(q0 / n) == Approx(sd0).epsilon(0.03));
  CHECK(std::sqrt(q1 / n) == Approx(sd1).epsilon(0.03));
  // the streams make sampling reproducible row by row.
  Rng again0(3, 1, 0);
  float u0[2], a0[2];
  SampleRow(head, out.data(), &again0, u0, a0);
  CHECK(u0[0] == u[0]);
  CHECK(u0[1] == u[1]);

  std::vector<float> det(2);
  DeterministicAction(head, out.data(), 1, det.data());
  CHECK(det[0] == Approx(std::tanh(mean0)).epsilon(1e-6));
  CHECK(det[1] == Approx(std::tanh(mean1)).epsilon(1e-6));
}

TEST_CASE("tanh-gaussian entropy is the gaussian entropy of u", "[nn][actor]") {
  const TanhGaussian head{.action_dim = 2};
  const std::vector<double> out{0.1, 0.2, -0.3, 0.7};
  double h = 0.0;
  Entropy(head, out.data(), 1, &h);
  const double want =
      head.LogStd(-0.3) + head.LogStd(0.7) + std::log(2.0 * std::numbers::pi * std::numbers::e);
  CHECK(h == Approx(want));
}

// rows chosen in every branch: r inside the clip range, r above or below it with either sign
// of the advantage (clipped or not), all well away from the kinks.
struct PpoCase {
  std::vector<double> out, u, old_logp, adv;
  int batch = 0;
};

PpoCase MakePpoCase(const TanhGaussian& head) {
  Rng rng(3, 2);
  PpoCase c;
  const std::vector<double> log_r{0.05, -0.08, 0.6, 0.6, -0.7, -0.7, 0.0};
  const std::vector<double> adv{1.3, -0.4, 0.9, -1.1, 0.8, -0.6, 0.5};
  c.batch = static_cast<int>(log_r.size());
  c.out = RandomVector(c.batch * head.out_dim(), &rng, 0.7);
  // u drawn from each row's own distribution, as a rollout stores it.
  for (int r = 0; r < c.batch; ++r) {
    for (int i = 0; i < head.action_dim; ++i) {
      const double* o = &c.out[r * head.out_dim()];
      c.u.push_back(o[i] + std::exp(head.LogStd(o[head.action_dim + i])) * rng.Normal());
    }
  }
  std::vector<double> lp(c.batch);
  LogProb(head, c.out.data(), c.u.data(), c.batch, lp.data());
  for (int r = 0; r < c.batch; ++r) c.old_logp.push_back(lp[r] - log_r[r]);
  c.adv = adv;
  return c;
}

TEST_CASE("PPO actor loss: values and statistics", "[nn][actor][ppo]") {
  const TanhGaussian head{.action_dim = 2};
  const PpoLossConfig config{.clip = 0.2, .ent_coef = 0.01};
  PpoCase c = MakePpoCase(head);
  const double norm = 1.0 / c.batch;
  const PpoLossStats s = PpoActorLoss(head, config, c.out.data(), c.u.data(), c.old_logp.data(),
                                      c.adv.data(), c.batch, norm, static_cast<double*>(nullptr));
  double want_pg = 0.0, want_kl = 0.0, want_clip = 0.0;
  const std::vector<double> log_r{0.05, -0.08, 0.6, 0.6, -0.7, -0.7, 0.0};
  for (int r = 0; r < c.batch; ++r) {
    const double ratio = std::exp(log_r[r]);
    want_pg += std::max(-c.adv[r] * ratio, -c.adv[r] * std::clamp(ratio, 0.8, 1.2));
    want_kl += ratio - 1.0 - log_r[r];
    want_clip += std::abs(ratio - 1.0) > 0.2;
  }
  std::vector<double> ent(c.batch);
  Entropy(head, c.out.data(), c.batch, ent.data());
  double want_ent = 0.0;
  for (double e : ent) want_ent += e;
  CHECK(s.policy_loss == Approx(want_pg * norm).epsilon(1e-9));
  CHECK(s.approx_kl == Approx(want_kl * norm).epsilon(1e-9));
  CHECK(s.clip_frac == Approx(want_clip * norm));
  CHECK(s.entropy == Approx(want_ent * norm));
  CHECK(s.loss == Approx(s.policy_loss - 0.01 * s.entropy));

  // on-policy (r = 1): kl 0, nothing clipped, the surrogate is -mean(adv).
  std::vector<double> lp(c.batch);
  LogProb(head, c.out.data(), c.u.data(), c.batch, lp.data());
  const PpoLossStats on = PpoActorLoss(head, config, c.out.data(), c.u.data(), lp.data(),
                                       c.adv.data(), c.batch, norm, static_cast<double*>(nullptr));
  double mean_adv = 0.0;
  for (double a : c.adv) mean_adv += a * norm;
  CHECK(on.approx_kl == Approx(0.0).margin(1e-12));
  CHECK(on.clip_frac == 0.0);
  CHECK(on.policy_loss == Approx(-mean_adv));
}

TEST_CASE("PPO actor loss gradient matches finite differences", "[nn][actor][ppo]") {
  const TanhGaussian head{.action_dim = 2};
  const PpoLossConfig config{.clip = 0.2, .ent_coef = 0.05};
  PpoCase c = MakePpoCase(head);
  const double norm = 0.37;
  std::vector<double> dout(c.out.size());
  PpoActorLoss(head, config, c.out.data(), c.u.data(), c.old_logp.data(), c.adv.data(), c.batch,
               norm, dout.data());
  auto f = [&] {
    return PpoActorLoss(head, config, c.out.data(), c.u.data(), c.old_logp.data(), c.adv.data(),
                        c.batch, norm, static_cast<double*>(nullptr))
        .loss;
  };
  const auto check = CheckGradient(f, c.out, dout);
  INFO(check.Describe());
  CHECK(check.ok);
  // a clipped row (r = e^0.6 with a positive advantage) passes only the entropy gradient.
  const int r = 2;
  CHECK(dout[r * 4 + 0] == 0.0);
  CHECK(dout[r * 4 + 1] == 0.0);
  CHECK(dout[r * 4 + 2] != 0.0);
  // the float instantiation agrees.
  const std::vector<float> of(c.out.begin(), c.out.end()), uf(c.u.begin(), c.u.end()),
      lf(c.old_logp.begin(), c.old_logp.end()), af(c.adv.begin(), c.adv.end());
  std::vector<float> df(of.size());
  PpoActorLoss(head, config, of.data(), uf.data(), lf.data(), af.data(), c.batch, float(norm),
               df.data());
  for (size_t i = 0; i < df.size(); ++i) CHECK(df[i] == Approx(dout[i]).epsilon(1e-4).margin(1e-5));
}

TEST_CASE("tanh-gaussian rejects a bad head", "[nn][actor]") {
  const TanhGaussian bad{.action_dim = 0};
  double x = 0.0;
  CHECK_THROWS_AS(LogProb(bad, &x, &x, 1, &x), Error);
  const TanhGaussian flipped{.action_dim = 1, .log_std_min = 1.0, .log_std_max = 0.0};
  CHECK_THROWS_WITH(Entropy(flipped, &x, 1, &x), Catch::Contains("log_std_min < log_std_max"));
}

}  // namespace
}  // namespace lemca::nn
