// What the CLI and the Makefile say when asked for something they cannot do: a new run with
// no config (and none named after its folder), a stage on a folder that is not a run, make
// targets without their variables. Nothing is written in any of these cases.
#include <catch2/catch.hpp>

#include "tests/jobs/run_util.h"

namespace lemca::cli {
namespace {

namespace fs = std::filesystem;
namespace testing = jobs::testing;
using testing::Lemca;
using testing::ScratchDir;

// `make -s -n ARGS` in the source tree against this build (prints, runs nothing).
testing::RunResult MakeDryRun(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv = {
      "/usr/bin/make", "-s", "-n", "-C", testing::SourceDir().string(), "BUILD=" LEMCA_BINARY_DIR};
  argv.insert(argv.end(), args.begin(), args.end());
  const testing::Child c = testing::Spawn(argv, log);
  testing::RunResult r;
  r.rc = testing::Wait(c);
  r.output = testing::Slurp(log);
  return r;
}

TEST_CASE("a new run without a config, named after none, stops and makes no folder",
          "[cli][e2e][slow]") {
  const fs::path dir = ScratchDir("cli_new_run");
  for (const char* name : {"smok", "cartpole"}) {
    const fs::path run = dir / name;
    const auto r = Lemca({"generation", "--run", run.string(), "--gen", "0", "--quiet"},
                         dir / (std::string(name) + ".log"));
    INFO(r.output);
    CHECK(r.rc != 0);
    CHECK_THAT(r.output,
               Catch::Contains(run.string() + ": not a run folder yet, and no --config") &&
                   Catch::Contains("runs/" + std::string(name) + ".yaml") &&
                   Catch::Contains("(there are: ") && Catch::Contains("smoke"));
    CHECK_FALSE(fs::exists(run));
  }
  fs::remove_all(dir);
}

TEST_CASE("a stage on a folder that is not a run is refused and leaves nothing behind",
          "[cli][e2e][slow]") {
  const fs::path dir = ScratchDir("cli_stage");
  fs::create_directories(dir / "not_a_run");
  const auto r = Lemca({"stage", "select", "--run", (dir / "not_a_run").string(), "--gen", "0"},
                       dir / "stage.log");
  INFO(r.output);
  CHECK(r.rc != 0);
  CHECK_THAT(r.output, Catch::Contains("not a run folder (no run.yaml)"));
  CHECK(fs::is_empty(dir / "not_a_run"));  // no .lemca/driver.lock
  const auto bad = Lemca({"stage", "selct", "--run", (dir / "not_a_run").string(), "--gen", "0"},
                         dir / "bad.log");
  CHECK(bad.rc != 0);
  CHECK(fs::is_empty(dir / "not_a_run"));
  fs::remove_all(dir);
}

TEST_CASE("make names its own variables, and G defaults to the config's generations",
          "[cli][slow]") {
  const fs::path dir = ScratchDir("cli_make");
  const auto stage = MakeDryRun({"stage"}, dir / "stage.log");
  CHECK(stage.rc != 0);
  CHECK_THAT(stage.output, Catch::Contains("make stage needs S=<stage>"));
  const auto no_gen = MakeDryRun({"stage", "S=evaluate"}, dir / "no_gen.log");
  CHECK(no_gen.rc != 0);
  CHECK_THAT(no_gen.output, Catch::Contains("make stage needs G=<generation>"));
  const auto gen = MakeDryRun({"generation", "RUN=smoke"}, dir / "gen.log");
  INFO(gen.output);
  CHECK(gen.rc == 0);
  CHECK_THAT(gen.output, Catch::Contains("lemca generation --run artifacts/smoke") &&
                             !Catch::Contains("--gen"));
  CHECK_THAT(MakeDryRun({"generation", "RUN=smoke", "G=2"}, dir / "g2.log").output,
             Catch::Contains("lemca generation --run artifacts/smoke --gen 2"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lemca::cli
