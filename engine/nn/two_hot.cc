// Two-hot symlog encoding, its cross-entropy and the symmetric expectation decode.
#include "engine/nn/two_hot.h"

#include <algorithm>
#include <cstdint>
#include <string>
#include <type_traits>

#include "engine/core/check.h"
#include "engine/nn/vec.h"

namespace lemca::nn {

TwoHot::TwoHot(int bins, double limit) {
  if (bins < 2 || !(limit > 0.0)) {
    throw Error("two-hot support needs >= 2 bins and a positive limit, got " +
                std::to_string(bins) + " bins, limit " + std::to_string(limit));
  }
  support_.resize(bins);
  const double step = 2.0 * limit / (bins - 1);
  for (int k = 0; k < bins / 2; ++k) {
    support_[k] = -limit + k * step;
    support_[bins - 1 - k] = -support_[k];
  }
  if (bins % 2 == 1) support_[bins / 2] = 0.0;
  support_f_.assign(support_.begin(), support_.end());
}

TwoHot::Code TwoHot::Encode(double target) const {
  const int n = bins();
  const double x = std::clamp(Symlog(target), support_.front(), support_.back());
  // the last bin <= x: a first guess from the uniform spacing, corrected against the centres.
  const double step = (support_.back() - support_.front()) / (n - 1);
  int lo = std::clamp(static_cast<int>((x - support_.front()) / step), 0, n - 1);
  while (lo > 0 && support_[lo] > x) --lo;
  while (lo + 1 < n && support_[lo + 1] <= x) ++lo;
  Code code;
  code.lo = lo;
  if (lo + 1 >= n || support_[lo] == x) {
    code.hi = lo;
    return code;
  }
  code.hi = lo + 1;
  code.w_lo = (support_[lo + 1] - x) / (support_[lo + 1] - support_[lo]);
  code.w_hi = 1.0 - code.w_lo;
  return code;
}

void TwoHot::EncodeDense(double target, double* weights) const {
  std::fill(weights, weights + bins(), 0.0);
  const Code c = Encode(target);
  weights[c.lo] += c.w_lo;
  weights[c.hi] += c.w_hi;
}

// per row: e = exp(l - max) once (packets, vec.h), lse from its sum, the gradient from e.
template <typename T>
double TwoHot::Loss(const T* logits, const T* targets, int batch, T norm, T* dlogits) const {
  using P = vec::Packet<T>;
  const int n = bins();
  static thread_local std::vector<T> scratch;
  if (dlogits == nullptr) scratch.resize(n);
  double total = 0.0;
  for (int r = 0; r < batch; ++r) {
    const int64_t o = static_cast<int64_t>(r) * n;
    const T* l = logits + o;
    T* e = dlogits != nullptr ? dlogits + o : scratch.data();
    const P mx = vec::Set<T>(*std::max_element(l, l + n));
    vec::Map(l, n, e,
             [&](const P& v) { return Eigen::internal::pexp(Eigen::internal::psub(v, mx)); });
    const T sum = vec::Sum(e, n);
    const T lse = Eigen::internal::pfirst(mx) + std::log(sum);
    const Code c = Encode(static_cast<double>(targets[r]));
    total -= c.w_lo * (l[c.lo] - lse) + c.w_hi * (l[c.hi] - lse);
    if (dlogits != nullptr) {
      const P scale = vec::Set<T>(norm / sum);
      vec::Map(e, n, e, [&](const P& v) { return Eigen::internal::pmul(v, scale); });
      e[c.lo] -= norm * static_cast<T>(c.w_lo);
      e[c.hi] -= norm * static_cast<T>(c.w_hi);
    }
  }
  return total * static_cast<double>(norm);
}

double TwoHot::DecodeProbs(const double* probs) const {
  // mirrored pairs first: Σ_k<n/2 b_k (p_k - p_mirror), so equal mass on both sides is 0.
  const int n = bins();
  double s = 0.0;
  for (int k = 0; k < n / 2; ++k) s += support_[k] * (probs[k] - probs[n - 1 - k]);
  return Symexp(s);
}

template <typename T>
void TwoHot::Decode(const T* logits, int batch, T* values) const {
  using P = vec::Packet<T>;
  const int n = bins(), half = n / 2;
  static thread_local std::vector<T> scratch;
  scratch.resize(n + half);
  T* e = scratch.data();         // (bins) exp(l - max)
  T* diff = scratch.data() + n;  // (bins / 2) e_k - e_mirror
  const T* lower = nullptr;      // the negative half of the support
  if constexpr (std::is_same_v<T, float>) {
    lower = support_f_.data();
  } else {
    lower = support_.data();
  }
  for (int r = 0; r < batch; ++r) {
    const T* l = logits + static_cast<int64_t>(r) * n;
    const P mx = vec::Set<T>(*std::max_element(l, l + n));
    vec::Map(l, n, e,
             [&](const P& v) { return Eigen::internal::pexp(Eigen::internal::psub(v, mx)); });
    for (int k = 0; k < half; ++k) diff[k] = e[k] - e[n - 1 - k];
    const T s = vec::Sum2(lower, diff, half,
                          [](const P& a, const P& b) { return Eigen::internal::pmul(a, b); }) /
                vec::Sum(e, n);
    values[r] = Symexp(s);
  }
}

template double TwoHot::Loss<float>(const float*, const float*, int, float, float*) const;
template double TwoHot::Loss<double>(const double*, const double*, int, double, double*) const;
template void TwoHot::Decode<float>(const float*, int, float*) const;
template void TwoHot::Decode<double>(const double*, int, double*) const;

}  // namespace lemca::nn
