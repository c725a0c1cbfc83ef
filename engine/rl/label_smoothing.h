// Temporal label smoothing of the stage-II monitor targets (paper Algorithm 2): the one-hot
// next-mode sequence of each environment is convolved along time with a Gaussian kernel
// ('same' padding) and renormalised per step, so labels blend within +-3 steps of a switch.
//
// Boundary rule: the sequence of one environment is cut into episodes; each episode piece
// inside the rollout window is smoothed on its own, as if zero-padded at both ends, so a
// label never leaks across an auto-reset (the next episode's modes are not a consequence of
// this episode's observations). Steps without a label (label -1) add nothing to their
// neighbours and get an all-zero target row.
#pragma once

#include <cstdint>
#include <vector>

namespace lemca::rl {

// g_i = exp(-0.5 (tau_i / scale)^2), tau = linspace(-3, 3, width); width 7, scale 0.9 in the
// paper. Not normalised (each target row is renormalised instead).
std::vector<double> GaussianKernel(int width, double scale);

struct SmoothingInputs {
  int steps = 0;                         // T, time steps of the window
  int envs = 0;                          // E
  int num_modes = 0;                     // N
  const int32_t* labels = nullptr;       // (T, E) next mode sigma_{t+1}, or -1 = no label
  const uint8_t* episode_end = nullptr;  // (T, E) 1 where step t is the last of its episode
};

// Writes the smoothed targets (T, E, N); each labelled row sums to 1.
void SmoothModeLabels(const SmoothingInputs& in, const std::vector<double>& kernel, float* targets);

}  // namespace lemca::rl
