// A full disk while publishing an HDF5 file: a clear error naming the file and errno, no
// temp file left, and a process that still exits cleanly afterwards (issue 13, item 3).
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>

#include "engine/core/check.h"
#include "engine/core/environment_error.h"
#include "engine/io/artifacts.h"
#include "engine/io/h5.h"
#include "tests/engine/io/io_test_util.h"
#include "tests/small_fs.h"

namespace lemca::io::h5 {
namespace {

using lemca::testing::CountFiles;
using lemca::testing::SmallFs;

const Format kTest{"lemca-test", 1};

// publishes 800 KB as 200 small (compact) datasets into `path`: they live in object headers,
// which hdf5 writes when the file is closed, so before the fix the full disk hit H5Fclose.
void PublishBig(const std::filesystem::path& path) {
  std::vector<float> values(1000);
  for (size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(i) * 1.37f;
  File::Publish(path, kTest, [&](Group& root) {
    for (int i = 0; i < 200; ++i) root.Write("g/d" + std::to_string(i), values);
  });
}

TEST_CASE("a full disk while publishing is an environment error naming the file and errno",
          "[io][h5][faults]") {
  SmallFs fs("h5full", 512);
  const auto path = fs / "big.h5";
  try {
    PublishBig(path);
    FAIL("publishing 800 KB into a 512 KiB filesystem succeeded");
  } catch (const EnvironmentError& e) {
    CHECK(e.error_number() == ENOSPC);
    CHECK(e.file() == path.string());
    CHECK_THAT(e.what(), Catch::Contains(path.string()) && Catch::Contains(std::strerror(ENOSPC)));
  }
  CHECK(!std::filesystem::exists(path));
  CHECK(CountFiles(fs.path()) == 0);  // no temp file left
}

TEST_CASE("a process that hit a full disk while publishing exits with its own status",
          "[io][h5][faults][slow]") {
  SmallFs fs("h5exit", 512);
  const auto path = fs / "big.h5";
  // the child fails a publish, then exits through atexit (where hdf5 closes what is left).
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    int code = 3;
    try {
      PublishBig(path);
    } catch (const Error&) {
      code = 2;
    }
    std::exit(code);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  INFO("child status " << status << (WIFSIGNALED(status) ? " (killed by a signal)" : ""));
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 2);
}

TEST_CASE("rollouts that cannot fit the disk are refused before the file is built",
          "[io][h5][faults]") {
  SmallFs fs("rollouts", 256);
  io::RolloutsInfo info;
  info.task = "point-to-disk";
  info.mode_names = {"only"};
  info.action_dim = 2;
  info.privileged_dim = 4;
  std::vector<io::EpisodeRecord> episodes(4);
  for (size_t i = 0; i < episodes.size(); ++i) {
    io::EpisodeRecord& e = episodes[i];
    e.index = static_cast<int64_t>(i);
    const size_t t = 5000;  // 4 x 5000 steps x 34 bytes: about 680 KB
    e.actions.assign(2 * t, 0.5f);
    e.rewards.assign(t, 1.0f);
    e.modes.assign(t, 0);
    e.costs.assign(t, 0.1f);
    e.privileged.assign(4 * t, 0.25f);
  }
  const auto path = fs / "rollouts.h5";
  try {
    io::WriteRollouts(path, info, episodes);
    FAIL("680 KB of rollouts were written into a 256 KiB filesystem");
  } catch (const EnvironmentError& e) {
    CHECK(e.error_number() == ENOSPC);
    CHECK_THAT(e.what(), Catch::Contains("bytes of rollouts"));
  }
  CHECK(CountFiles(fs.path()) == 0);
  // one short episode fits.
  episodes.resize(1);
  for (auto* v : {&episodes[0].rewards, &episodes[0].costs}) v->resize(10);
  episodes[0].actions.resize(20);
  episodes[0].modes.resize(10);
  episodes[0].privileged.resize(40);
  io::WriteRollouts(path, info, episodes);
  CHECK(io::RolloutsReader(path).count() == 1);
}

}  // namespace
}  // namespace lemca::io::h5
