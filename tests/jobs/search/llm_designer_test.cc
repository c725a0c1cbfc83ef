// The LLM designer's propose stage end to end against a scripted OpenAI-compatible server on
// 127.0.0.1 (the real curl client, RefineDesign, validation and artifacts): a good diff is
// accepted with its name, a diff that does not apply is retried with the exact error, a
// reply that fails twice leaves an invalid offspring with its reason, every call is saved
// under proposal/, and the api key is nowhere on disk.
#include "jobs/search/llm_designer.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/jobs/llm_fixtures.h"
#include "tests/support/local_chat_server.h"

namespace lemca::jobs {
namespace {

using namespace llm_testing;

DesignerInput Parent(const fs::path& run) { return WriteDesign(run, 0, "d03"); }

ProposalContext Context(const fs::path& run, const RunConfig& config, const DesignerInput& parent,
                        const std::string& id) {
  ProposalContext c;
  c.task = &GetTaskInfo("point-to-disk");
  c.config = &config;
  c.generation = 1;
  c.offspring_id = id;
  c.parent = parent;
  DesignerInput insp = parent;
  insp.id = "d07";
  insp.design.name = "seven-sector reference";
  insp.metrics.J_mean = 311.5;
  c.inspirations = {insp};
  c.design_log = "- sector radars with 7 sectors reached J 310 at R 0.05\n";
  c.objective = "improve";
  c.proposal_dir = run / "gen_001" / "designs" / id / "proposal";
  c.run_dir = run;
  return c;
}

}  // namespace

TEST_CASE("llm designer: a good diff is accepted and every call is saved", "[search]") {
  const fs::path run = Scratch("good");
  llm::LocalChatServer server;
  Endpoint env(server.base_url());
  const RunConfig config = Config();
  std::string announcement;
  std::unique_ptr<Designer> designer = MakeDesigner(config, &announcement);
  CHECK(designer->kind() == "llm");
  CHECK(announcement.find("designer: llm") == 0);
  CHECK(announcement.find(kKey) == std::string::npos);

  server.Push(llm::Completion(kGood));
  const DesignerInput parent = Parent(run);
  const ProposalContext c = Context(run, config, parent, "g001_o0");
  const Proposal p = designer->Propose(c);

  CHECK(p.name == "sector7 monolith");
  CHECK(p.rationale == "seven sectors resolve the bearing better");
  const Validation v = ValidateDesignText(p.yaml, "design.yaml", Lookup);
  REQUIRE(v.ok());
  CHECK(v.design.name == "sector7 monolith");
  CHECK(v.design.rationale.find("seven sectors") != std::string::npos);
  CHECK(v.design.modes[0].sensors[0].numbers.at("sectors") == 7);

  // the prompt: task card, the parent's metrics read from metrics.h5, inspiration, log.
  const std::string prompt = ReadFile(c.proposal_dir / "call_1.prompt.md");
  const std::string card = ReadFile(fs::path(TaskDir("point-to-disk")) / "task_card.md");
  CHECK(prompt.find(card.substr(0, 200)) != std::string::npos);
  // the task card shows no cost structure but the run's, whose text the prompt has once
  CHECK(prompt.find("cost structure CheapGPS") == std::string::npos);
  CHECK(prompt.find("Cost model of point-to-disk, cost structure CostlyGPS.") ==
        prompt.rfind("Cost model of point-to-disk, cost structure CostlyGPS."));
  CHECK(prompt.find("This run's cost structure is CostlyGPS") != std::string::npos);
  CHECK(prompt.find("## Predicate variables") != std::string::npos);
  CHECK(prompt.find("287.125") != std::string::npos);
  CHECK(prompt.find("0.0731") != std::string::npos);
  CHECK(prompt.find("36.55") != std::string::npos);
  CHECK(prompt.find("Reference design 1: seven-sector reference") != std::string::npos);
  CHECK(prompt.find("311.5") != std::string::npos);
  CHECK(prompt.find("reached J 310 at R 0.05") != std::string::npos);
  CHECK(prompt.find("J >= 300") != std::string::npos);
  const auto messages = nlohmann::json::parse(ReadFile(c.proposal_dir / "call_1.messages.json"));
  REQUIRE(messages.size() == 2);
  CHECK(messages[0]["role"] == "system");
  CHECK(ReadFile(c.proposal_dir / "call_1.reply.md") == kGood);
  const auto meta = nlohmann::json::parse(ReadFile(c.proposal_dir / "call_1.json"));
  CHECK(meta["model"] == "local-model");
  CHECK(meta["prompt_tokens"] == 100);
  CHECK(meta["completion_tokens"] == 50);
  CHECK(meta["retry_round"] == 0);
  CHECK(meta["accepted"] == true);
  CHECK(meta["latency_s"].get<double>() > 0.0);
  const auto usage = nlohmann::json::parse(ReadFile(c.proposal_dir / "usage.json"));
  CHECK(usage["total_tokens"] == 150);

  // the key went over the wire and nowhere else.
  REQUIRE(server.requests().size() == 1);
  CHECK(server.requests()[0].headers.at("authorization") == std::string("Bearer ") + kKey);
  CHECK(FilesContaining(run, kKey).empty());
  fs::remove_all(run);
}

TEST_CASE("llm designer: a diff that does not apply is retried with the error", "[search]") {
  const fs::path run = Scratch("retry");
  llm::LocalChatServer server;
  Endpoint env(server.base_url());
  const RunConfig config = Config();
  std::unique_ptr<Designer> designer = MakeDesigner(config, nullptr);
  server.Push(llm::Completion(kMisses));
  server.Push(llm::Completion(kGood));
  const ProposalContext c = Context(run, config, Parent(run), "g001_o1");
  const Proposal p = designer->Propose(c);
  CHECK(p.name == "sector7 monolith");
  CHECK(ValidateDesignText(p.yaml, "design.yaml", Lookup).ok());

  // the second call carried the failed reply and the exact error.
  const auto first = nlohmann::json::parse(ReadFile(c.proposal_dir / "call_1.json"));
  CHECK(first["accepted"] == false);
  const std::string error = first["error"];
  CHECK(error.find("sectors: 99") != std::string::npos);
  const auto second = nlohmann::json::parse(ReadFile(c.proposal_dir / "call_2.messages.json"));
  REQUIRE(second.size() == 4);
  CHECK(second[2]["role"] == "assistant");
  CHECK(second[2]["content"] == kMisses);
  CHECK(second[3]["content"].get<std::string>().find(error) != std::string::npos);
  CHECK(nlohmann::json::parse(ReadFile(c.proposal_dir / "call_2.json"))["retry_round"] == 1);
  CHECK(nlohmann::json::parse(ReadFile(c.proposal_dir / "usage.json"))["calls"] == 2);
  CHECK(FilesContaining(run, kKey).empty());
  fs::remove_all(run);
}

TEST_CASE("llm designer: a call in flight is shown with its elapsed time", "[llm]") {
  const fs::path run = Scratch("heartbeat");
  llm::LocalChatServer server;
  Endpoint env(server.base_url());
  const RunConfig config = Config();
  std::unique_ptr<Designer> designer = MakeDesigner(config, nullptr);
  llm::ScriptedResponse slow = llm::Completion(kGood);
  slow.delay_s = 6.0;  // one progress line comes every 5 s
  server.Push(slow);
  ProposalContext c = Context(run, config, Parent(run), "g001_o1");
  std::vector<std::string> lines;
  c.progress = [&](const std::string& line) { lines.push_back(line); };
  const Proposal p = designer->Propose(c);
  CHECK(p.name == "sector7 monolith");
  REQUIRE(lines.size() == 1);
  CHECK_THAT(lines[0], Catch::StartsWith("llm call 1 in flight: 5 s (timeout "));
  fs::remove_all(run);
}

TEST_CASE("llm designer: a reply that fails twice leaves an invalid offspring", "[search]") {
  const fs::path run = Scratch("invalid");
  llm::LocalChatServer server;
  Endpoint env(server.base_url());
  const RunConfig config = Config();
  std::unique_ptr<Designer> designer = MakeDesigner(config, nullptr);
  server.Push(llm::Completion(kMisses));
  server.Push(llm::Completion(kInvalid));
  const ProposalContext c = Context(run, config, Parent(run), "g001_o2");
  const Proposal p = designer->Propose(c);
  CHECK(server.pending() == 0);
  CHECK(server.requests().size() == 2);  // max_retries = 1: no third call
  // the last candidate applied but does not validate: validation will say why.
  CHECK(p.yaml.find("sectors: -3") != std::string::npos);
  CHECK_FALSE(ValidateDesignText(p.yaml, "design.yaml", Lookup).ok());
  CHECK(p.rationale.find("failed 2 time(s)") != std::string::npos);
  CHECK(ReadFile(c.proposal_dir / "outcome.md").find("result: invalid") != std::string::npos);
  CHECK(FilesContaining(run, kKey).empty());
  fs::remove_all(run);
}

TEST_CASE("llm designer: replies that never apply leave no design and say why", "[search]") {
  const fs::path run = Scratch("noapply");
  llm::LocalChatServer server;
  Endpoint env(server.base_url());
  const RunConfig config = Config();
  std::unique_ptr<Designer> designer = MakeDesigner(config, nullptr);
  server.Push(llm::Completion(kMisses));
  server.Push(llm::Completion(kMisses));
  const ProposalContext c = Context(run, config, Parent(run), "g001_o4");
  const Proposal p = designer->Propose(c);
  CHECK(p.yaml.empty());
  CHECK(p.rationale.find("failed 2 time(s)") != std::string::npos);
  CHECK(p.rationale.find("sectors: 99") != std::string::npos);
  CHECK(p.rationale.find('\n') == std::string::npos);
  CHECK(fs::exists(c.proposal_dir / "call_2.reply.md"));
  fs::remove_all(run);
}

TEST_CASE("llm designer: endpoint failures stop the stage with a clear error", "[search]") {
  const fs::path run = Scratch("down");
  llm::LocalChatServer server;
  Endpoint env(server.base_url());
  ::setenv("LEMCA_LLM_MAX_RETRIES", "1", 1);
  const RunConfig config = Config();
  std::unique_ptr<Designer> designer = MakeDesigner(config, nullptr);
  ::unsetenv("LEMCA_LLM_MAX_RETRIES");
  server.Push(llm::ErrorResponse(500, "server_error", "boom"));
  server.Push(llm::ErrorResponse(500, "server_error", "boom again"));
  const ProposalContext c = Context(run, config, Parent(run), "g001_o3");
  try {
    designer->Propose(c);
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find("llm endpoint failed while proposing g001_o3") == 0);
    CHECK(std::string(e.what()).find(kKey) == std::string::npos);
  }
  CHECK(ReadFile(c.proposal_dir / "outcome.md").find("endpoint error") != std::string::npos);
  CHECK(FilesContaining(run, kKey).empty());
  fs::remove_all(run);
}

