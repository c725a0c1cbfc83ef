// Where a binary finds tasks/, prompts/ and scripts/: beside itself (a checkout), in
// share/lemca (an install), or in the working tree; never a path fixed at build time.
#include "engine/core/data_dirs.h"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>

namespace lemca {
namespace {

namespace fs = std::filesystem;

void MakeData(const fs::path& root) {
  for (const char* sub : {"tasks", "prompts", "scripts"}) fs::create_directories(root / sub);
}

}  // namespace

TEST_CASE("the data root is beside the binary, installed with it, or the working tree", "[core]") {
  const fs::path dir =
      fs::temp_directory_path() / ("lemca_data_dirs_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  MakeData(dir / "checkout");
  fs::create_directories(dir / "checkout" / "build" / "tests");
  MakeData(dir / "prefix" / "share" / "lemca");
  fs::create_directories(dir / "elsewhere" / "deep");

  // a checkout's build/lemca and build/tests/<test>: the checkout, whatever the working tree.
  auto root = FindDataRoot(dir / "checkout" / "build" / "lemca", dir / "elsewhere");
  REQUIRE(root);
  CHECK(root->path == dir / "checkout");
  CHECK(root->how == "beside the binary " + (dir / "checkout" / "build" / "lemca").string());
  root = FindDataRoot(dir / "checkout" / "build" / "tests" / "test_x", dir / "prefix");
  REQUIRE(root);
  CHECK(root->path == dir / "checkout");
  // an installed build: <prefix>/bin/lemca reads <prefix>/share/lemca.
  root = FindDataRoot(dir / "prefix" / "bin" / "lemca", dir / "checkout");
  REQUIRE(root);
  CHECK(root->path == dir / "prefix" / "share" / "lemca");
  CHECK(root->how.rfind("installed with the binary", 0) == 0);
  // a lone binary: the working tree the user runs in, or any folder above it.
  root = FindDataRoot(dir / "elsewhere" / "lemca", dir / "checkout" / "build" / "tests");
  REQUIRE(root);
  CHECK(root->path == dir / "checkout");
  CHECK(root->how == "the working tree");
  // neither: nothing (a command that needs the data says where it looked).
  CHECK_FALSE(FindDataRoot(dir / "elsewhere" / "lemca", dir / "elsewhere" / "deep"));
  fs::remove_all(dir);
}

}  // namespace lemca
