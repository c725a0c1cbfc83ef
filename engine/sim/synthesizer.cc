#include "engine/sim/synthesizer.h"

#include "engine/core/check.h"

namespace lemca {

void Synthesizer::Reuse(const TaskHandle&, const Design&, const std::filesystem::path&,
                        const std::filesystem::path&) const {
  throw Error("synthesizer " + std::string(kind()) +
              " does not reuse an identical controller's artifact (it synthesizes each)");
}

}  // namespace lemca
