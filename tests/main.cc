// catch2 main for every test binary: install the throwing mujoco handlers first.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "engine/core/mujoco_errors.h"

int main(int argc, char* argv[]) {
  lemca::InstallMujocoErrorHandlers();
  return Catch::Session().run(argc, argv);
}
