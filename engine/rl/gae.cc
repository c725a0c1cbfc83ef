#include "engine/rl/gae.h"

namespace lemca::rl {

void ComputeGae(const GaeInputs& in, float* advantages, float* returns) {
  const int n = in.envs;
  for (int e = 0; e < n; ++e) {
    // backwards in time; `carry` is A_{t+1} of the same episode (0 across a boundary).
    double carry = 0.0;
    for (int t = in.steps - 1; t >= 0; --t) {
      const int i = t * n + e;
      const bool term = in.terminated[i] != 0;
      const bool trunc = in.truncated[i] != 0;
      double next_value = in.values[(t + 1) * n + e];
      if (trunc) next_value = in.final_values[i];
      if (term) next_value = 0.0;
      if (term || trunc) carry = 0.0;
      const double value = in.values[i];
      const double delta = in.rewards[i] + in.gamma * next_value - value;
      carry = delta + in.gamma * in.lambda * carry;
      advantages[i] = static_cast<float>(carry);
      returns[i] = static_cast<float>(carry + value);
    }
  }
}

}  // namespace lemca::rl
