// The bounds on what a valid design, and one evaluation of it, may cost. A design past them
// is invalid (validation says which limit, at file:line:col); an evaluation past them is
// refused before any episode runs. Monitor heads grow with modes², observations with
// sensors x history, rollouts.h5 with episodes x steps, and the next prompt with every
// name and rationale, so each is capped.
#pragma once

#include <cstdint>

namespace lemca {

inline constexpr int kMaxModes = 16;             // modes per design
inline constexpr int kMaxSensorsPerMode = 8;     // sensors per mode
inline constexpr int kMaxHistory = 64;           // a sensor's history (readings stacked)
inline constexpr int kMaxDesignNameBytes = 128;  // a design's name (it enters every prompt)
inline constexpr int kMaxRationaleBytes = 4096;  // a design's rationale
inline constexpr int kMaxEvalEpisodes = 16384;   // episodes per evaluation (16x the default)
inline constexpr int64_t kMaxEvalSteps = int64_t{1} << 23;     // episodes x horizon per evaluation
inline constexpr int64_t kMaxRolloutBytes = int64_t{1} << 30;  // byte, one rollouts.h5

// Throws lemca::Error unless 1 <= episodes <= kMaxEvalEpisodes and episodes x horizon <=
// kMaxEvalSteps: "evaluate: 4194304 episodes ... more than the limit of 16384".
void CheckEvaluationSize(int64_t episodes, int horizon);

}  // namespace lemca
