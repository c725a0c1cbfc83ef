// A process stopped while it publishes a file leaves no temp file (issue 13, item 10): the
// child below is stopped by SIGTERM in the middle of PublishAtomic's write.
#include "engine/core/temp_files.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "engine/core/atomic_file.h"

namespace fs = std::filesystem;

namespace {

int TempFilesIn(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    n += e.path().filename().string().find(".tmp.") != std::string::npos;
  }
  return n;
}

}  // namespace

TEST_CASE("a stopping signal during a publish removes the temp file", "[core][signals][slow]") {
  const fs::path dir = fs::temp_directory_path() / "lemca_core_temp_files";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (int sig : {SIGTERM, SIGINT}) {
    INFO("signal " << sig);
    int ready[2];
    REQUIRE(::pipe(ready) == 0);
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      // child: half-write train.h5's temp file, tell the parent, wait to be stopped.
      ::close(ready[0]);
      lemca::RemoveTempFilesOnSignal();
      lemca::PublishAtomic(dir / "train.h5", [&](const fs::path& tmp) {
        lemca::WriteBytes(tmp, "half a file", dir / "train.h5");
        const char byte = 1;
        (void)!::write(ready[1], &byte, 1);
        for (;;) ::pause();
      });
      ::_exit(0);
    }
    ::close(ready[1]);
    char byte = 0;
    REQUIRE(::read(ready[0], &byte, 1) == 1);
    ::close(ready[0]);
    CHECK(TempFilesIn(dir) == 1);  // the temp file exists while it is written
    REQUIRE(::kill(pid, sig) == 0);
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    // it died by the signal (a non-zero exit to its parent), and left nothing behind.
    CHECK(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == sig);
    CHECK(TempFilesIn(dir) == 0);
    CHECK_FALSE(fs::exists(dir / "train.h5"));
  }
  fs::remove_all(dir);
}

TEST_CASE("a temp file is registered only while it is published", "[core][signals]") {
  const fs::path dir = fs::temp_directory_path() / "lemca_core_temp_registry";
  fs::remove_all(dir);
  const int before = lemca::RegisteredTempFiles();
  int during = -1;
  lemca::PublishAtomic(dir / "a.txt", [&](const fs::path& tmp) {
    during = lemca::RegisteredTempFiles();
    lemca::WriteBytes(tmp, "a", dir / "a.txt");
  });
  CHECK(during == before + 1);
  CHECK(lemca::RegisteredTempFiles() == before);
  CHECK_THROWS(lemca::PublishAtomic(
      dir / "b.txt", [](const fs::path&) { throw std::runtime_error("write failed"); }));
  CHECK(lemca::RegisteredTempFiles() == before);
  fs::remove_all(dir);
}
