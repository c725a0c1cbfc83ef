// Elementwise maps and row reductions on Eigen's SIMD packets, for this folder's .cc files only.
// Every element goes through the packet path (a short tail is padded into one packet), and
// sums run over whole packets from index 0 in a fixed order. Eigen's own array loops instead
// peel a few scalar elements until the data is aligned, so their exp and sum results depend on
// buffer addresses; these loops make every result a function of the values and shapes alone.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>

namespace lemca::nn::vec {

template <typename T>
using Packet = typename Eigen::internal::packet_traits<T>::type;
template <typename T>
inline constexpr int kLanes = Eigen::internal::unpacket_traits<Packet<T>>::size;

template <typename T>
Packet<T> Load(const T* p) {
  return Eigen::internal::ploadu<Packet<T>>(p);
}
template <typename T>
void Store(T* p, const Packet<T>& v) {
  Eigen::internal::pstoreu(p, v);
}
template <typename T>
Packet<T> Set(T v) {
  return Eigen::internal::pset1<Packet<T>>(v);
}
template <typename T>
Packet<T> LoadTail(const T* p, int64_t count) {  // count < kLanes, zero padded
  alignas(64) T buf[kLanes<T>] = {};
  std::copy(p, p + count, buf);
  return Load(buf);
}
template <typename T>
void StoreTail(T* p, const Packet<T>& v, int64_t count) {
  alignas(64) T buf[kLanes<T>];
  Store(buf, v);
  std::copy(buf, buf + count, p);
}

// out[i] = f(a[i]) with f on packets; out may alias a.
template <typename T, typename F>
void Map(const T* a, int64_t n, T* out, F f) {
  constexpr int L = kLanes<T>;
  int64_t i = 0;
  for (; i + L <= n; i += L) Store(out + i, f(Load(a + i)));
  if (i < n) StoreTail(out + i, f(LoadTail(a + i, n - i)), n - i);
}

// out[i] = f(a[i], b[i]); out may alias a or b.
template <typename T, typename F>
void Map2(const T* a, const T* b, int64_t n, T* out, F f) {
  constexpr int L = kLanes<T>;
  int64_t i = 0;
  for (; i + L <= n; i += L) Store(out + i, f(Load(a + i), Load(b + i)));
  if (i < n) StoreTail(out + i, f(LoadTail(a + i, n - i), LoadTail(b + i, n - i)), n - i);
}

// Σ_i f(a[i], b[i]): one packet accumulator from index 0, the tail's padded lanes zeroed.
template <typename T, typename F>
T Sum2(const T* a, const T* b, int64_t n, F f) {
  constexpr int L = kLanes<T>;
  Packet<T> acc = Set<T>(T(0));
  int64_t i = 0;
  for (; i + L <= n; i += L) acc = Eigen::internal::padd(acc, f(Load(a + i), Load(b + i)));
  if (i < n) {
    alignas(64) T buf[L] = {};
    StoreTail(buf, f(LoadTail(a + i, n - i), LoadTail(b + i, n - i)), n - i);
    acc = Eigen::internal::padd(acc, Load(buf));
  }
  return Eigen::internal::predux(acc);
}

template <typename T>
T Sum(const T* a, int64_t n) {
  return Sum2(a, a, n, [](const Packet<T>& x, const Packet<T>&) { return x; });
}

// σ(x) = 1 / (1 + exp(-x)) on a packet.
template <typename T>
Packet<T> Logistic(const Packet<T>& x) {
  using namespace Eigen::internal;
  const Packet<T> one = Set<T>(T(1));
  return pdiv(one, padd(one, pexp(pnegate(x))));
}

}  // namespace lemca::nn::vec
