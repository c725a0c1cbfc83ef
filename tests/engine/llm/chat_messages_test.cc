// The single-chat conversation (BuildChatMessages) and refining from a given conversation
// (RefineConversation): turns replayed in order, results merged with the next user turn so
// roles alternate, and the retry appended to the same conversation.
#include <catch2/catch.hpp>
#include <filesystem>

#include "engine/llm/designer_prompts.h"
#include "engine/llm/refine.h"
#include "tests/support/scripted_client.h"

namespace lemca::llm {
namespace {

namespace fs = std::filesystem;

PromptSet RepoPrompts() { return LoadPromptDir(fs::path(LEMCA_SOURCE_DIR) / "prompts"); }

ChatInputs Inputs() {
  ChatInputs in;
  in.task = {"point-to-disk", "TASK-CARD-TEXT", "CostlyGPS", "COST-MODEL-TEXT", "J >= 300"};
  in.parent = {"g002_o1", "newest-name", "name: newest-name\nsectors: 4\n", "- J mean: 299\n"};
  in.history = {
      {"USER-TURN-A", "REPLY-A", {"g001_o0", "name-a", "", "- J mean: 250.5\n"}, "evaluated"},
      {"USER-TURN-B", "REPLY-B", {"g001_o1", "name-b", "", ""}, "invalid: bad name"}};
  return in;
}

TEST_CASE("a single-chat conversation replays earlier turns with their results", "[llm][prompt]") {
  const PromptSet prompts = RepoPrompts();
  const ChatInputs in = Inputs();
  const std::vector<ChatMessage> m = BuildChatMessages(prompts, in);
  REQUIRE(m.size() == 6);
  CHECK(m[0].role == "system");
  CHECK(m[0].content.find("TASK-CARD-TEXT") != std::string::npos);
  CHECK(m[0].content.find("COST-MODEL-TEXT") != std::string::npos);
  CHECK(m[1].role == "user");
  CHECK(m[1].content == "USER-TURN-A");
  CHECK(m[2].role == "assistant");
  CHECK(m[2].content == "REPLY-A");
  // a's result, then b's own turn, in one user message.
  CHECK(m[3].role == "user");
  CHECK(m[3].content.find("g001_o0") < m[3].content.find("USER-TURN-B"));
  CHECK(m[3].content.find("250.5") != std::string::npos);
  CHECK(m[3].content.find("evaluated") != std::string::npos);
  CHECK(m[4].content == "REPLY-B");
  CHECK(m[5].content.find("invalid: bad name") != std::string::npos);
  CHECK(m[5].content.find("(not evaluated)") != std::string::npos);
  CHECK(m[5].content.find("sectors: 4") != std::string::npos);
  CHECK(m[5].content.find("- J mean: 299") != std::string::npos);
  CHECK(m[5].content.find(BuildChatUserTurn(prompts, in.parent)) != std::string::npos);

  // the first proposal of a run: system and its own turn.
  ChatInputs first = in;
  first.history.clear();
  const std::vector<ChatMessage> alone = BuildChatMessages(prompts, first);
  REQUIRE(alone.size() == 2);
  CHECK(alone[1].content == BuildChatUserTurn(prompts, in.parent));
}

TEST_CASE("refining from a conversation edits the given parent and retries in it",
          "[llm][prompt]") {
  const PromptSet prompts = RepoPrompts();
  ScriptedLlmClient llm;
  llm.PushContent(
      "NAME: x\nDESCRIPTION: y\n<<<<<<< SEARCH\nsectors: 9\n=======\nsectors: 5\n"
      ">>>>>>> REPLACE\n");
  llm.PushContent(
      "NAME: five\nDESCRIPTION: five sectors\n<<<<<<< SEARCH\nsectors: 4\n=======\n"
      "sectors: 5\n>>>>>>> REPLACE\n");
  const std::vector<ChatMessage> conversation = BuildChatMessages(prompts, Inputs());
  const RefineOutcome out =
      RefineConversation(&llm, prompts, conversation, Inputs().parent.yaml, nullptr);
  REQUIRE(out.result);
  CHECK(out.result->new_yaml == "name: newest-name\nsectors: 5\n");
  CHECK(out.result->name == "five");
  REQUIRE(out.attempts.size() == 2);
  CHECK(out.attempts[0].messages.size() == conversation.size());
  REQUIRE(out.attempts[1].messages.size() == conversation.size() + 2);
  CHECK(out.attempts[1].messages[conversation.size()].role == "assistant");
  CHECK(out.attempts[1].messages.back().content.find("sectors: 9") != std::string::npos);
}

}  // namespace
}  // namespace lemca::llm
