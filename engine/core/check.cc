#include "engine/core/check.h"

#include "engine/core/lemca_version.h"

namespace lemca {

const char* CodeVersion() { return LEMCA_GIT_VERSION; }

}  // namespace lemca
