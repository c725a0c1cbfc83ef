// MLP layout, orthogonal initialisation, forward and backward over the layer kernels.
#include "engine/nn/mlp.h"

#include <Eigen/QR>
#include <algorithm>
#include <string>

#include "engine/core/check.h"
#include "engine/nn/layers.h"

namespace lemca::nn {
namespace {

void CheckConfig(const MlpConfig& c) {
  auto fail = [](const std::string& what) { throw Error("mlp config: " + what); };
  if (c.in <= 0) fail("in must be positive, got " + std::to_string(c.in));
  if (c.out <= 0) fail("out must be positive, got " + std::to_string(c.out));
  if (c.depth < 0) fail("depth must be >= 0, got " + std::to_string(c.depth));
  if (c.depth > 0 && c.hidden <= 0)
    fail("hidden must be positive, got " + std::to_string(c.hidden));
  if (!(c.hidden_gain >= 0.0) || !(c.out_gain >= 0.0)) fail("init gains must be >= 0");
}

// an orthogonal (rows, cols) matrix times gain: QR of a gaussian matrix, with the signs of R's
// diagonal folded into Q so the draw is uniform over orthogonal matrices.
void Orthogonal(int rows, int cols, double gain, Rng* rng, double* out) {
  const int tall = std::max(rows, cols), narrow = std::min(rows, cols);
  Eigen::MatrixXd a(tall, narrow);
  for (int j = 0; j < narrow; ++j)
    for (int i = 0; i < tall; ++i) a(i, j) = rng->Normal();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(tall, narrow);
  const Eigen::MatrixXd r = qr.matrixQR().topRows(narrow).triangularView<Eigen::Upper>();
  for (int j = 0; j < narrow; ++j)
    if (r(j, j) < 0.0) q.col(j) = -q.col(j);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) out[i * cols + j] = gain * (rows >= cols ? q(i, j) : q(j, i));
}

template <typename T>
void Grow(std::vector<T>* v, int64_t n) {
  if (static_cast<int64_t>(v->size()) < n) v->resize(n);
}

}  // namespace

template <typename T>
void BasicMlp<T>::AddSlice(const char* name, ParamKind kind, int rows, int cols, int64_t* offset) {
  slices_.push_back({name, kind, *offset, rows, cols});
  *offset += static_cast<int64_t>(rows) * cols;
}

template <typename T>
BasicMlp<T>::BasicMlp(const MlpConfig& config, Rng* rng) : config_(config) {
  CheckConfig(config);
  // layout: hidden{l}.{weight,bias,norm_scale,norm_shift} for each l, then out.{weight,bias}.
  int64_t offset = 0;
  int in = config.in;
  for (int l = 0; l <= config.depth; ++l) {
    const bool output = l == config.depth;
    const int out = output ? config.out : config.hidden;
    const std::string p = output ? "out" : "hidden" + std::to_string(l);
    Layer layer{in, out};
    layer.w = offset;
    AddSlice((p + ".weight").c_str(), ParamKind::kWeight, in, out, &offset);
    layer.b = offset;
    AddSlice((p + ".bias").c_str(), ParamKind::kBias, 1, out, &offset);
    if (!output && config.layer_norm) {
      layer.g = offset;
      AddSlice((p + ".norm_scale").c_str(), ParamKind::kNormScale, 1, out, &offset);
      layer.beta = offset;
      AddSlice((p + ".norm_shift").c_str(), ParamKind::kNormShift, 1, out, &offset);
    }
    layers_.push_back(layer);
    in = out;
  }
  params_.assign(offset, T(0));
  grads_.assign(offset, T(0));

  // weights orthogonal (drawn layer by layer from rng), norm scales 1, everything else 0.
  std::vector<double> w;
  for (int l = 0; l <= config.depth; ++l) {
    const Layer& layer = layers_[l];
    const double gain = l == config.depth ? config.out_gain : config.hidden_gain;
    w.assign(static_cast<size_t>(layer.in) * layer.out, 0.0);
    if (gain > 0.0) Orthogonal(layer.in, layer.out, gain, rng, w.data());
    std::transform(w.begin(), w.end(), params_.begin() + layer.w,
                   [](double v) { return static_cast<T>(v); });
    if (layer.g >= 0) std::fill_n(params_.begin() + layer.g, layer.out, T(1));
  }
}

template <typename T>
void BasicMlp<T>::ZeroGrad() {
  std::fill(grads_.begin(), grads_.end(), T(0));
}

template <typename T>
int64_t BasicMlp<T>::ForwardFlopsPerRow() const {
  int64_t flops = 0;
  for (const Layer& layer : layers_) flops += 2 * static_cast<int64_t>(layer.in) * layer.out;
  return flops;
}

