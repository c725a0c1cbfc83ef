#include "engine/core/check.h"

namespace lemca {

const char* CodeVersion() { return LEMCA_GIT_VERSION; }

}  // namespace lemca
