// A batched MLP on one flat parameter buffer (llm.c style):
//   depth hidden layers  Linear -> SiLU -> LayerNorm (post-activation, learnable scale/shift),
//   then an output Linear.
// Inputs and outputs are row-major (batch, features). Forward and Backward are const on the
// parameters, so several threads may run them at once on disjoint row slices, each with its own
// MlpCache and gradient buffer (see parallel.h). BasicMlp<double> exists for gradient checks.
#pragma once

#include <cstdint>
#include <initializer_list>  // engine/core/rng.h uses one without including it
#include <span>
#include <type_traits>
#include <vector>

#include "engine/core/rng.h"
#include "engine/nn/params.h"

namespace lemca::nn {

struct MlpConfig {
  int in = 0;                               // input features
  int out = 0;                              // output features
  int hidden = 64;                          // width of every hidden layer
  int depth = 3;                            // number of hidden layers (0: a single Linear)
  bool layer_norm = true;                   // LayerNorm after each hidden SiLU
  double hidden_gain = 1.4142135623730951;  // orthogonal-init gain of hidden weights (sqrt 2)
  double out_gain = 0.01;                   // orthogonal-init gain of the output weights (0: zeros)
};

// Activations of one forward pass, kept for Backward. Buffers grow to the largest batch seen
// and are reused, so a cache kept per thread allocates only on its first use.
template <typename T>
struct MlpCache {
  int batch = 0;
  std::vector<T> x;     // (batch, in) copy of the input
  std::vector<T> z;     // (depth, batch, hidden) pre-activations
  std::vector<T> xhat;  // (depth, batch, hidden) LayerNorm-normalised SiLU outputs
  std::vector<T> rstd;  // (depth, batch) LayerNorm 1/std
  std::vector<T> h;     // (depth, batch, hidden) hidden-layer outputs
  std::vector<T> dh0;   // (batch, max(in, hidden)) backward scratch
  std::vector<T> dh1;   // (batch, max(in, hidden)) backward scratch
};

template <typename T>
class BasicMlp {
 public:
  BasicMlp() = default;
  // Validates the config (throws lemca::Error naming the bad field) and initialises: hidden
  // and output weights orthogonal with their gains, biases and shifts 0, scales 1.
  BasicMlp(const MlpConfig& config, Rng* rng);

  const MlpConfig& config() const { return config_; }
  int64_t num_params() const { return static_cast<int64_t>(params_.size()); }
  std::span<T> params() { return params_; }
  std::span<const T> params() const { return params_; }
  std::span<T> grads() { return grads_; }
  std::span<const T> grads() const { return grads_; }
  const std::vector<ParamSlice>& slices() const { return slices_; }
  // The slice of the output bias (e.g. to set an actor's initial log-std).
  const ParamSlice& output_bias() const { return slices_.back(); }
  ParamBlock block() requires std::is_same_v<T, float> { return {params_, grads_, slices_}; }
  void ZeroGrad();

  // y (batch, out) from x (batch, in). With a cache, keeps what Backward needs; without one,
  // runs inference on a per-thread scratch buffer.
  void Forward(const T* x, int batch, T* y, MlpCache<T>* cache) const;
  // Backpropagates dy (cache->batch, out): accumulates parameter gradients into grads
  // (num_params long) and writes dx (batch, in) unless dx is null.
  void Backward(MlpCache<T>* cache, const T* dy, T* dx, T* grads) const;
  // The same, accumulating into this network's own gradient buffer.
  void Backward(MlpCache<T>* cache, const T* dy, T* dx) { Backward(cache, dy, dx, grads_.data()); }

  // GEMM floating-point operations of one row's forward pass (2 in out per Linear).
  int64_t ForwardFlopsPerRow() const;

 private:
  struct Layer {
    int in = 0, out = 0;
    int64_t w = 0, b = 0, g = -1, beta = -1;  // offsets into params_ (g, beta: -1 if no norm)
  };
  void AddSlice(const char* name, ParamKind kind, int rows, int cols, int64_t* offset);

  MlpConfig config_;
  std::vector<Layer> layers_;  // depth hidden layers, then the output layer
  std::vector<ParamSlice> slices_;
  std::vector<T> params_;  // (num_params) all tensors, layer by layer
  std::vector<T> grads_;   // (num_params) same layout
};

using Mlp = BasicMlp<float>;

}  // namespace lemca::nn
