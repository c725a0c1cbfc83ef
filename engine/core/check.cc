#include "engine/core/check.h"

#include "lemca_version.h"

namespace lemca {

const char* CodeVersion() { return LEMCA_GIT_VERSION; }

}  // namespace lemca
