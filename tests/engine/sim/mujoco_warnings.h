// A Catch2 fixture that fails the test on any MuJoCo warning. While it lives, MuJoCo's warning
// handler records the message and then throws as usual (engine/core/mujoco_errors.h), so a
// warning swallowed by a catch block still fails the test when the fixture is destroyed. Use
// as TEST_CASE_METHOD(lemca::testing::NoMujocoWarnings, ...).
#pragma once

#include <mujoco/mujoco.h>

#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "engine/core/check.h"
#include "engine/core/mujoco_errors.h"

namespace lemca::testing {

class NoMujocoWarnings {
 public:
  NoMujocoWarnings() {
    Log().clear();
    mju_user_warning = Record;
  }
  ~NoMujocoWarnings() {
    InstallMujocoErrorHandlers();
    for (const std::string& message : Log()) CHECK(message == "no mujoco warning");
  }

  // warnings seen so far in this test; Forget() drops them (a test that provokes one on purpose).
  static const std::vector<std::string>& warnings() { return Log(); }
  static void Forget() { Log().clear(); }

 private:
  static std::vector<std::string>& Log() {
    static std::vector<std::string> log;
    return log;
  }
  static void Record(const char* message) {
    Log().push_back(message);
    throw MujocoError(std::string("mujoco warning: ") + message);
  }
};

}  // namespace lemca::testing
