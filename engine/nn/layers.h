// The layer kernels an MLP is made of, on row-major (batch, features) buffers. Each is
// instantiated for float (training and inference) and double (gradient checks in the tests).
// Backward kernels accumulate parameter gradients (+=) and overwrite input gradients (=).
// None of them allocates; GEMMs are Eigen's, single-threaded (parallelism is over row chunks,
// see parallel.h).
#pragma once

#include <cstdint>

namespace lemca::nn {

// c = a b.  a (m, k), b (k, n), c (m, n), all row-major. The library's GEMM, also the
// baseline the benchmarks compare against.
template <typename T>
void MatMul(const T* a, const T* b, int m, int k, int n, T* c);

// y = x w + b.  x (n, in), w (in, out), b (out), y (n, out).
template <typename T>
void LinearForward(const T* x, const T* w, const T* b, int n, int in, int out, T* y);

// dw += xᵀ dy, db += Σ_rows dy, and dx = dy wᵀ when dx is not null.
template <typename T>
void LinearBackward(const T* x, const T* w, const T* dy, int n, int in, int out, T* dx, T* dw,
                    T* db);

// s = silu(z) = z σ(z), row by row.  z, s (n, d); s may alias z.
template <typename T>
void SiluForward(const T* z, int n, int d, T* s);

// dz = ds σ(z) (1 + z (1 - σ(z))).  z, ds, dz (n, d); dz may alias ds.
template <typename T>
void SiluBackward(const T* z, const T* ds, int n, int d, T* dz);

// LayerNorm over the feature axis with learnable scale g and shift beta:
// xhat = (x - mean) rstd, rstd = 1 / sqrt(var + eps) (biased variance), y = g xhat + beta.
// x, y (n, d); xhat (n, d) and rstd (n) are kept for the backward pass and may be null for
// inference. y may alias x.
inline constexpr double kLayerNormEps = 1e-5;
template <typename T>
void LayerNormForward(const T* x, const T* g, const T* beta, int n, int d, T* y, T* xhat, T* rstd);

// dx = rstd (dxhat - mean(dxhat) - xhat mean(dxhat xhat)) with dxhat = dy g;
// dg += Σ_rows dy xhat, dbeta += Σ_rows dy.  dx may alias dy.
template <typename T>
void LayerNormBackward(const T* xhat, const T* rstd, const T* g, const T* dy, int n, int d, T* dx,
                       T* dg, T* dbeta);

}  // namespace lemca::nn
