// Tanh-Gaussian sampling, log-probabilities and the PPO actor loss (formulas in the header).
// Each row is evaluated in double; rows are a handful of action dimensions, so the cost is
// negligible next to the networks.
#include "engine/nn/tanh_gaussian.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "engine/core/check.h"

namespace lemca::nn {
namespace {

constexpr double kLog2 = std::numbers::ln2;
constexpr double kHalfLog2Pi = 0.91893853320467274178;  // ½ log 2π
constexpr double kHalfLog2PiE = kHalfLog2Pi + 0.5;      // ½ log 2πe
constexpr double kMaxLogRatio = 20.0;

double Softplus(double x) { return std::max(x, 0.0) + std::log1p(std::exp(-std::abs(x))); }

// log(1 - tanh² u) without cancellation.
double LogOneMinusTanh2(double u) { return 2.0 * (kLog2 - u - Softplus(-2.0 * u)); }

// log π(tanh u) of one row; with d_mean / d_raw, also ∂logp/∂mean and ∂logp/∂raw (A each).
template <typename T>
double RowLogProb(const TanhGaussian& head, const T* out, const T* u, double* d_mean,
                  double* d_raw) {
  const int a_dim = head.action_dim;
  const double half_range = 0.5 * (head.log_std_max - head.log_std_min);
  double logp = 0.0;
  for (int i = 0; i < a_dim; ++i) {
    const double raw = out[a_dim + i];
    const double t = std::tanh(raw);
    const double log_std = head.log_std_min + half_range * (t + 1.0);
    const double inv_std = std::exp(-log_std);
    const double ui = u[i];
    const double z = (ui - out[i]) * inv_std;
    logp += -0.5 * z * z - log_std - kHalfLog2Pi - LogOneMinusTanh2(ui);
    if (d_mean != nullptr) {
      d_mean[i] = z * inv_std;
      d_raw[i] = (z * z - 1.0) * half_range * (1.0 - t * t);
    }
  }
  return logp;
}

void CheckHead(const TanhGaussian& head) {
  if (head.action_dim <= 0 || !(head.log_std_min < head.log_std_max)) {
    throw Error("tanh-gaussian head needs action_dim > 0 and log_std_min < log_std_max, got " +
                std::to_string(head.action_dim) + ", [" + std::to_string(head.log_std_min) + ", " +
                std::to_string(head.log_std_max) + "]");
  }
}

}  // namespace

double TanhGaussian::LogStd(double raw) const {
  return log_std_min + 0.5 * (log_std_max - log_std_min) * (std::tanh(raw) + 1.0);
}

double TanhGaussian::RawForLogStd(double log_std) const {
  if (!(log_std > log_std_min && log_std < log_std_max)) {
    throw Error("initial log-std " + std::to_string(log_std) + " is outside (" +
                std::to_string(log_std_min) + ", " + std::to_string(log_std_max) + ")");
  }
  return std::atanh(2.0 * (log_std - log_std_min) / (log_std_max - log_std_min) - 1.0);
}

float SampleRow(const TanhGaussian& head, const float* out, Rng* rng, float* u, float* a) {
  const int a_dim = head.action_dim;
  for (int i = 0; i < a_dim; ++i) {
    const double std = std::exp(head.LogStd(out[a_dim + i]));
    u[i] = static_cast<float>(out[i] + std * rng->Normal());
    a[i] = std::tanh(u[i]);
  }
  return static_cast<float>(RowLogProb<float>(head, out, u, nullptr, nullptr));
}

void Sample(const TanhGaussian& head, const float* out, int batch, Rng* rngs, float* u, float* a,
            float* logp) {
  CheckHead(head);
  const int a_dim = head.action_dim;
  for (int r = 0; r < batch; ++r) {
    const int64_t o = static_cast<int64_t>(r) * a_dim;
    logp[r] = SampleRow(head, out + 2 * o, &rngs[r], u + o, a + o);
  }
}

void DeterministicAction(const TanhGaussian& head, const float* out, int batch, float* a) {
  const int a_dim = head.action_dim;
  for (int r = 0; r < batch; ++r) {
    for (int i = 0; i < a_dim; ++i) {
      a[static_cast<int64_t>(r) * a_dim + i] =
          std::tanh(out[static_cast<int64_t>(r) * 2 * a_dim + i]);
    }
  }
}

template <typename T>
void LogProb(const TanhGaussian& head, const T* out, const T* u, int batch, T* logp) {
  CheckHead(head);
  const int a_dim = head.action_dim;
  for (int r = 0; r < batch; ++r) {
    const int64_t o = static_cast<int64_t>(r) * a_dim;
    logp[r] = static_cast<T>(RowLogProb(head, out + 2 * o, u + o, nullptr, nullptr));
  }
}

template <typename T>
void Entropy(const TanhGaussian& head, const T* out, int batch, T* entropy) {
  CheckHead(head);
  const int a_dim = head.action_dim;
  for (int r = 0; r < batch; ++r) {
    double h = 0.0;
    for (int i = 0; i < a_dim; ++i) {
      h += head.LogStd(out[static_cast<int64_t>(r) * 2 * a_dim + a_dim + i]) + kHalfLog2PiE;
    }
    entropy[r] = static_cast<T>(h);
  }
}

PpoLossStats& PpoLossStats::operator+=(const PpoLossStats& o) {
  loss += o.loss;
  policy_loss += o.policy_loss;
  entropy += o.entropy;
  approx_kl += o.approx_kl;
  clip_frac += o.clip_frac;
  return *this;
}

template <typename T>
PpoLossStats PpoActorLoss(const TanhGaussian& head, const PpoLossConfig& config, const T* out,
                          const T* u, const T* old_logp, const T* adv, int batch, T norm, T* dout,
                          int stride) {
  CheckHead(head);
  const int a_dim = head.action_dim;
  const int64_t row_width = stride > 0 ? stride : 2 * a_dim;
  LEMCA_CHECK(row_width >= 2 * a_dim, "ppo loss rows narrower than the head");
  const double half_range = 0.5 * (head.log_std_max - head.log_std_min);
  const double clip = config.clip, ent = config.ent_coef;
  std::vector<double> d_mean(a_dim), d_raw(a_dim);
  PpoLossStats s;
  for (int r = 0; r < batch; ++r) {
    const T* o = out + r * row_width;
    const double logp =
        RowLogProb(head, o, u + static_cast<int64_t>(r) * a_dim, d_mean.data(), d_raw.data());
    const double raw_log_ratio = logp - old_logp[r];
    const double log_ratio = std::clamp(raw_log_ratio, -kMaxLogRatio, kMaxLogRatio);
    const double ratio = std::exp(log_ratio);
    const double a = adv[r];
    const double pg_plain = -a * ratio;
    const double pg_clipped = -a * std::clamp(ratio, 1.0 - clip, 1.0 + clip);
    // the max picks the branch; only the unclipped one depends on the parameters.
    const double d_logp = pg_plain >= pg_clipped && log_ratio == raw_log_ratio ? -a * ratio : 0.0;
    double entropy = 0.0;
    for (int i = 0; i < a_dim; ++i) entropy += head.LogStd(o[a_dim + i]) + kHalfLog2PiE;
    s.policy_loss += std::max(pg_plain, pg_clipped);
    s.entropy += entropy;
    s.approx_kl += (ratio - 1.0) - log_ratio;
    s.clip_frac += std::abs(ratio - 1.0) > clip ? 1.0 : 0.0;
    if (dout != nullptr) {
      T* d = dout + r * row_width;
      for (int i = 0; i < a_dim; ++i) {
        const double t = std::tanh(static_cast<double>(o[a_dim + i]));
        const double d_ent = half_range * (1.0 - t * t);  // ∂entropy/∂raw
        d[i] = static_cast<T>(norm * d_logp * d_mean[i]);
        d[a_dim + i] = static_cast<T>(norm * (d_logp * d_raw[i] - ent * d_ent));
      }
    }
  }
  const double n = norm;
  s.policy_loss *= n;
  s.entropy *= n;
  s.approx_kl *= n;
  s.clip_frac *= n;
  s.loss = s.policy_loss - ent * s.entropy;
  return s;
}

#define LEMCA_NN_INSTANTIATE_TANH_GAUSSIAN(T)                                                \
  template void LogProb<T>(const TanhGaussian&, const T*, const T*, int, T*);                \
  template void Entropy<T>(const TanhGaussian&, const T*, int, T*);                          \
  template PpoLossStats PpoActorLoss<T>(const TanhGaussian&, const PpoLossConfig&, const T*, \
                                        const T*, const T*, const T*, int, T, T*, int);
LEMCA_NN_INSTANTIATE_TANH_GAUSSIAN(float)
LEMCA_NN_INSTANTIATE_TANH_GAUSSIAN(double)
#undef LEMCA_NN_INSTANTIATE_TANH_GAUSSIAN

}  // namespace lemca::nn