TEST_CASE("llm designer: the design log is one compaction call, saved", "[search]") {
  const fs::path run = Scratch("summary");
  llm::LocalChatServer server;
  Endpoint env(server.base_url());
  const RunConfig config = Config();
  std::unique_ptr<Designer> designer = MakeDesigner(config, nullptr);
  const DesignerInput parent = Parent(run);
  DesignResult r;
  r.id = parent.id;
  r.generation = 0;
  r.status = "ok";
  r.name = parent.design.name;
  r.metrics = parent.metrics;
  SummaryContext c;
  c.task = &GetTaskInfo("point-to-disk");
  c.config = &config;
  c.generation = 0;
  c.new_designs = {r};
  c.archive = {r};
  c.save_dir = run / "gen_000" / "summary";
  server.Push(llm::Completion(
      "<think>scratch</think>\n# Design log\n\n- five sectors: J 287 at R 0.073\n"));
  const std::string log = designer->Summarize(c);
  CHECK(log.find("- five sectors: J 287 at R 0.073") != std::string::npos);
  CHECK(log.find("scratch") == std::string::npos);
  const std::string prompt = ReadFile(c.save_dir / "call_1.prompt.md");
  CHECK(prompt.find("sector5_sigma0.2") != std::string::npos);
  CHECK(prompt.find("287.125") != std::string::npos);
  CHECK(prompt.find("sigma_theta: 0.2") != std::string::npos);  // the design file itself
  CHECK(fs::exists(c.save_dir / "call_1.json"));
  CHECK(FilesContaining(run, kKey).empty());

  // a slow compaction call is shown while it is in flight, as a proposal's is
  llm::ScriptedResponse slow = llm::Completion("# Design log\n\n- slow\n");
  slow.delay_s = 6.0;  // one progress line comes every 5 s
  server.Push(slow);
  std::vector<std::string> lines;
  c.progress = [&](const std::string& line) { lines.push_back(line); };
  c.save_dir = run / "gen_001" / "summary";
  CHECK(designer->Summarize(c).find("- slow") != std::string::npos);
  REQUIRE(lines.size() == 1);
  CHECK_THAT(lines[0], Catch::StartsWith("llm call 1 in flight: 5 s (timeout "));
  fs::remove_all(run);
}

TEST_CASE("designer factory: offline without an endpoint, llm needs one", "[search]") {
  ::unsetenv("LEMCA_LLM_BASE_URL");
  RunConfig config = Config();
  config.designer = "auto";
  std::string announcement;
  CHECK(MakeDesigner(config, &announcement)->kind() == "offline");
  CHECK(announcement == "designer: offline (no LEMCA_LLM_BASE_URL set)");
  config.designer = "llm";
  CHECK_THROWS_WITH(MakeDesigner(config, nullptr),
                    Catch::Contains("designer: llm needs an OpenAI-compatible endpoint"));
  {
    Endpoint env("http://127.0.0.1:9/v1");
    config.designer = "auto";
    CHECK(MakeDesigner(config, &announcement)->kind() == "llm");
    CHECK(announcement.find("key") != std::string::npos);
    CHECK(announcement.find(kKey) == std::string::npos);
  }
}

}  // namespace lemca::jobs
