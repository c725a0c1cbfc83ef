// Progress lines (jobs/scheduler/progress.h): an in-process job is timed from its start, so a
// propose that fails after seconds does not read "(0s)" (issue 13, item 10).
#include "jobs/scheduler/progress.h"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "tests/jobs/run_util.h"

namespace lemca::jobs {

namespace fs = std::filesystem;

TEST_CASE("an in-process job that fails is shown with the time it took", "[scheduler]") {
  const fs::path dir = testing::ScratchDir("progress");
  const fs::path log = dir / "stderr.txt";
  // stderr into a file while the progress prints.
  std::fflush(stderr);
  const int saved = ::dup(2);
  REQUIRE(std::freopen(log.c_str(), "w", stderr) != nullptr);
  {
    Progress progress(true);
    progress.StartedQuietly("gen 1 g001_o0 propose");
    std::this_thread::sleep_for(std::chrono::milliseconds(1200));
    progress.Finished("gen 1 g001_o0 propose", "error", /*heavy=*/false);
  }
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  const std::string text = testing::Slurp(log);
  CHECK_THAT(text, Catch::Contains("[gen 1 g001_o0 propose] error (1s)"));
  CHECK_THAT(text, !Catch::Contains("(0s)"));
  fs::remove_all(dir);
}

}  // namespace lemca::jobs
