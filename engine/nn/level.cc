// The level this copy was compiled for (a definition from CMakeLists.txt) and the cache pin.
#include "engine/nn/level.h"

#include <Eigen/Core>

namespace lemca::nn {
namespace {

// runs when the library is loaded, before any GEMM.
const bool kCachesPinned = [] {
  Eigen::setCpuCacheSizes(kL1CacheBytes, kL2CacheBytes, kL3CacheBytes);
  return true;
}();

}  // namespace

const char* KernelLevel() { return LEMCA_NN_LEVEL; }

}  // namespace lemca::nn
