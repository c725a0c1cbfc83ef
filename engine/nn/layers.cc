// Layer kernels on Eigen maps (see layers.h for the shapes).
#include "engine/nn/layers.h"

#include <algorithm>
#include <cmath>

#include "engine/nn/eigen_maps.h"
#include "engine/nn/vec.h"

namespace lemca::nn {

template <typename T>
void MatMul(const T* a, const T* b, int m, int k, int n, T* c) {
  if (m == 0 || n == 0) return;
  MatrixMap<T> cm(c, m, n);
  cm.noalias() = ConstMatrixMap<T>(a, m, k) * ConstMatrixMap<T>(b, k, n);
}

// y starts as the broadcast bias and the GEMM accumulates into it (an assigning GEMM would
// zero y first and need a second pass for the bias).
template <typename T>
void LinearForward(const T* x, const T* w, const T* b, int n, int in, int out, T* y) {
  if (n == 0) return;
  for (int r = 0; r < n; ++r) std::copy(b, b + out, y + static_cast<int64_t>(r) * out);
  MatrixMap<T>(y, n, out).noalias() += ConstMatrixMap<T>(x, n, in) * ConstMatrixMap<T>(w, in, out);
}

template <typename T>
void LinearBackward(const T* x, const T* w, const T* dy, int n, int in, int out, T* dx, T* dw,
                    T* db) {
  if (n == 0) return;
  const ConstMatrixMap<T> dym(dy, n, out);
  if (dx != nullptr) {
    MatrixMap<T>(dx, n, in).noalias() = dym * ConstMatrixMap<T>(w, in, out).transpose();
  }
  MatrixMap<T>(dw, in, out).noalias() += ConstMatrixMap<T>(x, n, in).transpose() * dym;
  for (int r = 0; r < n; ++r) {
    const T* dyr = dy + static_cast<int64_t>(r) * out;
    for (int j = 0; j < out; ++j) db[j] += dyr[j];
  }
}

// the elementwise kernels run on whole packets (vec.h), so each value depends only on its
// inputs, never on buffer addresses or batch neighbours.
template <typename T>
void SiluForward(const T* z, int n, int d, T* s) {
  using namespace Eigen::internal;
  vec::Map(z, static_cast<int64_t>(n) * d, s,
           [](const vec::Packet<T>& v) { return pmul(v, vec::Logistic<T>(v)); });
}

template <typename T>
void SiluBackward(const T* z, const T* ds, int n, int d, T* dz) {
  using namespace Eigen::internal;
  const vec::Packet<T> one = vec::Set<T>(T(1));
  vec::Map2(z, ds, static_cast<int64_t>(n) * d, dz,
            [&](const vec::Packet<T>& zv, const vec::Packet<T>& g) {
              const vec::Packet<T> sig = vec::Logistic<T>(zv);
              return pmul(pmul(g, sig), padd(one, pmul(zv, psub(one, sig))));
            });
}

template <typename T>
void LayerNormForward(const T* x, const T* g, const T* beta, int n, int d, T* y, T* xhat, T* rstd) {
  using namespace Eigen::internal;
  using P = vec::Packet<T>;
  constexpr int L = vec::kLanes<T>;
  for (int r = 0; r < n; ++r) {
    const int64_t o = static_cast<int64_t>(r) * d;
    const T* xr = x + o;
    const T mean = vec::Sum(xr, d) / T(d);
    const P pm = vec::Set<T>(mean);
    const T var = vec::Sum2(xr, xr, d,
                            [&](const P& a, const P&) {
                              const P c = psub(a, pm);
                              return pmul(c, c);
                            }) /
                  T(d);
    const T rs = T(1) / std::sqrt(var + T(kLayerNormEps));
    if (xhat != nullptr) rstd[r] = rs;
    const P prs = vec::Set<T>(rs);
    // y = g xhat + beta, xhat = (x - mean) rstd.
    for (int j = 0; j < d; j += L) {
      const int m = std::min(L, d - j);
      const P h = pmul(psub(m == L ? vec::Load(xr + j) : vec::LoadTail(xr + j, m), pm), prs);
      const P gv = m == L ? vec::Load(g + j) : vec::LoadTail(g + j, m);
      const P bv = m == L ? vec::Load(beta + j) : vec::LoadTail(beta + j, m);
      const P yv = padd(pmul(gv, h), bv);
      if (m == L) {
        if (xhat != nullptr) vec::Store(xhat + o + j, h);
        vec::Store(y + o + j, yv);
      } else {
        if (xhat != nullptr) vec::StoreTail(xhat + o + j, h, m);
        vec::StoreTail(y + o + j, yv, m);
      }
    }
  }
}

template <typename T>
void LayerNormBackward(const T* xhat, const T* rstd, const T* g, const T* dy, int n, int d, T* dx,
                       T* dg, T* dbeta) {
  using namespace Eigen::internal;
  using P = vec::Packet<T>;
  constexpr int L = vec::kLanes<T>;
  auto load = [](const T* p, int m) { return m == L ? vec::Load(p) : vec::LoadTail(p, m); };
  auto store = [](T* p, const P& v, int m) {
    if (m == L) {
      vec::Store(p, v);
    } else {
      vec::StoreTail(p, v, m);
    }
  };
  for (int r = 0; r < n; ++r) {
    const int64_t o = static_cast<int64_t>(r) * d;
    const T* hr = xhat + o;
    const T* dyr = dy + o;
    // pass 1: Σ dxhat and Σ dxhat xhat (dxhat = dy g; padded lanes of dy are 0), and the
    // scale / shift gradients.
    P sum_dh = vec::Set<T>(T(0)), sum_dhh = vec::Set<T>(T(0));
    for (int j = 0; j < d; j += L) {
      const int m = std::min(L, d - j);
      const P dyv = load(dyr + j, m), hv = load(hr + j, m);
      const P dh = pmul(dyv, load(g + j, m));
      sum_dh = padd(sum_dh, dh);
      sum_dhh = padd(sum_dhh, pmul(dh, hv));
      store(dg + j, padd(load(dg + j, m), pmul(dyv, hv)), m);
      store(dbeta + j, padd(load(dbeta + j, m), dyv), m);
    }
    const P mean_dh = vec::Set<T>(predux(sum_dh) / T(d));
    const P mean_dhh = vec::Set<T>(predux(sum_dhh) / T(d));
    const P rs = vec::Set<T>(rstd[r]);
    // pass 2: dx = rstd (dxhat - mean(dxhat) - xhat mean(dxhat xhat)); dx may alias dy.
    for (int j = 0; j < d; j += L) {
      const int m = std::min(L, d - j);
      const P dh = pmul(load(dyr + j, m), load(g + j, m));
      const P hv = load(hr + j, m);
      store(dx + o + j, pmul(rs, psub(psub(dh, mean_dh), pmul(hv, mean_dhh))), m);
    }
  }
}

// the float kernels train and infer; the double ones check gradients in the tests.
#define LEMCA_NN_INSTANTIATE_LAYERS(T)                                                      \
  template void MatMul<T>(const T*, const T*, int, int, int, T*);                           \
  template void LinearForward<T>(const T*, const T*, const T*, int, int, int, T*);          \
  template void LinearBackward<T>(const T*, const T*, const T*, int, int, int, T*, T*, T*); \
  template void SiluForward<T>(const T*, int, int, T*);                                     \
  template void SiluBackward<T>(const T*, const T*, int, int, T*);                          \
  template void LayerNormForward<T>(const T*, const T*, const T*, int, int, T*, T*, T*);    \
  template void LayerNormBackward<T>(const T*, const T*, const T*, const T*, int, int, T*, T*, T*);
LEMCA_NN_INSTANTIATE_LAYERS(float)
LEMCA_NN_INSTANTIATE_LAYERS(double)
#undef LEMCA_NN_INSTANTIATE_LAYERS

}  // namespace lemca::nn
