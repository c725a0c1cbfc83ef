// Explicit, seedable random streams. One stream per (seed, stream index), so results never
// depend on thread scheduling: a batch of environments derives env i's stream from
// (seed, i), a planner derives sample k's stream from (seed, iteration, k).
#pragma once

#include <cmath>
#include <cstdint>
#include <initializer_list>

namespace lemca {

// splitmix64 step: a bijective mixer used to derive stream seeds.
inline uint64_t SplitMix64(uint64_t* state) {
  uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Hashes a seed and up to three stream coordinates into one 64-bit stream key.
inline uint64_t StreamKey(uint64_t seed, uint64_t a, uint64_t b = 0, uint64_t c = 0) {
  uint64_t s = seed;
  uint64_t k = SplitMix64(&s);
  for (uint64_t v : {a, b, c}) {
    s = k ^ (v * 0xd1342543de82ef95ULL + 0x2545f4914f6cdd1dULL);
    k = SplitMix64(&s);
  }
  return k;
}

// xoshiro256++ generator with uniform and normal draws.
class Rng {
 public:
  explicit Rng(uint64_t key = 0) { Seed(key); }
  Rng(uint64_t seed, uint64_t a, uint64_t b = 0, uint64_t c = 0) { Seed(StreamKey(seed, a, b, c)); }

  void Seed(uint64_t key) {
    uint64_t s = key;
    for (auto& w : s_) w = SplitMix64(&s);
    has_spare_ = false;
  }

  uint64_t NextU64() {
    const uint64_t result = Rotl(s_[0] + s_[3], 23) + s_[0];
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }

  // uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // uniform integer in [0, n).
  uint64_t Below(uint64_t n) { return n == 0 ? 0 : NextU64() % n; }

  // standard normal by the polar box-muller method (one spare kept).
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, q;
    do {
      u = 2.0 * Uniform() - 1.0;
      v = 2.0 * Uniform() - 1.0;
      q = u * u + v * v;
    } while (q >= 1.0 || q == 0.0);
    const double f = std::sqrt(-2.0 * std::log(q) / q);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }

 private:
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace lemca
