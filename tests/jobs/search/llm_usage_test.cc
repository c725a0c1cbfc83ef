// The run's LLM usage: per-proposal and per-summary usage.json files are summed into
// gen_<g>/usage.json and the run's usage.json, and the hard token cap is the run's: a stage
// that would start past it stops with "llm usage budget reached" (finished work kept), a new
// process of the same run starts from what the run already spent, and raising the cap resumes.
#include "jobs/search/llm_usage.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "engine/llm/reply.h"
#include "jobs/stages/stage.h"
#include "tests/jobs/llm_fixtures.h"
#include "tests/support/local_chat_server.h"

namespace lemca::jobs {
namespace {

using namespace llm_testing;

nlohmann::json Json(const fs::path& p) { return nlohmann::json::parse(ReadFile(p)); }

// runs one stage job as the scheduler does (fresh jobs are skipped).
JobRun RunStage(const char* name, StageContext ctx, const std::string& design) {
  ctx.design = design;
  const Stage& stage = GetStage(name);
  return RunJob(
      ctx.fs, stage.Spec(ctx), [&]() { return stage.Run(ctx); }, /*force=*/false);
}

}  // namespace

TEST_CASE("llm usage: the budget cap is the run's and raising it resumes", "[search]") {
  const fs::path run = Scratch("budget");
  RealFileSystem files;
  const RunTree tree(run);
  llm::LocalChatServer server;
  RunConfig config = Config();
  const DesignerInput parent = WriteDesign(run, 0, "d03");
  WritePlan(&files, tree, PlanOf(1, "ga+log", CandidateOf(parent), {"g001_o0", "g001_o1"}));
  files.Write(tree.design_log(0), "- five sectors: J 287\n");

  StageContext ctx;
  ctx.tree = tree;
  ctx.config = &config;
  ctx.task = &GetTaskInfo("point-to-disk");
  ctx.fs = &files;

  {
    Endpoint env(server.base_url(), {{"LEMCA_LLM_BUDGET_TOKENS", "200"}});
    std::string announcement;
    auto designer = MakeDesigner(config, &announcement, run);
    CHECK(announcement.find("this run has used") == std::string::npos);
    ctx.designer = designer.get();

    // the log of generation 0 (30 tokens), then one proposal reaches the cap (210 >= 200).
    SummaryContext sc;
    sc.task = ctx.task;
    sc.config = &config;
    sc.generation = 0;
    sc.save_dir = tree.gen(0) / "summary";
    server.Push(llm::Completion("# Design log\n\n- five sectors: J 287\n", "stop", 20, 10));
    designer->Summarize(sc);
    server.Push(llm::Completion(kGood, "stop", 100, 80));
    ctx.generation = 1;
    CHECK(RunStage("propose", ctx, "g001_o0").record.outcome == Outcome::kOk);
    CHECK_THROWS_WITH(RunStage("propose", ctx, "g001_o1"),
                      Catch::StartsWith("llm usage budget reached while proposing g001_o1") &&
                          Catch::Contains("LEMCA_LLM_BUDGET_TOKENS"));
    CHECK(server.requests().size() == 2);  // the refused proposal made no call
  }

  // nothing already computed is lost: the first offspring is done and stays fresh.
  ctx.designer = nullptr;
  const auto o0 = tree.design(1, "g001_o0");
  CHECK(ReadFile(o0 / "design.yaml").find("sectors: 7") != std::string::npos);

  // per generation and per run: the proposal's and the summary's usage.json summed.
  WriteUsageTotals(tree, 0);
  WriteUsageTotals(tree, 1);
  const auto gen0 = Json(tree.gen(0) / "usage.json");
  CHECK(gen0["calls"] == 1);
  CHECK(gen0["prompt_tokens"] == 20);
  CHECK(gen0["completion_tokens"] == 10);
  CHECK(gen0["total_tokens"] == 30);
  const auto gen1 = Json(tree.gen(1) / "usage.json");
  CHECK(gen1["calls"] == 1);
  CHECK(gen1["total_tokens"] == 180);
  const auto total = Json(run / "usage.json");
  CHECK(total["calls"] == 2);
  CHECK(total["prompt_tokens"] == 120);
  CHECK(total["completion_tokens"] == 90);
  CHECK(total["total_tokens"] == 210);

  // a new process of the run under the same cap starts from 210 tokens: no call is made.
  {
    Endpoint env(server.base_url(), {{"LEMCA_LLM_BUDGET_TOKENS", "200"}});
    std::string announcement;
    auto designer = MakeDesigner(config, &announcement, run);
    CHECK(announcement.find("this run has used 210 tokens in 2 calls") != std::string::npos);
    ctx.designer = designer.get();
    CHECK_THROWS_WITH(RunStage("propose", ctx, "g001_o1"),
                      Catch::Contains("llm usage budget reached"));
    // the stop is typed (the driver tells it apart), for a proposal and for the design log.
    CHECK_THROWS_AS(RunStage("propose", ctx, "g001_o1"), LimitReached);
    SummaryContext sc;
    sc.task = ctx.task;
    sc.config = &config;
    sc.generation = 1;
    sc.save_dir = tree.gen(1) / "summary";
    CHECK_THROWS_AS(designer->Summarize(sc), LimitReached);
    CHECK(server.requests().size() == 2);
  }

  // a raised cap resumes: the done offspring is skipped, the other one is proposed.
  {
    Endpoint env(server.base_url(), {{"LEMCA_LLM_BUDGET_TOKENS", "1000"}});
    auto designer = MakeDesigner(config, nullptr, run);
    ctx.designer = designer.get();
    server.Push(llm::Completion(kGood, "stop", 100, 50));
    CHECK_FALSE(RunStage("propose", ctx, "g001_o0").ran);
    CHECK(RunStage("propose", ctx, "g001_o1").record.outcome == Outcome::kOk);
    CHECK(server.requests().size() == 3);
  }
  WriteUsageTotals(tree, 1);
  CHECK(Json(tree.gen(1) / "usage.json")["total_tokens"] == 330);
  CHECK(Json(tree.gen(1) / "usage.json")["calls"] == 2);
  CHECK(Json(run / "usage.json")["total_tokens"] == 360);
  CHECK(FilesContaining(run, kKey).empty());
  fs::remove_all(run);
}

TEST_CASE("llm usage: reruns accumulate, an oversized compaction is cut, and the cap fires",
          "[search]") {
  const fs::path run = Scratch("reruns");
  RealFileSystem files;
  const RunTree tree(run);
  llm::LocalChatServer server;
  RunConfig config = Config();
  const DesignerInput parent = WriteDesign(run, 0, "d03");
  WritePlan(&files, tree, PlanOf(1, "ga+log", CandidateOf(parent), {"g001_o0"}));
  files.Write(tree.design_log(0), "- five sectors: J 287\n");
  SummaryContext sc;
  sc.task = &GetTaskInfo("point-to-disk");
  sc.config = &config;
  sc.generation = 0;
  sc.save_dir = tree.gen(0) / "summary";
  const std::string huge = "# Design log\n\n" + std::string(300 << 10, 'x') + "\n";

  // each rerun of a failing compaction is a new process, seeded with what the run spent:
  // 30 tokens a call under a cap of 70 stops after the third call (90 >= 70).
  for (int rerun = 0; rerun < 4; ++rerun) {
    Endpoint env(server.base_url(), {{"LEMCA_LLM_BUDGET_TOKENS", "70"}});
    auto designer = MakeDesigner(config, nullptr, run);
    if (rerun < 3) server.Push(llm::Completion(huge, "stop", 20, 10));
    INFO("rerun " << rerun);
    CHECK_THROWS_WITH(designer->Summarize(sc),
                      Catch::Contains(rerun < 3 ? "more than the 262144-byte limit"
                                                : "llm usage budget reached while compacting"));
    if (rerun == 2) {
      // the reply is stored once, cut to the limit.
      const std::string stored = ReadFile(tree.gen(0) / "summary" / "call_1.reply.md");
      CHECK(stored.size() < llm::kMaxReplyBytes + 200);
      CHECK_THAT(stored, Catch::Contains("reply truncated here: it was 307215 bytes"));
    }
  }
  CHECK(server.requests().size() == 3);
  CHECK(RunUsage(tree).calls == 3);
  CHECK(RunUsage(tree).total_tokens == 90);

  // a proposal that is redone (its proposal/ folder cleared) still counts its first call.
  {
    Endpoint env(server.base_url(), {{"LEMCA_LLM_BUDGET_TOKENS", "1000"}});
    auto designer = MakeDesigner(config, nullptr, run);
    StageContext ctx;
    ctx.tree = tree;
    ctx.config = &config;
    ctx.task = &GetTaskInfo("point-to-disk");
    ctx.fs = &files;
    ctx.designer = designer.get();
    ctx.generation = 1;
    ctx.design = "g001_o0";
    const Stage& propose = GetStage("propose");
    for (int attempt = 0; attempt < 2; ++attempt) {
      server.Push(llm::Completion(kGood, "stop", 100, 80));
      CHECK(RunJob(
                &files, propose.Spec(ctx), [&]() { return propose.Run(ctx); }, true)
                .record.outcome == Outcome::kOk);
    }
  }
  CHECK(ReadUsage(tree.design(1, "g001_o0") / "proposal" / "usage.json").total_tokens == 180);
  WriteUsageTotals(tree, 1);
  CHECK(Json(tree.gen(1) / "usage.json")["total_tokens"] == 360);
  CHECK(Json(run / "usage.json")["total_tokens"] == 450);
  CHECK(Json(run / "usage.json")["calls"] == 5);
  CHECK(FilesContaining(run, kKey).empty());
  fs::remove_all(run);
}

TEST_CASE("llm usage: totals are rewritten only when they change", "[search]") {
  const fs::path run = Scratch("usage_files");
  const RunTree tree(run);
  fs::create_directories(tree.design(2, "g002_o0") / "proposal");
  llm::UsageTotals u;
  u.calls = 2;
  u.prompt_tokens = 300;
  u.completion_tokens = 45;
  u.total_tokens = 345;
  u.usd = 0.25;
  WriteFileAtomic(tree.design(2, "g002_o0") / "proposal" / "usage.json", UsageJson(u));
  WriteUsageTotals(tree, 2);
  const auto before = fs::last_write_time(run / "usage.json");
  const llm::UsageTotals back = ReadUsage(tree.gen(2) / "usage.json");
  CHECK(back.calls == 2);
  CHECK(back.total_tokens == 345);
  CHECK(back.usd == Approx(0.25));
  CHECK(DescribeUsage(back) == "345 tokens in 2 calls, 0.25 USD");
  WriteUsageTotals(tree, 2);
  CHECK(fs::last_write_time(run / "usage.json") == before);

  // a generation without any usage file writes nothing unless asked.
  fs::create_directories(tree.gen(3));
  WriteUsageTotals(tree, 3);
  CHECK_FALSE(fs::exists(tree.gen(3) / "usage.json"));
  WriteUsageTotals(tree, 3, /*always=*/true);
  CHECK(ReadUsage(tree.gen(3) / "usage.json").calls == 0);

  // absurd counts saved by older code (an endpoint's -5 or 1e308) are clamped, not fatal:
  // such a file must not stop every later run.
  WriteFileAtomic(tree.design(2, "g002_o0") / "proposal" / "usage.json",
                  R"({"calls": -1, "prompt_tokens": 1e308, "completion_tokens": -5,)"
                  R"( "total_tokens": 7, "usd": -3})");
  const llm::UsageTotals clamped = RunUsage(tree);
  CHECK(clamped.calls == 0);
  CHECK(clamped.prompt_tokens == 1'000'000'000'000LL);
  CHECK(clamped.completion_tokens == 0);
  CHECK(clamped.total_tokens == 7);
  CHECK(clamped.usd == 0.0);
  // a file that is not a usage object at all is named.
  WriteFileAtomic(tree.design(2, "g002_o0") / "proposal" / "usage.json", "[1, 2]");
  CHECK_THROWS_WITH(RunUsage(tree), Catch::Contains("proposal/usage.json: not a usage.json"));
  fs::remove_all(run);
}

}  // namespace lemca::jobs
