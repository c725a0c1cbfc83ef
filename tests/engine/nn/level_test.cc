// The loader picks the copy of lemca_nn for the highest x86-64 level the cpu runs, as glibc
// defines the levels (the features glibc reports active, so GLIBC_TUNABLES masks count).
#include "engine/nn/level.h"

#include <sys/platform/x86.h>

#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <string>

namespace lemca::nn {
namespace {

std::string HighestLevel() {
  const bool v3 = CPU_FEATURE_ACTIVE(AVX) && CPU_FEATURE_ACTIVE(AVX2) && CPU_FEATURE_ACTIVE(BMI1) &&
                  CPU_FEATURE_ACTIVE(BMI2) && CPU_FEATURE_ACTIVE(F16C) && CPU_FEATURE_ACTIVE(FMA) &&
                  CPU_FEATURE_ACTIVE(LZCNT) && CPU_FEATURE_ACTIVE(MOVBE) &&
                  CPU_FEATURE_ACTIVE(OSXSAVE);
  const bool v4 = v3 && CPU_FEATURE_ACTIVE(AVX512F) && CPU_FEATURE_ACTIVE(AVX512BW) &&
                  CPU_FEATURE_ACTIVE(AVX512CD) && CPU_FEATURE_ACTIVE(AVX512DQ) &&
                  CPU_FEATURE_ACTIVE(AVX512VL);
  return v4 ? "x86-64-v4" : v3 ? "x86-64-v3" : "x86-64";
}

TEST_CASE("the process runs the kernels of the highest x86-64 level the cpu supports",
          "[nn][level]") {
  CHECK(std::string(KernelLevel()) == HighestLevel());
}

TEST_CASE("Eigen's GEMM blocking uses the pinned cache sizes, not the cpu's", "[nn][level]") {
  // loading lemca_nn pinned them; this process shares Eigen's one setting with the library.
  CHECK(Eigen::l1CacheSize() == kL1CacheBytes);
  CHECK(Eigen::l2CacheSize() == kL2CacheBytes);
  CHECK(Eigen::l3CacheSize() == kL3CacheBytes);
}

}  // namespace
}  // namespace lemca::nn
