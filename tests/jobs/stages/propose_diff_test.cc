// proposal/diff.patch is the diff from the parent's design.yaml to the design.yaml the propose
// stage wrote, whichever designer proposed it and however the proposal ended (accepted with a
// new name, invalid, nothing applied): the same diff the report shows.
#include <catch2/catch.hpp>

#include "engine/core/diff.h"
#include "jobs/stages/stage.h"
#include "tests/jobs/llm_fixtures.h"
#include "tests/support/local_chat_server.h"

namespace lemca::jobs {
namespace {

using namespace llm_testing;

// runs the propose job of `design` as the scheduler does.
JobRun Propose(StageContext ctx, const std::string& design) {
  ctx.design = design;
  const Stage& stage = GetStage("propose");
  return RunJob(
      ctx.fs, stage.Spec(ctx), [&]() { return stage.Run(ctx); }, /*force=*/false);
}

// the design.yaml the stage wrote, and its diff.patch compared with the diff from the parent.
std::string CheckDiffOfWritten(const RunTree& tree, const DesignerInput& parent,
                               const std::string& id) {
  const fs::path dir = tree.design(1, id);
  const std::string written = ReadFile(dir / "design.yaml");
  INFO(id << " design.yaml:\n" << written);
  CHECK(ReadFile(dir / "proposal" / "diff.patch") ==
        UnifiedDiff(parent.yaml, written, parent.id + "/design.yaml", id + "/design.yaml"));
  return written;
}

}  // namespace

TEST_CASE("propose: diff.patch describes the design.yaml that was written", "[propose]") {
  const fs::path run = Scratch("propose_diff");
  RealFileSystem files;
  const RunTree tree(run);
  llm::LocalChatServer server;
  Endpoint env(server.base_url());
  RunConfig config = Config();
  const DesignerInput parent = WriteDesign(run, 0, "d03");
  const std::vector<std::string> ids = {"g001_o0", "g001_o1", "g001_o2", "g001_o3"};
  GenerationPlan seeds;  // generation 0, which the offline designer reads as its archive
  seeds.variant = "ga+log";
  seeds.designs = {{parent.id, "seeds/sector5_sigma0.2.yaml", {}, {}, "seed"}};
  WritePlan(&files, tree, seeds);
  WritePlan(&files, tree, PlanOf(1, "ga+log", CandidateOf(parent), ids));
  files.Write(tree.design_log(0), "- five sectors: J 287\n");

  StageContext ctx;
  ctx.tree = tree;
  ctx.config = &config;
  ctx.task = &GetTaskInfo("point-to-disk");
  ctx.fs = &files;
  ctx.generation = 1;
  auto llm = MakeDesigner(config, nullptr, run);
  ctx.designer = llm.get();

  // accepted: the reply's NAME and DESCRIPTION are written into the file after the edit.
  server.Push(llm::Completion(kGood));
  REQUIRE(Propose(ctx, ids[0]).record.outcome == Outcome::kOk);
  const std::string accepted = CheckDiffOfWritten(tree, parent, ids[0]);
  CHECK(accepted.find("sector7 monolith") != std::string::npos);
  CHECK(ReadFile(tree.design(1, ids[0]) / "proposal" / "diff.patch").find("sector7 monolith") !=
        std::string::npos);

  // rejected twice: the last candidate is written (validation records why), and diffed.
  server.Push(llm::Completion(kMisses));
  server.Push(llm::Completion(kInvalid));
  REQUIRE(Propose(ctx, ids[1]).record.outcome == Outcome::kOk);
  CHECK(CheckDiffOfWritten(tree, parent, ids[1]).find("sectors: -3") != std::string::npos);

  // nothing applied: the file is the explanatory comment, and the diff says so.
  server.Push(llm::Completion(kMisses));
  server.Push(llm::Completion(kMisses));
  REQUIRE(Propose(ctx, ids[2]).record.outcome == Outcome::kOk);
  CHECK(CheckDiffOfWritten(tree, parent, ids[2]).rfind("# no design was proposed", 0) == 0);

  // the offline designer's proposals go through the same stage.
  config.designer = "offline";
  auto offline = MakeDesigner(config, nullptr, run);
  REQUIRE(offline->kind() == "offline");
  ctx.designer = offline.get();
  REQUIRE(Propose(ctx, ids[3]).record.outcome == Outcome::kOk);
  CHECK(CheckDiffOfWritten(tree, parent, ids[3]) != parent.yaml);
  fs::remove_all(run);
}

}  // namespace lemca::jobs
