// Wall-clock time stamps for artifacts and job records; the process's cpu time.
#pragma once

#include <string>

namespace lemca {

// The current time as ISO 8601 UTC ("2026-12-13T10:04:05Z").
std::string UtcNow();

// User + system cpu seconds of this process so far, every thread included (getrusage).
double ProcessCpuSeconds();

}  // namespace lemca
