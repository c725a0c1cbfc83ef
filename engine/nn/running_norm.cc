// Running observation statistics: two-pass batch moments merged into the running ones.
#include "engine/nn/running_norm.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "engine/core/check.h"

namespace lemca::nn {

RunningNorm::RunningNorm(int dim, double clip, double winsor)
    : clip_(clip), winsor_(winsor), mean_(dim, 0.0), m2_(dim, 0.0), shift_(dim), scale_(dim) {
  if (dim < 0 || !(clip > 0.0) || !(winsor >= 0.0)) {
    throw Error("running norm needs dim >= 0, clip > 0 and winsor >= 0, got " +
                std::to_string(dim) + ", " + std::to_string(clip) + ", " + std::to_string(winsor));
  }
  Refresh();
}

std::vector<double> RunningNorm::var() const {
  std::vector<double> v(mean_.size(), 1.0);
  if (count_ > 0.0)
    for (size_t j = 0; j < v.size(); ++j) v[j] = m2_[j] / count_;
  return v;
}

void RunningNorm::WinsorBounds(const float* x, int batch, std::vector<float>* lo,
                               std::vector<float>* hi) const {
  const int d = dim();
  lo->assign(d, -std::numeric_limits<float>::infinity());
  hi->assign(d, std::numeric_limits<float>::infinity());
  if (winsor_ <= 0.0) return;
  std::vector<float> column(count_ > 0.0 ? 0 : batch);
  const std::vector<double> v = var();
  for (int j = 0; j < d; ++j) {
    double center = mean_[j], spread = std::sqrt(v[j]);
    if (count_ <= 0.0) {
      // no statistics yet: the batch's own median and MAD (scaled to a normal's std).
      for (int r = 0; r < batch; ++r) column[r] = x[static_cast<int64_t>(r) * d + j];
      const auto mid = column.begin() + batch / 2;
      std::nth_element(column.begin(), mid, column.end());
      center = *mid;
      for (float& c : column) c = std::abs(c - static_cast<float>(center));
      std::nth_element(column.begin(), mid, column.end());
      spread = 1.4826 * *mid;
    }
    // a feature whose readings mostly agree exactly keeps its plain moments.
    if (!(spread > 0.0)) continue;
    (*lo)[j] = static_cast<float>(center - winsor_ * spread);
    (*hi)[j] = static_cast<float>(center + winsor_ * spread);
  }
}

void RunningNorm::Update(const float* x, int batch) {
  if (batch <= 0) return;
  const int d = dim();
  std::vector<float> lo, hi;  // (dim) each; unbounded without winsor
  WinsorBounds(x, batch, &lo, &hi);
  auto at = [&](int r, int j) {
    return std::clamp(x[static_cast<int64_t>(r) * d + j], lo[j], hi[j]);
  };
  RunningNorm b(d, clip_);
  b.count_ = batch;
  for (int r = 0; r < batch; ++r)
    for (int j = 0; j < d; ++j) b.mean_[j] += at(r, j);
  for (int j = 0; j < d; ++j) b.mean_[j] /= batch;
  for (int r = 0; r < batch; ++r) {
    for (int j = 0; j < d; ++j) {
      const double e = at(r, j) - b.mean_[j];
      b.m2_[j] += e * e;
    }
  }
  Merge(b);
}

void RunningNorm::Merge(const RunningNorm& other) {
  LEMCA_CHECK(other.dim() == dim(), "running norm merge of dim " + std::to_string(other.dim()) +
                                        " into dim " + std::to_string(dim()));
  if (other.count_ <= 0.0) return;
  const double n = count_ + other.count_;
  for (int j = 0; j < dim(); ++j) {
    const double delta = other.mean_[j] - mean_[j];
    mean_[j] += delta * (other.count_ / n);
    m2_[j] += other.m2_[j] + delta * delta * (count_ * other.count_ / n);
  }
  count_ = n;
  Refresh();
}

void RunningNorm::Load(std::span<const double> mean, std::span<const double> var, double count) {
  if (static_cast<int>(mean.size()) != dim() || static_cast<int>(var.size()) != dim() ||
      !(count >= 0.0)) {
    throw Error("running norm restore: expected " + std::to_string(dim()) +
                " means and variances and a count >= 0, got " + std::to_string(mean.size()) + ", " +
                std::to_string(var.size()) + ", " + std::to_string(count));
  }
  count_ = count;
  for (int j = 0; j < dim(); ++j) {
    mean_[j] = mean[j];
    m2_[j] = var[j] * count;
  }
  Refresh();
}

void RunningNorm::Refresh() {
  const std::vector<double> v = var();
  for (int j = 0; j < dim(); ++j) {
    shift_[j] = static_cast<float>(mean_[j]);
    scale_[j] = static_cast<float>(1.0 / std::sqrt(v[j] + kEps));
  }
}

void RunningNorm::Normalize(const float* x, int batch, float* y) const {
  const int d = dim();
  const float c = static_cast<float>(clip_);
  for (int r = 0; r < batch; ++r) {
    const int64_t o = static_cast<int64_t>(r) * d;
    for (int j = 0; j < d; ++j) y[o + j] = std::clamp((x[o + j] - shift_[j]) * scale_[j], -c, c);
  }
}

}  // namespace lemca::nn
