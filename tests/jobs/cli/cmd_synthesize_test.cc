// The lemca synthesize / evaluate / oracle commands (SPEC §12): exact JSON keys on stdout,
// errors on stderr with exit code 2.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "engine/core/atomic_file.h"

namespace fs = std::filesystem;

namespace {

struct Output {
  int code = -1;
  std::string out;  // stdout
};

// runs build/lemca with `args`; stderr goes to `err_file`.
Output Lemca(const std::string& args, const fs::path& err_file) {
  const std::string cmd =
      std::string(LEMCA_BINARY_DIR) + "/lemca " + args + " 2>" + err_file.string();
  Output o;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) o.out.append(buf.data(), n);
  const int status = pclose(p);
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

std::vector<std::string> Keys(const nlohmann::ordered_json& j) {
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  return keys;
}

}  // namespace

TEST_CASE("lemca synthesize and evaluate print the documented json", "[rl][cli][slow]") {
  // tests/CMakeLists.txt builds build/lemca with this test binary.
  INFO("build/lemca is missing: cmake --build build builds it with the tests");
  REQUIRE(fs::exists(fs::path(LEMCA_BINARY_DIR) / "lemca"));
  const fs::path dir = fs::temp_directory_path() / "lemca_rl_cli";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path design = fs::path(LEMCA_SOURCE_DIR) / "tasks/point-to-disk/seeds/sector7.yaml";
  const fs::path err = dir / "stderr.txt";

  const Output s = Lemca("synthesize " + design.string() + " --out " + (dir / "run").string() +
                             " --budget smoke --seed 3",
                         err);
  REQUIRE(s.code == 0);
  const auto sj = nlohmann::ordered_json::parse(s.out);
  CHECK(Keys(sj) == std::vector<std::string>{"out", "wall_s"});
  CHECK(sj["out"] == (dir / "run").string());
  CHECK(sj["wall_s"].get<double>() > 0.0);
  // the progress line went to stderr.
  CHECK(lemca::ReadFile(err).find("stage III") != std::string::npos);

  const Output e = Lemca("evaluate " + (dir / "run").string() + " --episodes 8", err);
  REQUIRE(e.code == 0);
  const auto ej = nlohmann::ordered_json::parse(e.out);
  CHECK(Keys(ej) == std::vector<std::string>{"J_mean", "J_std", "J_oracle_ratio", "R_per_step",
                                             "R_per_episode", "mode_occupancy", "episodes"});
  CHECK(ej["episodes"] == 8);
  CHECK(ej["mode_occupancy"]["monolith"].get<double>() == 1.0);
  CHECK(fs::exists(dir / "run" / "metrics.h5"));
  CHECK(fs::exists(dir / "run" / "rollouts.h5"));

  // bad input: exit 2, "lemca: <message>" on stderr, nothing on stdout.
  const Output bad = Lemca("evaluate " + (dir / "missing").string(), err);
  CHECK(bad.code == 2);
  CHECK(bad.out.empty());
  CHECK(lemca::ReadFile(err) == "lemca: " + (dir / "missing").string() +
                                    ": no design.yaml (not a folder written by lemca "
                                    "synthesize or lemca oracle)\n");
  const Output budget = Lemca(
      "synthesize " + design.string() + " --out " + (dir / "x").string() + " --budget gpu", err);
  CHECK(budget.code == 2);
  CHECK(lemca::ReadFile(err).rfind(
            "lemca: command line: msc-ppo.budget: unknown budget 'gpu' (did you mean 'cpu'?)", 0) ==
        0);
  const Output task = Lemca("oracle pointtodisk --out " + (dir / "o").string(), err);
  CHECK(task.code == 2);
  CHECK(lemca::ReadFile(err).find("unknown task 'pointtodisk'") != std::string::npos);
}

