// The error class of environment faults (a full disk, a failed write, an I/O error), kept
// apart from lemca::Error's input errors so the pipeline can tell a transient fault from a
// verdict on a design.
#pragma once

#include <string>

#include "engine/core/check.h"

namespace lemca {

// A fault of the environment, not of the input. Retrying once the fault is fixed can
// succeed, so the pipeline never records it as a verdict on a design: the job stops
// unrecorded and the command exits non-zero. The message is
// "<file>: <what>: <strerror> (errno N)".
class EnvironmentError : public Error {
 public:
  EnvironmentError(const std::string& file, int error_number, const std::string& what);
  const std::string& file() const { return file_; }
  int error_number() const { return errno_; }

 private:
  std::string file_;
  int errno_;
};

}  // namespace lemca
