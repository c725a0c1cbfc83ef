// Error types and the LEMCA_CHECK macro shared by every module.
#pragma once

#include <stdexcept>
#include <string>

namespace lemca {

// A user-facing error: bad input, a bad file, a failed precondition a user can fix.
// The message is complete on its own ("file:line:col: message" where a file is involved).
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An error raised by MuJoCo through mju_user_error.
class MujocoError : public Error {
 public:
  using Error::Error;
};

// Returns the code version stamped at every build (git describe; scripts/write_version.cmake).
const char* CodeVersion();

}  // namespace lemca

// throws lemca::Error with the file position of the check and the message when cond is false.
#define LEMCA_CHECK(cond, msg)                                                      \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      throw ::lemca::Error(std::string(__FILE__) + ":" + std::to_string(__LINE__) + \
                           ": check failed: " #cond ": " + std::string(msg));       \
    }                                                                               \
  } while (0)