TEST_CASE(
    "synthesize --out refuses another design's results and evaluate is bounded and "
    "exits cleanly on a full disk",
    "[rl][cli][faults][slow]") {
  REQUIRE(fs::exists(fs::path(LEMCA_BINARY_DIR) / "lemca"));
  const fs::path dir = fs::temp_directory_path() / "lemca_rl_cli_faults";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path seeds = fs::path(LEMCA_SOURCE_DIR) / "tasks/point-to-disk/seeds";
  const fs::path out = dir / "run";
  const fs::path err = dir / "stderr.txt";
  REQUIRE(Lemca("synthesize " + (seeds / "sector7.yaml").string() + " --out " + out.string() +
                    " --budget smoke --seed 3 --quiet",
                err)
              .code == 0);
  REQUIRE(Lemca("evaluate " + out.string() + " --episodes 8", err).code == 0);
  const std::string checkpoint = lemca::ReadFile(out / "checkpoint.h5");

  // an evaluation past the documented cap is refused before any episode runs.
  CHECK(Lemca("evaluate " + out.string() + " --episodes 4194304", err).code == 2);
  CHECK_THAT(lemca::ReadFile(err), Catch::Contains("4194304") && Catch::Contains("16384"));
  CHECK(fs::exists(out / "metrics.h5"));

  // another design over this folder: refused, nothing touched.
  const std::string other = (seeds / "gps_0.01.yaml").string();
  CHECK(Lemca("synthesize " + other + " --out " + out.string() + " --budget smoke --quiet", err)
            .code == 2);
  CHECK_THAT(lemca::ReadFile(err),
             Catch::Contains("holds the results of another design") && Catch::Contains("--force"));
  CHECK(lemca::ReadFile(out / "checkpoint.h5") == checkpoint);
  CHECK(fs::exists(out / "metrics.h5"));

  // a full disk while evaluating: the message names the file and errno, and the exit is 2
  // (not a crash in hdf5's exit handlers).
  {
    const fs::path small = dir / "small";
    fs::create_directories(small);
    REQUIRE(std::system(("mount -t tmpfs -o size=1m tmpfs " + small.string()).c_str()) == 0);
    for (const char* f : {"design.yaml", "checkpoint.h5"}) fs::copy_file(out / f, small / f);
    // leave about 16 KiB free.
    const auto space = fs::space(small);
    lemca::WriteFileAtomic(small / "filler", std::string(space.available - (16 << 10), '\0'));
    const Output full = Lemca("evaluate " + small.string() + " --episodes 8", err);
    const std::string message = lemca::ReadFile(err);
    std::system(("umount " + small.string()).c_str());
    CHECK(full.code == 2);
    CHECK_THAT(message, Catch::Contains("rollouts.h5") &&
                            Catch::Contains("No space left on device (errno 28)"));
  }

  // --force clears the folder: the new design's checkpoint, no stale evaluation.
  REQUIRE(
      Lemca("synthesize " + other + " --out " + out.string() + " --budget smoke --quiet --force",
            err)
          .code == 0);
  CHECK_FALSE(fs::exists(out / "metrics.h5"));
  CHECK_FALSE(fs::exists(out / "rollouts.h5"));
  CHECK(lemca::ReadFile(out / "design.yaml").find("GPS") != std::string::npos);
  // retraining the same design is allowed and drops the evaluation of the old checkpoint.
  REQUIRE(Lemca("evaluate " + out.string() + " --episodes 4", err).code == 0);
  REQUIRE(Lemca("synthesize " + other + " --out " + out.string() + " --budget smoke --quiet", err)
              .code == 0);
  CHECK_FALSE(fs::exists(out / "metrics.h5"));
  fs::remove_all(dir);
}

TEST_CASE("a stopped lemca synthesize leaves no temp file and exits non-zero",
          "[rl][cli][signals][slow]") {
  REQUIRE(fs::exists(fs::path(LEMCA_BINARY_DIR) / "lemca"));
  const fs::path dir = fs::temp_directory_path() / "lemca_rl_cli_sigterm";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string lemca = std::string(LEMCA_BINARY_DIR) + "/lemca";
  const std::string design =
      (fs::path(LEMCA_SOURCE_DIR) / "tasks/point-to-disk/seeds/sector7.yaml").string();
  // stopped at several points of the smoke training (train.h5 is rewritten at each eval); six
  // seeds keep it running past the last delay on an idle host too (one seed takes about 1 s,
  // two side by side on 2 threads).
  for (int delay_ms : {600, 1000, 1400}) {
    INFO("SIGTERM after " << delay_ms << " ms");
    const fs::path out = dir / ("run_" + std::to_string(delay_ms));
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      const std::string log = (dir / "child.log").string();
      std::freopen(log.c_str(), "a", stderr);
      ::execl(lemca.c_str(), lemca.c_str(), "synthesize", design.c_str(), "--out", out.c_str(),
              "--budget", "smoke", "--seeds", "6", "--quiet", static_cast<char*>(nullptr));
      ::_exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    REQUIRE(::kill(pid, SIGTERM) == 0);
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    // stopped by the signal (not a clean 0), and nothing half-written left behind.
    CHECK_FALSE((WIFEXITED(status) && WEXITSTATUS(status) == 0));
    CHECK(WIFSIGNALED(status));
    if (fs::exists(out)) {
      for (const auto& e : fs::recursive_directory_iterator(out)) {
        CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);
      }
    }
  }
  fs::remove_all(dir);
}
