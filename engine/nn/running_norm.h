// Running per-feature mean and variance of observations (batch updates merged with Chan et al.'s
// parallel formula, in double), and normalisation y = clip((x - mean) / sqrt(var + eps), ±clip).
// Before any update the statistics are mean 0, var 1 (normalisation is the identity up to the
// clip). The statistics are exposed for checkpoints and can be restored exactly.
// With winsor k > 0 every update first clamps each feature to mean ± k·std of the statistics so
// far (the first update, with none, to median ± k·1.4826·MAD of its own batch), so a sensor's
// rare spurious readings cannot inflate the scale its ordinary readings are divided by.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace lemca::nn {

class RunningNorm {
 public:
  static constexpr double kEps = 1e-8;
  static constexpr double kClip = 10.0;

  RunningNorm() = default;
  explicit RunningNorm(int dim, double clip = kClip, double winsor = 0.0);

  int dim() const { return static_cast<int>(mean_.size()); }
  double count() const { return count_; }
  std::span<const double> mean() const { return mean_; }
  // Population variance per feature (M2 / count; 1 before any update).
  std::vector<double> var() const;

  // Folds in a batch x (batch, dim).
  void Update(const float* x, int batch);
  // Folds in another normaliser's statistics (same dim).
  void Merge(const RunningNorm& other);
  // Replaces the statistics (a checkpoint restore): mean, var (dim each) and count >= 0.
  void Load(std::span<const double> mean, std::span<const double> var, double count);

  // y (batch, dim) from x (batch, dim); y may alias x.
  void Normalize(const float* x, int batch, float* y) const;

 private:
  void Refresh();  // recomputes the float shift/scale used by Normalize
  // per-feature clamp bounds (dim each) for a batch x (batch, dim); ±inf without winsor.
  void WinsorBounds(const float* x, int batch, std::vector<float>* lo,
                    std::vector<float>* hi) const;

  double clip_ = kClip;
  double winsor_ = 0.0;  // 0 = plain moments
  double count_ = 0.0;
  std::vector<double> mean_;  // (dim)
  std::vector<double> m2_;    // (dim) Σ (x - mean)²
  std::vector<float> shift_;  // (dim) mean as float
  std::vector<float> scale_;  // (dim) 1 / sqrt(var + eps)
};

}  // namespace lemca::nn
