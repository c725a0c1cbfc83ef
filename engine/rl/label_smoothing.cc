#include "engine/rl/label_smoothing.h"

#include <cmath>

#include "engine/core/check.h"

namespace lemca::rl {

std::vector<double> GaussianKernel(int width, double scale) {
  LEMCA_CHECK(width >= 1 && width % 2 == 1, "kernel width must be odd and positive");
  LEMCA_CHECK(scale > 0.0, "kernel scale must be positive");
  std::vector<double> g(width);
  for (int i = 0; i < width; ++i) {
    const double tau = width == 1 ? 0.0 : -3.0 + 6.0 * i / (width - 1);
    g[i] = std::exp(-0.5 * (tau / scale) * (tau / scale));
  }
  return g;
}

void SmoothModeLabels(const SmoothingInputs& in, const std::vector<double>& kernel,
                      float* targets) {
  const int T = in.steps, E = in.envs, N = in.num_modes;
  const int half = static_cast<int>(kernel.size()) / 2;
  std::vector<double> row(N);
  for (int e = 0; e < E; ++e) {
    int start = 0;  // first and last step of the current episode piece
    int end = -1;
    for (int t = 0; t < T; ++t) {
      float* out = targets + (static_cast<size_t>(t) * E + e) * N;
      for (int k = 0; k < N; ++k) out[k] = 0.0f;

      // the piece starting at t ends at the first episode end at or after t.
      if (t == start) {
        end = t;
        while (end < T - 1 && !in.episode_end[end * E + e]) ++end;
      }
      if (in.labels[t * E + e] >= 0) {
        // 'same' convolution restricted to [start, end] (zero padding outside).
        for (int k = 0; k < N; ++k) row[k] = 0.0;
        for (int j = -half; j <= half; ++j) {
          const int s = t + j;
          if (s < start || s > end) continue;
          const int label = in.labels[s * E + e];
          if (label < 0) continue;
          LEMCA_CHECK(label < N, "mode label out of range");
          row[label] += kernel[j + half];
        }
        double sum = 0.0;
        for (int k = 0; k < N; ++k) sum += row[k];
        for (int k = 0; k < N; ++k) out[k] = static_cast<float>(row[k] / sum);
      }
      if (in.episode_end[t * E + e]) start = t + 1;
    }
  }
}

}  // namespace lemca::rl
