#include "engine/core/environment_error.h"

#include <cstring>

namespace lemca {

EnvironmentError::EnvironmentError(const std::string& file, int error_number,
                                   const std::string& what)
    : Error(file + ": " + what + ": " + std::strerror(error_number) + " (errno " +
            std::to_string(error_number) + ")"),
      file_(file),
      errno_(error_number) {}

}  // namespace lemca
