// Softmax, soft-target cross-entropy and argmax, row by row with max-subtraction.
#include "engine/nn/softmax.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace lemca::nn {

template <typename T>
void Softmax(const T* logits, int batch, int n, T* probs) {
  for (int r = 0; r < batch; ++r) {
    const T* l = logits + static_cast<int64_t>(r) * n;
    T* p = probs + static_cast<int64_t>(r) * n;
    const T mx = *std::max_element(l, l + n);
    T sum = 0;
    for (int k = 0; k < n; ++k) sum += (p[k] = std::exp(l[k] - mx));
    const T inv = T(1) / sum;
    for (int k = 0; k < n; ++k) p[k] *= inv;
  }
}

template <typename T>
double SoftmaxCrossEntropy(const T* logits, const T* targets, int batch, int n, T norm,
                           T* dlogits) {
  double total = 0.0;
  for (int r = 0; r < batch; ++r) {
    const T* l = logits + static_cast<int64_t>(r) * n;
    const T* t = targets + static_cast<int64_t>(r) * n;
    // log-sum-exp with the row max taken out.
    const T mx = *std::max_element(l, l + n);
    T sum = 0;
    for (int k = 0; k < n; ++k) sum += std::exp(l[k] - mx);
    const T lse = mx + std::log(sum);
    double row = 0.0;
    T tsum = 0;
    for (int k = 0; k < n; ++k) {
      row -= static_cast<double>(t[k]) * (l[k] - lse);
      tsum += t[k];
    }
    total += row;
    if (dlogits != nullptr) {
      T* d = dlogits + static_cast<int64_t>(r) * n;
      for (int k = 0; k < n; ++k) d[k] = norm * (std::exp(l[k] - lse) * tsum - t[k]);
    }
  }
  return total * static_cast<double>(norm);
}

template <typename T>
void Argmax(const T* logits, int batch, int n, int* index) {
  for (int r = 0; r < batch; ++r) {
    const T* l = logits + static_cast<int64_t>(r) * n;
    index[r] = static_cast<int>(std::max_element(l, l + n) - l);
  }
}

#define LEMCA_NN_INSTANTIATE_SOFTMAX(T)                                        \
  template void Softmax<T>(const T*, int, int, T*);                            \
  template double SoftmaxCrossEntropy<T>(const T*, const T*, int, int, T, T*); \
  template void Argmax<T>(const T*, int, int, int*);
LEMCA_NN_INSTANTIATE_SOFTMAX(float)
LEMCA_NN_INSTANTIATE_SOFTMAX(double)
#undef LEMCA_NN_INSTANTIATE_SOFTMAX

}  // namespace lemca::nn
