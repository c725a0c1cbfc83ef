// Generalised advantage estimation over a time-major rollout (S steps of E environments),
// keeping termination and truncation apart: a terminated step bootstraps nothing, a truncated
// step (time limit) bootstraps from the value of the state it was cut at (final_values), and
// neither lets the advantage of the next episode leak back across the boundary.
#pragma once

#include <cstdint>

namespace lemca::rl {

struct GaeInputs {
  int steps = 0;  // S
  int envs = 0;   // E
  double gamma = 0.99;
  double lambda = 0.95;
  const float* rewards = nullptr;       // (S, E) r_t
  const float* values = nullptr;        // (S + 1, E) V(s_t); row S = V(s_S) after the last step
  const float* final_values = nullptr;  // (S, E) V(final s_{t+1}) where truncated, else unused
  const uint8_t* terminated = nullptr;  // (S, E)
  const uint8_t* truncated = nullptr;   // (S, E)
};

// Writes advantages A_t and value targets A_t + V(s_t), both (S, E). Environments are
// independent, so the result does not depend on how the caller splits them across threads.
void ComputeGae(const GaeInputs& in, float* advantages, float* returns);

}  // namespace lemca::rl
