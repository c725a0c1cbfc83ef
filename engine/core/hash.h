// The one 64-bit hash of lemca: FNV-1a over bytes. Job fingerprints, design fingerprints
// (stored in checkpoint.h5 and train.h5), the prompt-set hash and the report's content hash
// all use it, so equal bytes hash equal everywhere. Not cryptographic: it detects change, it
// does not resist an adversary.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace lemca {

inline constexpr uint64_t kHashSeed = 0xcbf29ce484222325ULL;  // the FNV-1a offset basis

// FNV-1a of `bytes`, continued from `h` (so Hash64(b, Hash64(a)) == Hash64(a + b)).
constexpr uint64_t Hash64(std::string_view bytes, uint64_t h = kHashSeed) {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;  // the FNV 64-bit prime
  }
  return h;
}

// 16 lowercase hex digits, most significant first.
inline std::string Hex64(uint64_t v) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) out[static_cast<size_t>(i)] = kDigits[v & 15];
  return out;
}

// Hex64(Hash64(bytes)).
inline std::string HashHex(std::string_view bytes) { return Hex64(Hash64(bytes)); }

}  // namespace lemca
