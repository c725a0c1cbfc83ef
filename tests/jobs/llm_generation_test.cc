// End to end with the LLM designer: the real `lemca generation` (driver, stages, curl client,
// smoke training) on point-to-disk with designer: llm against a scripted OpenAI-compatible
// server in this process. One offspring gets a good diff, one a diff that does not apply
// and then a fix, one invalid YAML twice (recorded invalid; the generation goes on). Every
// call is saved, usage is summed per generation and run, and the api key is on no file.
#include <stdlib.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/io/artifacts.h"
#include "jobs/tree.h"
#include "tests/jobs/llm_fixtures.h"
#include "tests/jobs/run_util.h"
#include "tests/support/local_chat_server.h"

namespace lemca::jobs {
namespace {

using namespace lemca::jobs::testing;
using json = nlohmann::json;

// edits every seed can take: its one mode renamed (a real change that validates).
const std::string kRename =
    "NAME: renamed-monolith\n"
    "DESCRIPTION: the same sensing under a clearer mode name\n"
    "<<<<<<< SEARCH\nmodes:\n  monolith:\n=======\nmodes:\n  main:\n>>>>>>> REPLACE\n"
    "<<<<<<< SEARCH\n  - {mode: monolith}\n=======\n  - {mode: main}\n>>>>>>> REPLACE\n";

const std::string kNoMatch =
    "NAME: nine\nDESCRIPTION: nine sectors\n"
    "<<<<<<< SEARCH\n      sectors: 99\n=======\n      sectors: 9\n>>>>>>> REPLACE\n";

const std::string kBrokenYaml =
    "NAME: broken\nDESCRIPTION: not yaml\n"
    "```yaml\ntask: point-to-disk\nname: broken\nmodes: {monolith: {sensors: [\n```\n";

std::string Log(int g) {
  return "# Design log\n\n- generation " + std::to_string(g) +
         ": renaming a mode changes nothing\n";
}

// the smoke config with the LLM designer and three offspring (or the given variant, two).
fs::path LlmSmokeConfig(const fs::path& dir, const std::string& variant = "") {
  std::string text = Slurp(SmokeConfig());
  auto replace = [&](const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
  };
  replace("designer: offline", "designer: llm");
  if (variant.empty()) {
    replace("offspring: 2", "offspring: 3");
  } else {
    replace("variant: ga+log", "variant: " + variant);
  }
  const fs::path file = dir / "llm_smoke.yaml";
  WriteFileAtomic(file, text);
  return file;
}

json Json(const fs::path& p) { return json::parse(Slurp(p)); }

}  // namespace

TEST_CASE("llm generation: a smoke generation with the llm designer saves every call",
          "[e2e][slow]") {
  REQUIRE(fs::exists(LemcaBinary()));
  const fs::path dir = ScratchDir("llm_generation");
  const fs::path run = dir / "run";
  const RunTree tree(run);
  llm::LocalChatServer server;
  const std::string key = "sk-e2e-marker-" + std::to_string(::getpid()) + "-b4c1";
  llm_testing::Endpoint env(server.base_url(), {{"LEMCA_LLM_API_KEY", key}});

  // the calls in the driver's order: the log of gen 0, the three proposals, the log of gen 1.
  server.Push(llm::Completion(Log(0)));
  server.Push(llm::Completion(kRename));
  server.Push(llm::Completion(kNoMatch));
  server.Push(llm::Completion(kRename));
  server.Push(llm::Completion(kBrokenYaml));
  server.Push(llm::Completion(kBrokenYaml));
  server.Push(llm::Completion(Log(1)));

  const RunResult result = Lemca({"generation", "--run", run.string(), "--gen", "1", "--config",
                                  LlmSmokeConfig(dir).string(), "--quiet", "--no-report"},
                                 dir / "generation.log");
  INFO(result.output);
  REQUIRE(result.rc == 0);
  WARN("llm smoke generation 0+1 wall time: " << result.wall_s << " s");
  CHECK(result.output.find("designer: llm (") != std::string::npos);
  CHECK(server.pending() == 0);
  CHECK(server.requests().size() == 7);

  // every call of every offspring, and the summary calls.
  const std::vector<std::pair<std::string, int>> calls = {
      {"g001_o0", 1}, {"g001_o1", 2}, {"g001_o2", 2}};
  for (const auto& [id, n] : calls) {
    const fs::path proposal = tree.design(1, id) / "proposal";
    for (int k = 1; k <= n; ++k) {
      for (const char* ext : {".prompt.md", ".reply.md", ".json", ".messages.json"}) {
        INFO(id << " call " << k << ext);
        CHECK(fs::is_regular_file(proposal / ("call_" + std::to_string(k) + ext)));
      }
    }
    CHECK_FALSE(fs::exists(proposal / ("call_" + std::to_string(n + 1) + ".json")));
    CHECK(Json(proposal / "usage.json")["calls"] == n);
  }
  for (int g = 0; g <= 1; ++g) {
    CHECK(Slurp(tree.gen(g) / "summary" / "call_1.reply.md") == Log(g));
    CHECK(Slurp(tree.design_log(g)).find("generation " + std::to_string(g) + ": renaming") !=
          std::string::npos);
  }
  CHECK(Slurp(tree.design(1, "g001_o1") / "proposal" / "call_2.prompt.md").find("sectors: 99") !=
        std::string::npos);

  // the good offspring were trained and evaluated; the broken one is invalid.
  for (const std::string id : {"g001_o0", "g001_o1"}) {
    INFO(id);
    CHECK(Slurp(tree.design(1, id) / "validation.txt") == "ok\n");
    CHECK(Slurp(tree.design(1, id) / "design.yaml").find("  main:") != std::string::npos);
    CHECK(Slurp(tree.design(1, id) / "design.yaml").find("name: renamed-monolith") !=
          std::string::npos);
    CHECK(fs::is_regular_file(tree.design(1, id) / "metrics.h5"));
  }
  // g001_o1 is the same controller as g001_o0 (the same reply): trained once, reused with its
  // own identity, and the compaction call is told so.
  CHECK_THAT(Slurp(tree.design(1, "g001_o1") / ".lemca" / "synthesize.json"),
             Catch::Contains("trained once: the same controller as g001_o0"));
  CHECK_THAT(Slurp(tree.design(1, "g001_o0") / ".lemca" / "synthesize.json"),
             !Catch::Contains("trained once"));
  CHECK(io::ReadMetrics(tree.design(1, "g001_o1") / "metrics.h5").J_mean ==
        io::ReadMetrics(tree.design(1, "g001_o0") / "metrics.h5").J_mean);
  CHECK(io::ReadTrainLog(tree.design(1, "g001_o1") / "train.h5").rows.size() ==
        io::ReadTrainLog(tree.design(1, "g001_o0") / "train.h5").rows.size());
  CHECK_THAT(server.requests().back().body,
             Catch::Contains("note: trained once: the same controller as g001_o0"));
  CHECK(Slurp(tree.design(1, "g001_o2") / "validation.txt") != "ok\n");
  CHECK_FALSE(fs::exists(tree.design(1, "g001_o2") / "checkpoint.h5"));
  const auto archive = io::ReadArchive(tree.archive());
  REQUIRE(archive.size() == 6);
  int invalid = 0;
  for (const auto& row : archive) invalid += !row.valid;
  CHECK(invalid == 1);

  // usage: 150 tokens a call (the server's 100 + 50).
  const json gen0 = Json(tree.gen(0) / "usage.json");
  CHECK(gen0["calls"] == 1);
  CHECK(gen0["total_tokens"] == 150);
  const json gen1 = Json(tree.gen(1) / "usage.json");
  CHECK(gen1["calls"] == 6);
  CHECK(gen1["prompt_tokens"] == 600);
  CHECK(gen1["completion_tokens"] == 300);
  CHECK(gen1["total_tokens"] == 900);
  const json total = Json(run / "usage.json");
  CHECK(total["calls"] == 7);
  CHECK(total["total_tokens"] == 1050);

  // the report shows the run's tokens and each proposal's, linked to its prompts and replies.
  const RunResult report = Lemca({"report", run.string()}, dir / "report.log");
  INFO(report.output);
  REQUIRE(report.rc == 0);
  const std::string page = Slurp(run / "report" / "index.html");
  CHECK_THAT(page, Catch::Contains("<h2>LLM usage</h2><p>7 calls, 700 prompt + 350 completion "
                                   "tokens (1050 in all)"));
  CHECK_THAT(page, Catch::Contains("<tr><td><a href=\"#g001_o1\">g001_o1</a></td><td>1</td><td>2</"
                                   "td><td>200</td><td>100</td>"));
  for (const char* file : {"call_2.prompt.md", "call_2.reply.md"}) {
    const std::string link = std::string("../gen_001/designs/g001_o1/proposal/") + file;
    CHECK_THAT(page, Catch::Contains("href=\"" + link + "\""));
    CHECK(fs::is_regular_file(run / "report" / link));
  }

  // the key went to the server on every call and was written nowhere.
  for (const auto& request : server.requests()) {
    CHECK(request.headers.at("authorization") == "Bearer " + key);
  }
  CHECK(llm_testing::FilesContaining(run, key).empty());
  CHECK(result.output.find(key) == std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("llm generation: single-chat proposes the offspring in one conversation", "[e2e][slow]") {
  REQUIRE(fs::exists(LemcaBinary()));
  const fs::path dir = ScratchDir("llm_single_chat_generation");
  const fs::path run = dir / "run";
  const RunTree tree(run);
  llm::LocalChatServer server;
  llm_testing::Endpoint env(server.base_url());
  const std::string cruise =
      "NAME: cruise\nDESCRIPTION: another name\n"
      "<<<<<<< SEARCH\nmodes:\n  monolith:\n=======\nmodes:\n  cruise:\n>>>>>>> REPLACE\n"
      "<<<<<<< SEARCH\n  - {mode: monolith}\n=======\n  - {mode: cruise}\n>>>>>>> REPLACE\n";
  server.Push(llm::Completion(Log(0)));
  server.Push(llm::Completion(kRename));
  server.Push(llm::Completion(cruise));
  server.Push(llm::Completion(Log(1)));
  const RunResult result =
      Lemca({"generation", "--run", run.string(), "--gen", "1", "--config",
             LlmSmokeConfig(dir, "single-chat").string(), "--quiet", "--no-report"},
            dir / "generation.log");
  INFO(result.output);
  REQUIRE(result.rc == 0);
  REQUIRE(server.requests().size() == 4);

  // the second offspring's request holds the first one's turn, reply and pending result.
  const json first = json::parse(server.requests()[1].body)["messages"];
  const json second = json::parse(server.requests()[2].body)["messages"];
  REQUIRE(first.size() == 2);
  REQUIRE(second.size() == 4);
  CHECK(second[1] == first[1]);
  CHECK(second[2]["role"] == "assistant");
  CHECK(second[2]["content"] == kRename);
  CHECK(second[3]["content"].get<std::string>().find("not evaluated yet") != std::string::npos);
  CHECK(Slurp(tree.design(1, "g001_o1") / "proposal" / "call_1.prompt.md").find(kRename) !=
        std::string::npos);
  CHECK(Slurp(tree.design(1, "g001_o1") / "design.yaml").find("  cruise:") != std::string::npos);
  CHECK(Json(run / "usage.json")["calls"] == 4);

  // a rerun of the finished generation asks the LLM nothing.
  const RunResult again =
      Lemca({"generation", "--run", run.string(), "--gen", "1", "--quiet", "--no-report"},
            dir / "again.log");
  INFO(again.output);
  CHECK(again.rc == 0);
  CHECK(server.requests().size() == 4);
  fs::remove_all(dir);
}

}  // namespace lemca::jobs
