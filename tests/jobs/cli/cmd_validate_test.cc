// The lemca cli's validate and cost commands: every seed design under tasks/ is ok and priced
// as the task prices it; a broken design, a missing file or another file's content is refused
// with file, line and column, never quoting what it read.
#include <sys/wait.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/design/design_yaml.h"
#include "engine/design/task_info.h"
#include "engine/design/validate.h"
#include "tasks/task_registry.h"

namespace fs = std::filesystem;

namespace {

// the seed designs of every task (tasks/<task>/seeds/*.yaml), sorted.
std::vector<fs::path> SeedFiles() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(LEMCA_SOURCE_DIR) / "tasks")) {
    if (entry.path().extension() == ".yaml" && entry.path().parent_path().filename() == "seeds") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

struct Run {
  int code = 0;
  std::string out;
  std::string err;
};

// runs build/lemca with `args`, capturing stdout and stderr.
Run Lemca(const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / "lemca_design_cli_test";
  fs::create_directories(dir);
  const fs::path out = dir / "out.txt";
  const fs::path err = dir / "err.txt";
  const std::string command =
      std::string(LEMCA_BINARY_DIR) + "/lemca " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(command.c_str());
  Run run;
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = lemca::ReadFile(out);
  run.err = lemca::ReadFile(err);
  return run;
}

}  // namespace

TEST_CASE("cli: lemca validate accepts every seed and rejects a broken design",
          "[seeds][cli][slow]") {
  std::string args = "validate";
  std::string expected;
  for (const fs::path& file : SeedFiles()) {
    args += " " + file.string();
    expected += file.string() + ": ok\n";
  }
  const Run ok = Lemca(args);
  REQUIRE(ok.err.empty());
  REQUIRE(ok.code == 0);
  REQUIRE(ok.out == expected);

  const fs::path dir = fs::temp_directory_path() / "lemca_design_cli_test";
  const fs::path bad = dir / "bad.yaml";
  std::ofstream(bad) << "task: point-to-disk\nname: n\nmodes:\n  a: {sensors: [{type: GSP}]}\n"
                        "transitions:\n  - {from: a, to: b, when: \"rr < 1\"}\n";
  const fs::path good = SeedFiles().front();
  const Run fail = Lemca("validate " + good.string() + " " + bad.string());
  REQUIRE(fail.code == 2);
  REQUIRE(fail.out == good.string() + ": ok\n");
  REQUIRE(fail.err ==
          bad.string() +
              ":4:17: modes.a.sensors[0]: unknown sensor type 'GSP' (did you mean "
              "'GPS'?); known: GPS, SectorRadar\n" +
              bad.string() + ":6:19: transitions[0].to: unknown mode 'b'; known: a\n" +
              bad.string() +
              ":6:29: transitions[0].when: predicate: unknown variable 'rr' (did you mean 'r'?); "
              "known: x, y, r, theta, pi\n");

  std::ofstream(bad) << "task: point-to-dsk\nname: n\nmodes: {a: {sensors: []}}\n";
  const Run task = Lemca("validate " + bad.string());
  REQUIRE(task.code == 2);
  REQUIRE(task.err.rfind(bad.string() + ":1:1: task: unknown task 'point-to-dsk' (did you mean "
                                        "'point-to-disk'?)",
                         0) == 0);
  const Run missing = Lemca("validate " + (dir / "none.yaml").string());
  REQUIRE(missing.code == 2);
  REQUIRE(missing.err == (dir / "none.yaml").string() + ": no such file\n");
}

