// Variant single-chat with the LLM designer (the paper's ablation: one growing conversation
// as memory), through the propose stage against a scripted server: each proposal replays the
// run's earlier exchanges with what came of them, offspring of a generation are proposed in
// order, the conversation keeps only the newest turns, and its fingerprint covers what it read.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "jobs/search/llm_designer.h"
#include "jobs/stages/stage.h"
#include "tests/jobs/llm_fixtures.h"
#include "tests/support/local_chat_server.h"

namespace lemca::jobs {
namespace {

using namespace llm_testing;
using json = nlohmann::json;

// an edit of the first offspring (kGood made its radar seven sectors).
const std::string kNine =
    "NAME: sector9 monolith\nDESCRIPTION: nine sectors\n"
    "<<<<<<< SEARCH\n      - {type: SectorRadar, sectors: 7,\n=======\n"
    "      - {type: SectorRadar, sectors: 9,\n>>>>>>> REPLACE\n";

JobSpec SpecOf(StageContext ctx, const char* stage, const std::string& design) {
  ctx.design = design;
  return GetStage(stage).Spec(ctx);
}

JobRun RunStage(StageContext ctx, const char* name, const std::string& design) {
  ctx.design = design;
  const Stage& stage = GetStage(name);
  return RunJob(
      ctx.fs, stage.Spec(ctx), [&]() { return stage.Run(ctx); }, /*force=*/false);
}

// the messages of the n-th request the server received.
json Sent(const llm::LocalChatServer& server, size_t n) {
  REQUIRE(server.requests().size() > n);
  return json::parse(server.requests()[n].body)["messages"];
}

// an evaluation record and metrics, as synthesize and evaluate leave them.
void MarkEvaluated(FileSystem* fs, const RunTree& tree, int g, const std::string& id, double j) {
  const fs::path dir = tree.design(g, id);
  io::WriteMetrics(dir / "metrics.h5", OneModeMetrics(j, 12.5, 0.0512, 0.001, 16));
  for (const char* stage : {"synthesize", "evaluate"}) {
    JobRecord r;
    r.stage = stage;
    r.fingerprint = "0000000000000000";
    WriteRecord(fs, RunTree::Record(dir, stage), r);
  }
}

struct ChatRun {
  explicit ChatRun(const std::string& name) : run(Scratch(name)), tree(run) {
    config = Config();
    config.variant = "single-chat";
    parent = WriteDesign(run, 0, "d03");
    ctx.tree = tree;
    ctx.config = &config;
    ctx.task = &GetTaskInfo("point-to-disk");
    ctx.fs = &files;
  }
  ~ChatRun() { fs::remove_all(run); }

