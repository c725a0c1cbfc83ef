// Wall-clock time stamps for artifacts and job records.
#pragma once

#include <string>

namespace lemca {

// The current time as ISO 8601 UTC ("2026-12-13T10:04:05Z").
std::string UtcNow();

}  // namespace lemca
