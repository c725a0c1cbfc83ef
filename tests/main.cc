// catch2 main for every test binary: install the throwing mujoco handlers first, and give
// the process its own temp folder (ctest runs test cases in parallel processes, and tests
// name fixed sub-folders of temp_directory_path()).
#define CATCH_CONFIG_RUNNER
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "engine/core/mujoco_errors.h"

int main(int argc, char* argv[]) {
  lemca::InstallMujocoErrorHandlers();
  namespace fs = std::filesystem;
  const char* base_env = std::getenv("TMPDIR");
  const fs::path base = base_env && *base_env ? fs::path(base_env) : fs::path("/tmp");
  const fs::path own = base / ("lemca-test-" + std::to_string(::getpid()));
  fs::create_directories(own);
  ::setenv("TMPDIR", own.c_str(), 1);
  const int code = Catch::Session().run(argc, argv);
  std::error_code ignored;
  fs::remove_all(own, ignored);
  return code;
}
