// Central finite differences for the nn gradient tests. The kernels run in double (their double
// instantiation), so differences with h = 1e-5 are accurate to ~1e-9 and the check can be tight.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

#include "engine/core/rng.h"

namespace lemca::nn::testing {

// The worst element of a gradient comparison: |analytic - numeric| against
// atol + rtol max(|analytic|, |numeric|) (llm.c's check_tensor with a relative term).
struct GradCheck {
  bool ok = true;
  int worst = -1;
  double analytic = 0.0, numeric = 0.0, excess = 0.0;
  std::string Describe() const {
    return "element " + std::to_string(worst) + ": analytic " + std::to_string(analytic) +
           " vs numeric " + std::to_string(numeric);
  }
};

// Compares analytic[i] with (f(x + h e_i) - f(x - h e_i)) / 2h for every i; x is restored.
inline GradCheck CheckGradient(const std::function<double()>& f, std::span<double> x,
                               std::span<const double> analytic, double rtol = 1e-6,
                               double atol = 1e-8, double h = 1e-5) {
  GradCheck c;
  for (size_t i = 0; i < x.size(); ++i) {
    const double keep = x[i];
    x[i] = keep + h;
    const double up = f();
    x[i] = keep - h;
    const double down = f();
    x[i] = keep;
    const double numeric = (up - down) / (2.0 * h);
    const double a = analytic[i];
    const double excess =
        std::abs(a - numeric) - (atol + rtol * std::max(std::abs(a), std::abs(numeric)));
    if (excess > 0.0 && (c.ok || excess > c.excess)) {
      c = {false, static_cast<int>(i), a, numeric, excess};
    }
  }
  return c;
}

// n standard-normal values times scale from rng.
inline std::vector<double> RandomVector(int64_t n, Rng* rng, double scale = 1.0) {
  std::vector<double> v(n);
  for (double& e : v) e = scale * rng->Normal();
  return v;
}

// Σ_i w_i y_i: a scalar objective whose gradient w.r.t. y is w.
inline double Dot(std::span<const double> w, std::span<const double> y) {
  double s = 0.0;
  for (size_t i = 0; i < w.size(); ++i) s += w[i] * y[i];
  return s;
}

}  // namespace lemca::nn::testing
