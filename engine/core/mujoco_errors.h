// MuJoCo 2.2.2's default error handler prints "Press Enter to exit..." and waits on stdin,
// which would hang an unattended stage. Every binary installs these handlers at start-up.
#pragma once

namespace lemca {

// Installs mju_user_error / mju_user_warning handlers that throw lemca::MujocoError.
// Idempotent; call once at the start of main() (tests: in their main).
void InstallMujocoErrorHandlers();

}  // namespace lemca
