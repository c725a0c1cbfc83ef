#include <mujoco/mujoco.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/core/rng.h"

namespace fs = std::filesystem;

TEST_CASE("rng streams are reproducible and distinct", "[core]") {
  lemca::Rng a(7, 3), b(7, 3), c(7, 4), d(8, 3);
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.NextU64();
    REQUIRE(x == b.NextU64());
    REQUIRE(x != c.NextU64());
    REQUIRE(x != d.NextU64());
  }
}

TEST_CASE("rng normal draws have unit moments", "[core]") {
  lemca::Rng rng(1, 0);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    sum += x;
    sum2 += x * x;
  }
  REQUIRE(std::abs(sum / n) < 0.01);
  REQUIRE(std::abs(sum2 / n - 1.0) < 0.02);
}

TEST_CASE("atomic publish leaves no temp file and keeps the old file on failure", "[core]") {
  const fs::path dir = fs::temp_directory_path() / "lemca_core_test";
  fs::remove_all(dir);
  const fs::path target = dir / "sub" / "out.txt";
  lemca::WriteFileAtomic(target, "first");
  REQUIRE(lemca::ReadFile(target) == "first");

  REQUIRE_THROWS_AS(lemca::PublishAtomic(target,
                                         [](const fs::path& tmp) {
                                           lemca::WriteFileAtomic(tmp, "partial");
                                           throw lemca::Error("writer failed");
                                         }),
                    lemca::Error);
  REQUIRE(lemca::ReadFile(target) == "first");
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir / "sub")) {
    (void)entry;
    ++files;
  }
  REQUIRE(files == 1);
  REQUIRE_THROWS_WITH(lemca::ReadFile(dir / "missing.txt"),
                      Catch::Contains("missing.txt: cannot open"));
  fs::remove_all(dir);
}

TEST_CASE("mujoco errors throw instead of waiting for enter", "[core]") {
  char err[256] = "";
  // a malformed model: mj_loadXML reports through its buffer, never by exiting.
  mjModel* m = mj_loadXML("/nonexistent/model.xml", nullptr, err, sizeof(err));
  REQUIRE(m == nullptr);
  REQUIRE(std::string(err).size() > 0);
  REQUIRE_THROWS_AS(mju_error("boom"), lemca::MujocoError);
}

TEST_CASE("engine/core includes nothing of the folders above it", "[core]") {
  // core is the bottom layer: a design, task or run type here would invert the dependencies.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(LEMCA_SOURCE_DIR) / "engine/core")) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".h" && ext != ".cc") continue;
    ++files;
    const std::string text = lemca::ReadFile(entry.path());
    for (size_t at = text.find("#include \""); at != std::string::npos;
         at = text.find("#include \"", at + 1)) {
      const std::string header = text.substr(at + 10, text.find('"', at + 10) - at - 10);
      INFO(entry.path().filename().string() << " includes " << header);
      CHECK(header.rfind("engine/core/", 0) == 0);
    }
  }
  CHECK(files >= 10);
}

TEST_CASE("the code version is the source tree's current commit, not the configure-time one",
          "[core][slow]") {
  // the version is written at every build: after a commit the next build stamps the new one.
  const fs::path source = LEMCA_SOURCE_DIR;
  const std::string version = lemca::CodeVersion();
  if (!fs::exists(source / ".git")) {
    CHECK(version == "unknown");
    return;
  }
  const std::string cmd =
      "git -C '" + source.string() + "' describe --always --abbrev=12 2>/dev/null";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char line[256] = {};
  const bool read = std::fgets(line, sizeof(line), pipe) != nullptr;
  REQUIRE(::pclose(pipe) == 0);
  REQUIRE(read);
  std::string head = line;
  while (!head.empty() && head.back() == '\n') head.pop_back();
  REQUIRE_FALSE(head.empty());
  // "-dirty" follows when the tree had edits at build time.
  CHECK((version == head || version == head + "-dirty"));
}