template <typename T>
void BasicMlp<T>::Forward(const T* x, int batch, T* y, MlpCache<T>* cache) const {
  LEMCA_CHECK(batch >= 0, "negative batch");
  const int depth = config_.depth, hidden = config_.hidden;
  const int64_t bh = static_cast<int64_t>(batch) * hidden;
  const T* p = params_.data();
  const T* input = x;

  if (cache == nullptr) {
    // inference: hidden activations ping-pong between two halves of a per-thread scratch.
    static thread_local std::vector<T> scratch;
    Grow(&scratch, 2 * bh);
    for (int l = 0; l < depth; ++l) {
      const Layer& L = layers_[l];
      T* a = scratch.data() + (l % 2) * bh;  // (batch, hidden)
      LinearForward(input, p + L.w, p + L.b, batch, L.in, L.out, a);
      SiluForward(a, batch, hidden, a);
      if (L.g >= 0) {
        LayerNormForward(a, p + L.g, p + L.beta, batch, hidden, a, static_cast<T*>(nullptr),
                         static_cast<T*>(nullptr));
      }
      input = a;
    }
    const Layer& O = layers_[depth];
    LinearForward(input, p + O.w, p + O.b, batch, O.in, O.out, y);
    return;
  }

  // training: keep the input, pre-activations, normalised values and outputs of every layer.
  cache->batch = batch;
  const int64_t bx = static_cast<int64_t>(batch) * config_.in;
  Grow(&cache->x, bx);
  Grow(&cache->z, depth * bh);
  Grow(&cache->h, depth * bh);
  if (config_.layer_norm) {
    Grow(&cache->xhat, depth * bh);
    Grow(&cache->rstd, static_cast<int64_t>(depth) * batch);
  }
  std::copy(x, x + bx, cache->x.begin());
  input = cache->x.data();
  for (int l = 0; l < depth; ++l) {
    const Layer& L = layers_[l];
    T* z = cache->z.data() + l * bh;  // (batch, hidden)
    T* h = cache->h.data() + l * bh;  // (batch, hidden)
    LinearForward(input, p + L.w, p + L.b, batch, L.in, L.out, z);
    SiluForward(z, batch, hidden, h);
    if (L.g >= 0) {
      LayerNormForward(h, p + L.g, p + L.beta, batch, hidden, h, cache->xhat.data() + l * bh,
                       cache->rstd.data() + static_cast<int64_t>(l) * batch);
    }
    input = h;
  }
  const Layer& O = layers_[depth];
  LinearForward(input, p + O.w, p + O.b, batch, O.in, O.out, y);
}

template <typename T>
void BasicMlp<T>::Backward(MlpCache<T>* cache, const T* dy, T* dx, T* grads) const {
  const int batch = cache->batch, depth = config_.depth, hidden = config_.hidden;
  const int64_t bh = static_cast<int64_t>(batch) * hidden;
  const T* p = params_.data();
  const int64_t scratch = static_cast<int64_t>(batch) * std::max(config_.in, hidden);
  Grow(&cache->dh0, scratch);
  Grow(&cache->dh1, scratch);
  T* cur = cache->dh0.data();   // gradient w.r.t. the current layer's output
  T* prev = cache->dh1.data();  // gradient w.r.t. its input

  // output layer: its input is the last hidden output (or x when depth is 0).
  const Layer& O = layers_[depth];
  const T* o_in = depth > 0 ? cache->h.data() + (depth - 1) * bh : cache->x.data();
  LinearBackward(o_in, p + O.w, dy, batch, O.in, O.out, depth > 0 ? cur : dx, grads + O.w,
                 grads + O.b);

  // hidden layers, last to first: LayerNorm, SiLU, Linear.
  for (int l = depth - 1; l >= 0; --l) {
    const Layer& L = layers_[l];
    if (L.g >= 0) {
      LayerNormBackward(cache->xhat.data() + l * bh,
                        cache->rstd.data() + static_cast<int64_t>(l) * batch, p + L.g, cur, batch,
                        hidden, cur, grads + L.g, grads + L.beta);
    }
    SiluBackward(cache->z.data() + l * bh, cur, batch, hidden, cur);
    const T* in = l > 0 ? cache->h.data() + (l - 1) * bh : cache->x.data();
    LinearBackward(in, p + L.w, cur, batch, L.in, L.out, l > 0 ? prev : dx, grads + L.w,
                   grads + L.b);
    std::swap(cur, prev);
  }
}

template class BasicMlp<float>;
template class BasicMlp<double>;

}  // namespace lemca::nn
