// The actor head: a tanh-squashed diagonal Gaussian with state-dependent std on an MLP output
// row [mean (A), raw log-std (A)]. u ~ N(mean, σ²), action a = tanh(u) in (-1, 1)^A.
// log σ = min + (max - min) (tanh(raw) + 1) / 2, a smooth squash into [min, max] that never
// cuts the gradient off. The pre-tanh sample u is what the rollout buffer stores: log-probs are
// evaluated at u, never through atanh(a).
//   log π(a) = Σ_i [ log N(u_i; mean_i, σ_i) - log(1 - tanh² u_i) ],
//   log(1 - tanh² u) = 2 (log 2 - u - softplus(-2u))   (stable for any u).
// The entropy is the Gaussian entropy of u, Σ_i (log σ_i + ½ log 2πe): the tanh term has no
// closed form and the PPO bonus only needs a monotone handle on σ.
#pragma once

#include <initializer_list>  // engine/core/rng.h uses one without including it

#include "engine/core/rng.h"

namespace lemca::nn {

struct TanhGaussian {
  int action_dim = 1;
  double log_std_min = -5.0;
  double log_std_max = 2.0;

  int out_dim() const { return 2 * action_dim; }
  // log σ of a raw head output.
  double LogStd(double raw) const;
  // The raw output whose log σ is log_std (to initialise the output bias); log_std must lie
  // strictly inside (log_std_min, log_std_max).
  double RawForLogStd(double log_std) const;
};

// One row: draws u = mean + σ ε (ε from rng), a = tanh(u); returns log π(a).
// out (2A), u (A), a (A).
float SampleRow(const TanhGaussian& head, const float* out, Rng* rng, float* u, float* a);
// A batch with one stream per row (rngs (batch), e.g. the environments' streams).
// out (batch, 2A), u (batch, A), a (batch, A), logp (batch).
void Sample(const TanhGaussian& head, const float* out, int batch, Rng* rngs, float* u, float* a,
            float* logp);
// Deterministic evaluation action a = tanh(mean).  out (batch, 2A), a (batch, A).
void DeterministicAction(const TanhGaussian& head, const float* out, int batch, float* a);

// logp (batch) = log π(tanh u | out).  out (batch, 2A), u (batch, A).
template <typename T>
void LogProb(const TanhGaussian& head, const T* out, const T* u, int batch, T* logp);
// entropy (batch) of the Gaussian over u.
template <typename T>
void Entropy(const TanhGaussian& head, const T* out, int batch, T* entropy);

struct PpoLossConfig {
  double clip = 0.2;       // ε of the clipped surrogate
  double ent_coef = 1e-3;  // entropy bonus coefficient
};

// Each field is norm · Σ_rows; with norm = 1 / minibatch rows, chunk results add up to means.
struct PpoLossStats {
  double loss = 0.0;         // policy_loss - ent_coef · entropy (what the gradient is of)
  double policy_loss = 0.0;  // max(-adv r, -adv clip(r, 1 - ε, 1 + ε)), r = π / π_old
  double entropy = 0.0;
  double approx_kl = 0.0;  // (r - 1) - log r
  double clip_frac = 0.0;  // |r - 1| > ε
  PpoLossStats& operator+=(const PpoLossStats& o);
};

// PPO clipped surrogate with entropy bonus on a chunk of rows, and its gradient
// dout (batch, stride) = ∂loss/∂out in each row's first 2A columns (the others untouched).
// out (batch, stride), u (batch, A), old_logp (batch), adv (batch, normalised by the caller);
// stride 0 means 2A (rows that are the head's output alone). log r is clamped to ±20 so one
// stale row cannot overflow the loss.
template <typename T>
PpoLossStats PpoActorLoss(const TanhGaussian& head, const PpoLossConfig& config, const T* out,
                          const T* u, const T* old_logp, const T* adv, int batch, T norm, T* dout,
                          int stride = 0);

}  // namespace lemca::nn
