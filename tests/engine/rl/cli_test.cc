// The lemca synthesize / evaluate / oracle commands (SPEC §12): exact JSON keys on stdout,
// errors on stderr with exit code 2.
#include <sys/wait.h>

#include <array>
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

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

TEST_CASE("lemca synthesize and evaluate print the documented json", "[rl][cli]") {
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
  CHECK(lemca::ReadFile(err).rfind("lemca: unknown budget 'gpu'", 0) == 0);
  const Output task = Lemca("oracle pointtodisk --out " + (dir / "o").string(), err);
  CHECK(task.code == 2);
  CHECK(lemca::ReadFile(err).find("unknown task 'pointtodisk'") != std::string::npos);
}
