// The numeric contract of lemca_nn. The library is built once per x86-64 level and the dynamic
// loader picks the highest level the cpu runs (CMakeLists.txt); the kernels of one level (SIMD
// width, fused multiply-adds, Eigen's GEMM blocking with the cache sizes pinned below) give
// bit-identical results on every cpu that loads it, and different last bits across levels.
#pragma once

namespace lemca::nn {

// "x86-64", "x86-64-v3" or "x86-64-v4": the level of the copy this process loaded.
const char* KernelLevel();

// The cache sizes Eigen's GEMM blocking is computed from, pinned at load instead of queried
// from the cpu (another cpu's caches would cut the GEMMs into other blocks): those of the host
// the regression values were measured on.
inline constexpr long kL1CacheBytes = 48 * 1024;
inline constexpr long kL2CacheBytes = 1024 * 1024;
inline constexpr long kL3CacheBytes = 32 * 1024 * 1024;

}  // namespace lemca::nn
