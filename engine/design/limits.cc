#include "engine/design/limits.h"

#include <string>

#include "engine/core/check.h"

namespace lemca {

void CheckEvaluationSize(int64_t episodes, int horizon) {
  if (episodes < 1 || episodes > kMaxEvalEpisodes) {
    throw Error("evaluate: episodes must be in [1, " + std::to_string(kMaxEvalEpisodes) +
                "], got " + std::to_string(episodes));
  }
  const int64_t steps = episodes * horizon;
  if (steps > kMaxEvalSteps) {
    throw Error("evaluate: " + std::to_string(episodes) + " episodes of " +
                std::to_string(horizon) + " steps are " + std::to_string(steps) +
                " steps, more than the limit of " + std::to_string(kMaxEvalSteps) +
                " per evaluation; use at most " + std::to_string(kMaxEvalSteps / horizon) +
                " episodes");
  }
}

}  // namespace lemca
