// Flat parameter buffers. A network owns one contiguous parameter buffer and one gradient buffer
// of the same length; a ParamSlice names one tensor inside them (offset, shape, kind). The kind
// decides the optimizer treatment: weight matrices get decoupled weight decay, every other
// tensor (biases, LayerNorm scales and shifts) gets plain Adam.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace lemca::nn {

enum class ParamKind { kWeight, kBias, kNormScale, kNormShift };

// True for the kinds that receive weight decay.
inline bool Decays(ParamKind kind) { return kind == ParamKind::kWeight; }

struct ParamSlice {
  std::string name;  // e.g. "hidden0.weight", "out.bias"
  ParamKind kind = ParamKind::kWeight;
  int64_t offset = 0;  // first element in the flat buffer
  int rows = 0;        // a matrix is (rows, cols) row-major; a vector has rows = 1
  int cols = 0;
  int64_t size() const { return static_cast<int64_t>(rows) * cols; }
};

// One network's buffers as the optimizer sees them: params and grads have equal length and
// the slices tile them.
struct ParamBlock {
  std::span<float> params;
  std::span<float> grads;
  std::span<const ParamSlice> slices;
};

}  // namespace lemca::nn