  fs::path run;
  RunTree tree;
  RealFileSystem files;
  RunConfig config;
  DesignerInput parent;
  StageContext ctx;
};

}  // namespace

TEST_CASE("llm single-chat: each proposal replays the earlier exchanges and results", "[search]") {
  ChatRun r("single_chat");
  llm::LocalChatServer server;
  Endpoint env(server.base_url());
  auto designer = MakeDesigner(r.config, nullptr, r.run);
  r.ctx.designer = designer.get();
  WritePlan(&r.files, r.tree,
            PlanOf(1, "single-chat", CandidateOf(r.parent), {"g001_o0", "g001_o1"}));
  r.ctx.generation = 1;

  // offspring 1 waits for offspring 0: its conversation holds 0's exchange.
  CHECK_THROWS_WITH(RunStage(r.ctx, "propose", "g001_o1"),
                    Catch::Contains("upstream job has not run") && Catch::Contains("g001_o0"));
  CHECK(server.requests().empty());

  server.Push(llm::Completion(kGood));
  REQUIRE(RunStage(r.ctx, "propose", "g001_o0").record.outcome == Outcome::kOk);
  const json first = Sent(server, 0);
  REQUIRE(first.size() == 2);  // system + its own turn: nothing earlier in the run
  CHECK(first[1]["content"].get<std::string>().find("287.125") != std::string::npos);
  CHECK(first[1]["content"].get<std::string>().find("# Design log") == std::string::npos);
  const json exchange =
      json::parse(ReadFile(r.tree.design(1, "g001_o0") / "proposal" / "exchange.json"));
  CHECK(exchange["reply"] == kGood);
  CHECK(exchange["accepted"] == true);
  CHECK(exchange["user"] == first[1]["content"]);

  // the second offspring: the first one's turn, its reply, then "not evaluated yet" merged
  // with its own turn (roles alternate).
  server.Push(llm::Completion(kMisses));
  server.Push(llm::Completion(kMisses));
  REQUIRE(RunStage(r.ctx, "propose", "g001_o1").record.outcome == Outcome::kOk);
  const json second = Sent(server, 1);
  REQUIRE(second.size() == 4);
  CHECK(second[0] == first[0]);
  CHECK(second[1] == first[1]);
  CHECK(second[2]["role"] == "assistant");
  CHECK(second[2]["content"] == kGood);
  CHECK(second[3]["role"] == "user");
  const std::string turn = second[3]["content"];
  CHECK(turn.find("g001_o0") != std::string::npos);
  CHECK(turn.find("not evaluated yet") != std::string::npos);
  CHECK(turn.find("# Current design") != std::string::npos);
  CHECK(json::parse(ReadFile(r.tree.design(1, "g001_o1") / "proposal" /
                             "exchange.json"))["accepted"] == false);

  // generation 1 measured: o0 evaluated (J 305.25), o1 invalid.
  REQUIRE(RunStage(r.ctx, "validate", "g001_o0").record.outcome == Outcome::kOk);
  REQUIRE(RunStage(r.ctx, "validate", "g001_o1").record.outcome == Outcome::kFailed);
  MarkEvaluated(&r.files, r.tree, 1, "g001_o0", 305.25);
  Candidate newest = {"g001_o0", 1, 305.25, 0.0512, std::nullopt};
  WritePlan(&r.files, r.tree, PlanOf(2, "single-chat", newest, {"g002_o0"}));
  r.ctx.generation = 2;
  server.Push(llm::Completion(kNine));
  REQUIRE(RunStage(r.ctx, "propose", "g002_o0").record.outcome == Outcome::kOk);
  CHECK(ReadFile(r.tree.design(2, "g002_o0") / "design.yaml").find("sectors: 9") !=
        std::string::npos);
  const json third = Sent(server, 3);
  REQUIRE(third.size() >= 6);
  for (size_t i = 1; i < third.size(); ++i) {
    INFO("message " << i);
    CHECK(third[i]["role"] == (i % 2 == 1 ? "user" : "assistant"));
  }
  CHECK(third[2]["content"] == kGood);
  const std::string o0_result = third[3]["content"];
  CHECK(o0_result.find("g001_o0") != std::string::npos);
  CHECK(o0_result.find("evaluated") != std::string::npos);
  CHECK(o0_result.find("305.25") != std::string::npos);
  CHECK(third[4]["content"] == kMisses);
  const std::string o1_result = third[5]["content"];
  CHECK(o1_result.find("invalid, so it was not trained") != std::string::npos);
  CHECK(o1_result.find("# Current design") != std::string::npos);

  // the stage's fingerprint covers the results it showed.
  const JobSpec spec = SpecOf(r.ctx, "propose", "g002_o0");
  CHECK(CheckJob(r.files, spec).fresh);
  MarkEvaluated(&r.files, r.tree, 1, "g001_o0", 333.5);
  CHECK_FALSE(CheckJob(r.files, spec).fresh);
  CHECK(FilesContaining(r.run, kKey).empty());
}

TEST_CASE("llm single-chat: the conversation keeps the newest turns", "[search]") {
  ChatRun r("single_chat_window");
  llm::LocalChatServer server;
  Endpoint env(server.base_url());
  auto designer = MakeDesigner(r.config, nullptr, r.run);
  r.ctx.designer = designer.get();
  std::vector<std::string> ids;
  for (int k = 0; k <= kSingleChatTurns + 1; ++k) ids.push_back(OffspringId(1, k));
  WritePlan(&r.files, r.tree, PlanOf(1, "single-chat", CandidateOf(r.parent), ids));
  r.ctx.generation = 1;
  // the earlier offspring's exchanges as the designer leaves them (their proposals done).
  for (int k = 0; k <= kSingleChatTurns; ++k) {
    const fs::path dir = r.tree.design(1, ids[k]);
    const json exchange = {{"offspring", ids[k]},
                           {"user", "user turn of " + ids[k]},
                           {"reply", "reply of " + ids[k]},
                           {"accepted", true}};
    WriteFileAtomic(dir / "proposal" / "exchange.json", exchange.dump(2));
    JobRecord propose;
    propose.stage = "propose";
    propose.fingerprint = "0000000000000000";
    WriteRecord(&r.files, RunTree::Record(dir, "propose"), propose);
  }
  server.Push(llm::Completion(kGood));
  REQUIRE(RunStage(r.ctx, "propose", ids.back()).record.outcome == Outcome::kOk);
  const json sent = Sent(server, 0);
  REQUIRE(sent.size() == 2 + 2 * static_cast<size_t>(kSingleChatTurns));
  CHECK(sent[1]["content"] == "user turn of " + ids[1]);  // ids[0] dropped
  CHECK(sent.dump().find("reply of " + ids[0]) == std::string::npos);
  CHECK(sent[sent.size() - 2]["content"] == "reply of " + ids[kSingleChatTurns]);
}

TEST_CASE("llm single-chat: a damaged exchange record is named", "[search]") {
  ChatRun r("single_chat_bad");
  llm::LocalChatServer server;
  Endpoint env(server.base_url());
  auto designer = MakeDesigner(r.config, nullptr, r.run);
  r.ctx.designer = designer.get();
  WritePlan(&r.files, r.tree,
            PlanOf(1, "single-chat", CandidateOf(r.parent), {"g001_o0", "g001_o1"}));
  r.ctx.generation = 1;
  server.Push(llm::Completion(kGood));
  REQUIRE(RunStage(r.ctx, "propose", "g001_o0").record.outcome == Outcome::kOk);
  const fs::path file = r.tree.design(1, "g001_o0") / "proposal" / "exchange.json";
  WriteFileAtomic(file, "{\"user\": 3}");
  CHECK_THROWS_WITH(RunStage(r.ctx, "propose", "g001_o1"),
                    Catch::Contains(file.string()) && Catch::Contains("'user' and 'reply'"));
}

}  // namespace lemca::jobs
