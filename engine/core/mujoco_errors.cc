#include "engine/core/mujoco_errors.h"

#include <mujoco/mujoco.h>

#include <string>

#include "engine/core/check.h"

namespace lemca {
namespace {

// a handler "must not return": throwing unwinds out of the mujoco call.
void ThrowOnError(const char* msg) { throw MujocoError(std::string("mujoco error: ") + msg); }
void ThrowOnWarning(const char* msg) { throw MujocoError(std::string("mujoco warning: ") + msg); }

}  // namespace

void InstallMujocoErrorHandlers() {
  mju_user_error = ThrowOnError;
  mju_user_warning = ThrowOnWarning;
}

}  // namespace lemca
