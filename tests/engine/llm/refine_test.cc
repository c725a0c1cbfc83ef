// RefineDesign: the prompt -> reply -> apply -> validate -> retry loop over a scripted LLM.
#include "engine/llm/refine.h"

#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>

#include "engine/llm/usage_meter.h"
#include "tests/support/scripted_client.h"

namespace lemca::llm {
namespace {

const char* kParent = R"(task: point-to-disk
name: one-mode
modes:
  only:
    sensors:
      - {type: GPS, sigma_xy: 0.0}
initial:
  - {mode: only}
)";

std::string Block(const std::string& search, const std::string& replace) {
  return "NAME: edit\n<<<<<<< SEARCH\n" + search + "\n=======\n" + replace + "\n>>>>>>> REPLACE\n";
}

// a real, small check: the text parses as YAML and has a modes mapping.
void ParsesWithModes(const std::string& yaml) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw Error(std::string("design.yaml:") + std::to_string(e.mark.line + 1) + ":" +
                std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!root["modes"] || !root["modes"].IsMap()) throw Error("design.yaml: modes must be a mapping");
}

ProposalInputs Inputs() {
  ProposalInputs in;
  in.task = {"point-to-disk", "card", "CostlyGPS", "cost", "J >= 300"};
  in.parent = {"gen_000/s0", "one-mode", kParent, "- J_mean: 410\n"};
  return in;
}

TEST_CASE("a first reply that applies and validates is accepted", "[llm][refine]") {
  ScriptedLlmClient llm;
  llm.PushContent(Block("sigma_xy: 0.0", "sigma_xy: 0.05"));
  const PromptSet prompts = LoadPromptDir(DefaultPromptDir());
  const RefineOutcome out = RefineDesign(&llm, prompts, Inputs(), ParsesWithModes);
  REQUIRE(out.result.has_value());
  CHECK(out.result->new_yaml.find("sigma_xy: 0.05") != std::string::npos);
  REQUIRE(out.attempts.size() == 1);
  CHECK(out.attempts[0].error.empty());
  CHECK(out.attempts[0].messages.size() == 2);
  CHECK(out.llm_error.empty());
}

TEST_CASE("a validator error is sent back verbatim and the retry is accepted", "[llm][refine]") {
  ScriptedLlmClient llm;
  llm.PushContent(Block("modes:", "modes: [oops"));  // breaks the yaml
  llm.PushContent(Block("sigma_xy: 0.0", "sigma_xy: 0.1"));
  const PromptSet prompts = LoadPromptDir(DefaultPromptDir());
  const RefineOutcome out = RefineDesign(&llm, prompts, Inputs(), ParsesWithModes);
  REQUIRE(out.result.has_value());
  REQUIRE(out.attempts.size() == 2);
  const std::string& error = out.attempts[0].error;
  CHECK_THAT(error, Catch::StartsWith("design.yaml:"));
  // the retry conversation: system, user, the failed reply, the error.
  const std::vector<ChatMessage> second = llm.requests().at(1).messages;
  REQUIRE(second.size() == 4);
  CHECK(second[2].content == out.attempts[0].reply.content);
  CHECK_THAT(second[3].content, Catch::Contains(error));
}

TEST_CASE("two failures end without a result, every attempt kept", "[llm][refine]") {
  ScriptedLlmClient llm;
  llm.PushContent(Block("no such line", "x"));
  ChatReply cut;
  cut.content = Block("sigma_xy: 0.0", "sigma_xy: 0.2");
  cut.finish_reason = "length";
  llm.PushReply(cut);
  const PromptSet prompts = LoadPromptDir(DefaultPromptDir());
  const RefineOutcome out = RefineDesign(&llm, prompts, Inputs(), ParsesWithModes);
  CHECK_FALSE(out.result.has_value());
  REQUIRE(out.attempts.size() == 2);
  CHECK_THAT(out.attempts[0].error, Catch::StartsWith("block 1: SEARCH text not found"));
  CHECK_THAT(out.attempts[1].error, Catch::StartsWith("the reply was cut off"));
  CHECK(llm.pending() == 0);
}

TEST_CASE("an endpoint failure or the budget ends the refinement, reported", "[llm][refine]") {
  const PromptSet prompts = LoadPromptDir(DefaultPromptDir());
  ScriptedLlmClient down;
  down.PushError("LLM endpoint http://127.0.0.1:9/v1 is not reachable: refused");
  RefineOutcome out = RefineDesign(&down, prompts, Inputs(), ParsesWithModes);
  CHECK_FALSE(out.result.has_value());
  CHECK_THAT(out.llm_error, Catch::Contains("is not reachable"));
  CHECK_FALSE(out.budget_exceeded);

  ScriptedLlmClient llm;
  llm.PushContent(Block("no such line", "x"));
  UsageMeter meter(std::nullopt, UsageBudget{1, std::nullopt});
  MeteredLlmClient metered(&llm, &meter);
  out = RefineDesign(&metered, prompts, Inputs(), ParsesWithModes);
  CHECK(out.budget_exceeded);
  REQUIRE(out.attempts.size() == 1);  // the first call ran, the retry was refused
  CHECK_THAT(out.llm_error, Catch::StartsWith("LLM token budget exhausted"));
}

TEST_CASE("an oversized reply is kept once, truncated, and never sent back", "[llm][refine]") {
  ScriptedLlmClient llm;
  const std::string huge(4 << 20, 'x');  // 4 MiB, 16 times the reply limit
  llm.PushContent(huge);
  llm.PushContent(Block("sigma_xy: 0.0", "sigma_xy: 0.05"));
  const PromptSet prompts = LoadPromptDir(DefaultPromptDir());
  const RefineOutcome out = RefineDesign(&llm, prompts, Inputs(), ParsesWithModes);
  REQUIRE(out.result.has_value());
  REQUIRE(out.attempts.size() == 2);
  const RefineAttempt& first = out.attempts[0];
  CHECK_THAT(first.error, Catch::Contains("4194304 bytes") && Catch::Contains("limit"));
  CHECK(first.reply.content.size() < kMaxReplyBytes + 200);
  CHECK_THAT(first.reply.content, Catch::Contains("reply truncated here"));
  CHECK(first.reply.raw_json.empty());
  // the retry carries the error and a stand-in, not the 4 MiB.
  size_t sent = 0;
  for (const ChatMessage& m : out.attempts[1].messages) sent += m.content.size();
  CHECK(sent < 64 * 1024);
  CHECK_THAT(out.attempts[1].messages.back().content, Catch::Contains("4194304 bytes"));
  const std::vector<ChatRequest> requests = llm.requests();
  REQUIRE(requests.size() == 2);
  size_t posted = 0;
  for (const ChatMessage& m : requests[1].messages) posted += m.content.size();
  CHECK(posted == sent);
}

}  // namespace
}  // namespace lemca::llm
