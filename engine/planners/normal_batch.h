// Standard normal draws in bulk for MPPI's knot perturbations: Box-Muller in float lanes
// (vectorised), one Rng::NextU64 per pair. The uniforms are 24-bit: u1 in (0, 1] from the
// high word, the angle from the low word (2 bits of quarter turn, 24 bits within it); log,
// sin and cos are series (relative error < 1e-6), so the draws are exact to float rounding
// and their tails end at sqrt(-2 ln 2^-24) = 5.77.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/core/rng.h"

namespace lemca::planners {

// out[0 .. n) standard normal; `bits` is scratch ((n + 1) / 2 values, resized here).
void FillNormals(Rng* rng, int n, std::vector<uint64_t>* bits, float* out);

}  // namespace lemca::planners
