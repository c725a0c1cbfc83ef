// The critic's value head (DreamerV3): logits over a fixed support of bins spaced uniformly in
// symlog space, [-20, 20] with 255 bins by default. A scalar target is encoded as the two-hot
// vector on the two bins around symlog(target) (linear weights, clipped at the ends); the loss
// is the softmax cross-entropy against it; the value is symexp(Σ softmax · bins).
#pragma once

#include <cmath>
#include <span>
#include <vector>

namespace lemca::nn {

template <typename T>
T Symlog(T x) {
  return std::copysign(std::log1p(std::abs(x)), x);
}
template <typename T>
T Symexp(T x) {
  return std::copysign(std::expm1(std::abs(x)), x);
}

class TwoHot {
 public:
  // bins >= 2 centres spaced uniformly on [-limit, limit] (symlog space), mirrored exactly
  // about 0 so a uniform softmax decodes to exactly 0.
  explicit TwoHot(int bins = 255, double limit = 20.0);

  int bins() const { return static_cast<int>(support_.size()); }
  std::span<const double> support() const { return support_; }  // (bins) symlog space

  // Weight w_lo on bin lo and 1 - w_lo on bin lo + 1 (hi == lo when clipped to an end bin).
  struct Code {
    int lo = 0, hi = 0;
    double w_lo = 1.0, w_hi = 0.0;
  };
  Code Encode(double target) const;                        // raw-space target
  void EncodeDense(double target, double* weights) const;  // (bins) zeros but two

  // norm · Σ_rows cross-entropy(softmax(logits), two-hot(symlog(target))); logits
  // (batch, bins), targets (batch) raw; dlogits (batch, bins) = norm (softmax - two-hot)
  // unless null.
  template <typename T>
  double Loss(const T* logits, const T* targets, int batch, T norm, T* dlogits) const;

  // values (batch) = symexp(Σ_k softmax(logits)_k support_k).
  template <typename T>
  void Decode(const T* logits, int batch, T* values) const;
  // symexp(Σ_k probs_k support_k) for one probability row (bins).
  double DecodeProbs(const double* probs) const;

 private:
  std::vector<double> support_;   // (bins)
  std::vector<float> support_f_;  // (bins) the same in float, for the float decode
};

}  // namespace lemca::nn
