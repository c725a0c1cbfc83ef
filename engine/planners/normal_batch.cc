// Built with -O3 -fno-math-errno like the rollout kernel, cloned for AVX-512 / AVX2 / x86-64.
#include "engine/planners/normal_batch.h"

#include <bit>
#include <cmath>

namespace lemca::planners {
namespace {

// ln x for x in (0, 1]: x = m 2^e with m in [sqrt(1/2), sqrt(2)), ln m by the atanh series.
inline float LogUnit(float x) {
  const int32_t bits = std::bit_cast<int32_t>(x);
  int32_t e = ((bits >> 23) & 0xff) - 127;
  float m = std::bit_cast<float>((bits & 0x7fffff) | 0x3f800000);  // [1, 2)
  const bool high = m > 1.41421356f;
  m = high ? 0.5f * m : m;
  e = high ? e + 1 : e;
  const float t = (m - 1.0f) / (m + 1.0f), t2 = t * t;  // |t| <= 0.1716
  const float series =
      2.0f * t * (1.0f + t2 * (1.0f / 3 + t2 * (1.0f / 5 + t2 * (1.0f / 7 + t2 * (1.0f / 9)))));
  return series + float(e) * 0.69314718f;
}

[[gnu::target_clones("avx512f", "avx2", "default")]] void BoxMuller(const uint64_t* bits, int pairs,
                                                                    float* out) {
  const float kScale = 1.0f / 16777216.0f;  // 2^-24
  const float kQuarter = 1.57079633f;       // pi / 2
#pragma GCC ivdep
  for (int p = 0; p < pairs; ++p) {
    const uint64_t b = bits[p];
    const uint32_t hi = static_cast<uint32_t>(b >> 32), lo = static_cast<uint32_t>(b);
    const float u1 = float((hi >> 8) + 1) * kScale;  // (0, 1]
    const float r = std::sqrt(-2.0f * LogUnit(u1));
    const uint32_t quarter = lo >> 30;
    const float a = float((lo >> 6) & 0xffffff) * kScale * kQuarter;  // [0, pi/2)
    const float a2 = a * a;
    const float s =
        a * (1.0f - a2 * (1.0f / 6 -
                          a2 * (1.0f / 120 - a2 * (1.0f / 5040 - a2 * (1.0f / 362880 -
                                                                       a2 * (1.0f / 39916800))))));
    const float c =
        1.0f -
        a2 * (0.5f -
              a2 * (1.0f / 24 -
                    a2 * (1.0f / 720 -
                          a2 * (1.0f / 40320 - a2 * (1.0f / 3628800 - a2 * (1.0f / 479001600))))));
    // rotate (c, s) by the quarter turns.
    const float x = quarter == 0 ? c : quarter == 1 ? -s : quarter == 2 ? -c : s;
    const float y = quarter == 0 ? s : quarter == 1 ? c : quarter == 2 ? -s : -c;
    out[2 * p] = r * x;
    out[2 * p + 1] = r * y;
  }
}

}  // namespace

void FillNormals(Rng* rng, int n, std::vector<uint64_t>* bits, float* out) {
  const int pairs = (n + 1) / 2;
  bits->resize(pairs);
  for (int p = 0; p < pairs; ++p) (*bits)[p] = rng->NextU64();
  if (n % 2 == 0) {
    BoxMuller(bits->data(), pairs, out);
    return;
  }
  // an odd count: the last pair's second value is dropped.
  float tail[2];
  BoxMuller(bits->data(), pairs - 1, out);
  BoxMuller(bits->data() + pairs - 1, 1, tail);
  out[n - 1] = tail[0];
}

}  // namespace lemca::planners