TEST_CASE("cli: a design that is another file's content is refused without quoting it",
          "[seeds][cli][secrets][slow]") {
  const fs::path dir = fs::temp_directory_path() / "lemca_design_cli_secrets";
  fs::remove_all(dir);
  fs::create_directories(dir / "run");
  // design.yaml symlinked to secret files: a shadow line, a key: value pair, an env line.
  const std::vector<std::pair<std::string, std::string>> secrets = {
      {"root:$6$hunter2SALT$SecretHash:19000:0:99999:7:::\n", "root:$6$hunter2"},
      {"password: hunter2-secret\n", "hunter2"},
      {"api_token: sk-live-0123456789\nmore: x\n", "sk-live"},
      {"AWS_SECRET=abc123SECRET\n", "abc123SECRET"}};
  for (size_t i = 0; i < secrets.size(); ++i) {
    const auto& [content, secret] = secrets[i];
    INFO(content);
    const fs::path target = dir / ("secret" + std::to_string(i));
    std::ofstream(target) << content;
    const fs::path link = dir / "run" / ("design" + std::to_string(i) + ".yaml");
    fs::create_symlink(target, link);
    const Run r = Lemca("validate " + link.string());
    CHECK(r.code == 2);
    CHECK(r.err.rfind(link.string() + ":1:1: ", 0) == 0);  // the file, line and column
    CHECK(r.err.find(secret) == std::string::npos);
    CHECK(r.err.find("password") == std::string::npos);
    CHECK(r.err.find("api_token") == std::string::npos);
  }
  // binary and non-utf-8 content: the cause and the byte, not the bytes around it.
  const fs::path binary = dir / "binary.yaml";
  std::ofstream(binary, std::ios::binary) << std::string(
      "SECRETKEY\x01\x02\x7f"
      "ELF",
      15);
  const Run b = Lemca("validate " + binary.string());
  CHECK(b.code == 2);
  CHECK(b.err == binary.string() + ":1:10: not a text file: control character 0x01\n");
  const fs::path latin = dir / "latin1.yaml";
  std::ofstream(latin, std::ios::binary) << "task: SECRET\xe9\xff\n";
  const Run l = Lemca("validate " + latin.string());
  CHECK(l.code == 2);
  CHECK(l.err == latin.string() + ":1:13: invalid UTF-8 (byte 0xe9)\n");
  // a design with a typo still hears which key: a key name is quoted.
  const fs::path typo = dir / "typo.yaml";
  std::ofstream(typo) << "task: point-to-disk\nname: n\nmodez: {a: {sensors: []}}\n";
  const Run t = Lemca("validate " + typo.string());
  CHECK(t.code == 2);
  CHECK_THAT(t.err, Catch::Contains(":3:1: unknown key 'modez' (did you mean 'modes'?)"));
  fs::remove_all(dir);
}

TEST_CASE("cli: lemca cost prints every mode's per-step cost in mode order", "[seeds][cli][slow]") {
  for (const fs::path& file : SeedFiles()) {
    INFO(file.string());
    const lemca::Validation v = lemca::ValidateDesignFile(file, lemca::GetTaskInfo);
    for (const std::string& structure : v.task->cost_structures()) {
      const Run run = Lemca("cost " + file.string() + " --cost-structure " + structure);
      REQUIRE(run.code == 0);
      const auto j = nlohmann::ordered_json::parse(run.out);
      REQUIRE(j["task"] == v.design.task);
      REQUIRE(j["cost_structure"] == structure);
      REQUIRE(j["modes"].size() == v.design.modes.size());
      size_t i = 0;
      for (const auto& [name, cost] : j["modes"].items()) {
        REQUIRE(name == v.design.modes[i].name);
        REQUIRE(cost.get<double>() == v.task->ModeCost(v.design.modes[i], structure));
        ++i;
      }
    }
  }
  const fs::path seed = SeedFiles().front();
  const Run defaulted = Lemca("cost " + seed.string());
  REQUIRE(defaulted.code == 0);
  const lemca::TaskInfo& task = lemca::GetTaskInfo(lemca::LoadDesignFile(seed).task);
  REQUIRE(nlohmann::json::parse(defaulted.out)["cost_structure"] == task.cost_structures().front());
  const Run unknown = Lemca("cost " + seed.string() + " --cost-structure Nope");
  REQUIRE(unknown.code == 2);
  REQUIRE(unknown.err.rfind("lemca: task " + std::string(task.name()) +
                                ": unknown cost structure 'Nope'; known: ",
                            0) == 0);
}

TEST_CASE("cli: the SPEC example prices its modes as SPEC §3 says", "[seeds][cli][slow]") {
  // tasks/point-to-disk/examples/braking-two-mode.yaml is the SPEC §3 example, verbatim.
  const fs::path file =
      fs::path(LEMCA_SOURCE_DIR) / "tasks/point-to-disk/examples/braking-two-mode.yaml";
  const Run validate = Lemca("validate " + file.string());
  REQUIRE(validate.err.empty());
  REQUIRE(validate.out == file.string() + ": ok\n");
  const Run cost = Lemca("cost " + file.string() + " --cost-structure CostlyGPS");
  REQUIRE(cost.code == 0);
  const auto j = nlohmann::ordered_json::parse(cost.out);
  REQUIRE(j["task"] == "point-to-disk");
  REQUIRE(j["modes"].begin().key() == "approach");
  REQUIRE(j["modes"]["approach"].get<double>() == Approx(0.0804).margin(5e-5));
  REQUIRE(j["modes"]["inside"].get<double>() == 0.0);
}
