// NAdamW: the update formula, decay only on weights, clipping, schedules, convergence,
// determinism.
#include "engine/nn/adamw.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/core/check.h"
#include "engine/nn/mlp.h"

namespace lemca::nn {
namespace {

// a hand-made block: a 2x2 weight matrix and a bias of 2.
struct TinyNet {
  std::vector<float> params{0.5f, -1.0f, 2.0f, 0.25f, 0.75f, -0.5f};
  std::vector<float> grads = std::vector<float>(6, 0.0f);
  std::vector<ParamSlice> slices{{"w", ParamKind::kWeight, 0, 2, 2},
                                 {"b", ParamKind::kBias, 4, 1, 2}};
  ParamBlock block() { return {params, grads, slices}; }
};

TEST_CASE("lr schedule: linear warm-up, cosine cool-off, floor", "[nn][adamw]") {
  const LrSchedule s{.warmup_steps = 4, .cooloff_steps = 4, .floor = 0.1};
  CHECK(s.Factor(0) == Approx(0.25));
  CHECK(s.Factor(1) == Approx(0.5));
  CHECK(s.Factor(3) == Approx(1.0));
  CHECK(s.Factor(4) == Approx(0.1 + 0.9 * 0.5 * (1.0 + std::cos(std::numbers::pi / 4))));
  CHECK(s.Factor(5) == Approx(0.1 + 0.9 * 0.5));
  CHECK(s.Factor(7) == Approx(0.1));
  CHECK(s.Factor(1000) == Approx(0.1));
  const LrSchedule warm{.warmup_steps = 1000};
  CHECK(warm.Factor(0) == Approx(0.001));
  CHECK(warm.Factor(499) == Approx(0.5));
  CHECK(warm.Factor(5000) == 1.0);
  CHECK(LrSchedule{}.Factor(0) == 1.0);
  const LrSchedule cool{.cooloff_steps = 2};
  CHECK(cool.Factor(0) == Approx(0.5));
  CHECK(cool.Factor(1) == Approx(0.0).margin(1e-15));
}

TEST_CASE("NAdamW first steps match the formula", "[nn][adamw]") {
  for (bool nesterov : {true, false}) {
    TinyNet net;
    const AdamConfig config{
        .lr = 0.1, .weight_decay = 0.5, .max_grad_norm = 0.0, .nesterov = nesterov};
    AdamW opt(config, LrSchedule{}, {net.block()});
    double m = 0.0, v = 0.0, p = net.params[0];
    for (int t = 1; t <= 3; ++t) {
      const double g = 0.3 * t;
      net.grads[0] = static_cast<float>(g);
      opt.Step({net.block()});
      m = 0.9 * m + 0.1 * g;
      v = 0.999 * v + 0.001 * g * g;
      const double m_hat =
          nesterov ? 0.9 * m / (1.0 - std::pow(0.9, t + 1)) + 0.1 * g / (1.0 - std::pow(0.9, t))
                   : m / (1.0 - std::pow(0.9, t));
      const double v_hat = v / (1.0 - std::pow(0.999, t));
      p -= 0.1 * (m_hat / (std::sqrt(v_hat) + 1e-8) + 0.5 * p);
      CHECK(net.params[0] == Approx(p).epsilon(2e-6));
      CHECK(opt.m()[0] == Approx(m).epsilon(2e-6));
      CHECK(opt.v()[0] == Approx(v).epsilon(2e-6));
    }
    CHECK(opt.step() == 3);
  }
}

TEST_CASE("weight decay touches weight matrices only", "[nn][adamw]") {
  TinyNet net;  // all gradients zero
  const std::vector<float> before = net.params;
  AdamW opt({.lr = 0.01, .weight_decay = 0.1}, LrSchedule{}, {net.block()});
  opt.Step({net.block()});
  for (int i = 0; i < 4; ++i) CHECK(net.params[i] == Approx(before[i] * (1.0 - 0.01 * 0.1)));
  for (int i = 4; i < 6; ++i) CHECK(net.params[i] == before[i]);

  // an MLP: biases, norm scales and shifts with zero gradient stay put, weights shrink.
  Rng rng(6, 0);
  Mlp mlp({.in = 3, .out = 2, .hidden = 4, .depth = 2}, &rng);
  const std::vector<float> p0(mlp.params().begin(), mlp.params().end());
  AdamW mopt({.lr = 0.01, .weight_decay = 0.5}, LrSchedule{}, {mlp.block()});
  mopt.Step({mlp.block()});
  for (const ParamSlice& s : mlp.slices()) {
    for (int64_t i = s.offset; i < s.offset + s.size(); ++i) {
      if (s.kind == ParamKind::kWeight) {
        CHECK(mlp.params()[i] == Approx(p0[i] * (1.0 - 0.005)));
      } else {
        CHECK(mlp.params()[i] == p0[i]);
      }
    }
  }
}

TEST_CASE("global-norm clipping scales the joint gradient to the limit", "[nn][adamw]") {
  TinyNet a, b;
  a.grads = {3.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  b.grads = {0.0f, 0.0f, 0.0f, 0.0f, 4.0f, 0.0f};
  AdamW opt({.max_grad_norm = 1.0}, LrSchedule{}, {a.block(), b.block()});
  const AdamStats s = opt.Step({a.block(), b.block()});
  CHECK(s.grad_norm == Approx(5.0));
  CHECK(s.clipped);
  CHECK(a.grads[0] == Approx(0.6f));
  CHECK(b.grads[4] == Approx(0.8f));
  // below the limit nothing changes.
  a.grads[0] = 0.5f;
  b.grads[4] = 0.0f;
  const AdamStats t = opt.Step({a.block(), b.block()});
  CHECK_FALSE(t.clipped);
  CHECK(a.grads[0] == 0.5f);
  // moments of both blocks live in one buffer, a's first.
  CHECK(opt.num_params() == 12);
  CHECK(opt.m()[6 + 4] != 0.0f);
}

TEST_CASE("AdamW minimises a quadratic", "[nn][adamw]") {
  TinyNet net;
  const std::vector<float> target{1.0f, -2.0f, 0.5f, 3.0f, -1.0f, 2.0f};
  AdamW opt({.lr = 0.05, .weight_decay = 0.0}, LrSchedule{.warmup_steps = 10}, {net.block()});
  auto loss = [&] {
    double l = 0.0;
    for (int i = 0; i < 6; ++i) l += (net.params[i] - target[i]) * (net.params[i] - target[i]);
    return l;
  };
  const double start = loss();
  for (int step = 0; step < 500; ++step) {
    for (int i = 0; i < 6; ++i) net.grads[i] = 2.0f * (net.params[i] - target[i]);
    opt.Step({net.block()});
  }
  CHECK(loss() < 1e-4 * start);
}

TEST_CASE("schedule restart keeps moments, reset clears them", "[nn][adamw]") {
  TinyNet net;
  net.grads[0] = 1.0f;
  AdamW opt({.lr = 1.0}, LrSchedule{.warmup_steps = 10}, {net.block()});
  CHECK(opt.Step({net.block()}).lr == Approx(0.1));
  CHECK(opt.Step({net.block()}).lr == Approx(0.2));
  opt.RestartSchedule();
  CHECK(opt.Step({net.block()}).lr == Approx(0.1));
  CHECK(opt.step() == 3);
  CHECK(opt.schedule_step() == 1);
  CHECK(opt.m()[0] != 0.0f);
  opt.Reset();
  CHECK(opt.step() == 0);
  CHECK(opt.m()[0] == 0.0f);
  opt.set_steps(7, 2);
  CHECK(opt.Step({net.block()}).lr == Approx(0.3));
  CHECK(opt.step() == 8);
}

TEST_CASE("AdamW refuses bad input", "[nn][adamw]") {
  TinyNet net, other;
  CHECK_THROWS_AS(AdamW({.beta1 = 1.0}, LrSchedule{}, {net.block()}), Error);
  CHECK_THROWS_WITH(AdamW({}, LrSchedule{.floor = 2.0}, {net.block()}), Catch::Contains("floor"));
  AdamW opt({}, LrSchedule{}, {net.block()});
  CHECK_THROWS_WITH(opt.Step({net.block(), other.block()}), Catch::Contains("layout"));
  net.grads[1] = std::nanf("");
  CHECK_THROWS_WITH(opt.Step({net.block()}), Catch::Contains("not finite"));
}

// trains an MLP regression for a few steps; returns the final parameters.
std::vector<float> TrainSteps(uint64_t seed) {
  Rng rng(seed, 0);
  Mlp net({.in = 4, .out = 3, .hidden = 16, .depth = 2}, &rng);
  AdamW opt({.lr = 1e-2}, LrSchedule{.warmup_steps = 3, .cooloff_steps = 5}, {net.block()});
  const int batch = 32;
  std::vector<float> x(batch * 4), y(batch * 3), dy(batch * 3);
  MlpCache<float> cache;
  for (int step = 0; step < 10; ++step) {
    for (float& v : x) v = static_cast<float>(rng.Normal());
    net.Forward(x.data(), batch, y.data(), &cache);
    for (int i = 0; i < batch * 3; ++i) dy[i] = (y[i] - x[i % 4]) / batch;
    net.ZeroGrad();
    net.Backward(&cache, dy.data(), nullptr);
    opt.Step({net.block()});
  }
  return {net.params().begin(), net.params().end()};
}

TEST_CASE("training is bit-reproducible from a seed", "[nn][adamw]") {
  const auto a = TrainSteps(11), b = TrainSteps(11), c = TrainSteps(12);
  CHECK(a == b);
  CHECK(a != c);
}

}  // namespace
}  // namespace lemca::nn
