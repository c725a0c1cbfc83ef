// The curl client against a scripted OpenAI-compatible server on 127.0.0.1: what it sends,
// how it retries, and how each failure reads.
#include "engine/llm/llm_client.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <nlohmann/json.hpp>

#include "engine/llm/chat_protocol.h"
#include "engine/llm/designer_prompts.h"
#include "engine/llm/reply.h"
#include "engine/llm/usage_meter.h"
#include "tests/support/local_chat_server.h"

namespace lemca::llm {
namespace {

const char* kKey = "sk-test-SECRET-0123456789abcdef";

const char* kParent = R"(task: point-to-disk
name: braking-two-mode
modes:
  approach:
    sensors:
      - {type: SectorRadar, sectors: 8, bands: [0.05, 0.2, 0.5]}
  inside:
    sensors: []
transitions:
  - {from: approach, to: inside, when: "r < 0.01"}
  - {from: inside, to: approach, when: "r >= 0.01"}
initial:
  - {mode: approach}
)";

const char* kGoodReply = R"(NAME: radar-16
DESCRIPTION: Finer sectors while approaching.

<<<<<<< SEARCH
      - {type: SectorRadar, sectors: 8, bands: [0.05, 0.2, 0.5]}
=======
      - {type: SectorRadar, sectors: 16, bands: [0.05, 0.2, 0.5]}
>>>>>>> REPLACE
)";

LlmConfig Config(const LocalChatServer& server) {
  LlmConfig c;
  c.base_url = server.base_url();
  c.model = "test-model";
  c.api_key = kKey;
  c.temperature = 1.0;
  c.timeout_s = 5.0;
  c.connect_timeout_s = 2.0;
  c.max_retries = 2;
  return c;
}

ChatRequest Hello() { return ChatRequest{{{"system", "be brief"}, {"user", "hello"}}, {}, {}}; }

// runs `f`, which must throw LlmError; returns it.
template <typename F>
LlmError Failure(F f) {
  try {
    f();
  } catch (const LlmError& e) {
    return e;
  }
  FAIL("no LlmError thrown");
  return LlmError("");
}

TEST_CASE("a good diff reply travels from server to applied design", "[llm][client]") {
  LocalChatServer server;
  server.Push(Completion(kGoodReply, "stop", 120, 60));
  std::vector<double> waits;
  CurlLlmClient client(Config(server), [&](double s) { waits.push_back(s); });

  const ChatReply reply = client.Chat(Hello());
  CHECK(reply.content == kGoodReply);
  CHECK(reply.finish_reason == "stop");
  CHECK_FALSE(reply.truncated);
  CHECK(reply.prompt_tokens == 120);
  CHECK(reply.completion_tokens == 60);
  CHECK(reply.total_tokens == 180);
  CHECK(reply.attempts == 1);
  CHECK(reply.model == "local-model");
  CHECK(reply.latency_s >= 0.0);
  CHECK(waits.empty());

  // the request the server saw.
  const std::vector<RecordedRequest> seen = server.requests();
  REQUIRE(seen.size() == 1);
  CHECK(seen[0].method == "POST");
  CHECK(seen[0].path == "/v1/chat/completions");
  CHECK(seen[0].headers.at("authorization") == std::string("Bearer ") + kKey);
  CHECK(seen[0].headers.at("content-type") == "application/json");
  const nlohmann::json body = nlohmann::json::parse(seen[0].body);
  CHECK(body["model"] == "test-model");
  CHECK(body["temperature"] == 1.0);
  CHECK_FALSE(body.contains("max_tokens"));
  REQUIRE(body["messages"].size() == 2);
  CHECK(body["messages"][0]["role"] == "system");
  CHECK(body["messages"][0]["content"] == "be brief");
  CHECK(body["messages"][1]["role"] == "user");
  CHECK(body["messages"][1]["content"] == "hello");

  const ProposalResult result = ApplyReply(kParent, reply.content);
  CHECK(result.name == "radar-16");
  CHECK(result.blocks_applied == 1);
  CHECK_THAT(result.new_yaml, Catch::Contains("sectors: 16"));
  CHECK(result.new_yaml.find("sectors: 8") == std::string::npos);
}

TEST_CASE("a diff that does not apply is retried once with the exact error", "[llm][client]") {
  LocalChatServer server;
  const std::string bad =
      "NAME: x\n<<<<<<< SEARCH\n  - {from: a, to: b}\n=======\n  - {}\n>>>>>>> REPLACE\n";
  server.Push(Completion(bad));
  server.Push(Completion(kGoodReply));
  CurlLlmClient client(Config(server), [](double) {});
  PromptSet prompts = LoadPromptDir(DefaultPromptDir());

  std::vector<ChatMessage> messages = {{"system", "design"}, {"user", "edit the design"}};
  ChatReply reply = client.Chat({messages, {}, {}});
  std::string error;
  try {
    ApplyReply(kParent, reply.content);
  } catch (const ReplyError& e) {
    error = e.what();
  }
  REQUIRE(error.find("block 1: SEARCH text not found") == 0);

  AppendRetry(prompts, reply.content, error, &messages);
  reply = client.Chat({messages, {}, {}});
  CHECK(ApplyReply(kParent, reply.content).blocks_applied == 1);

  // the second request carries the failed reply and the error verbatim.
  const nlohmann::json second = nlohmann::json::parse(server.requests().at(1).body);
  REQUIRE(second["messages"].size() == 4);
  CHECK(second["messages"][2]["role"] == "assistant");
  CHECK(second["messages"][2]["content"] == bad);
  CHECK(second["messages"][3]["role"] == "user");
  CHECK(second["messages"][3]["content"].get<std::string>().find(error) != std::string::npos);
}

TEST_CASE("429 with Retry-After waits as asked, then succeeds", "[llm][client]") {
  LocalChatServer server;
  server.Push(ErrorResponse(429, "rate_limit_exceeded", "slow down", {{"Retry-After", "2"}}));
  server.Push(ErrorResponse(429, "rate_limit_exceeded", "slow down", {{"retry-after-ms", "1500"}}));
  server.Push(Completion("ok"));
  std::vector<double> waits;
  CurlLlmClient client(Config(server), [&](double s) { waits.push_back(s); });
  const ChatReply reply = client.Chat(Hello());
  CHECK(reply.content == "ok");
  CHECK(reply.attempts == 3);
  REQUIRE(waits.size() == 2);
  CHECK(waits[0] == Approx(2.0));
  CHECK(waits[1] == Approx(1.5));
  CHECK(server.requests().size() == 3);
}

TEST_CASE("500 then success retries with capped jittered backoff", "[llm][client]") {
  LocalChatServer server;
  server.Push(ErrorResponse(500, "server_error", "boom"));
  server.Push(ErrorResponse(503, "unavailable", "busy"));
  server.Push(Completion("fine"));
  std::vector<double> waits;
  LlmConfig config = Config(server);
  config.backoff_base_s = 0.5;
  config.backoff_cap_s = 0.8;
  CurlLlmClient client(config, [&](double s) { waits.push_back(s); });
  CHECK(client.Chat(Hello()).content == "fine");
  REQUIRE(waits.size() == 2);
  CHECK(waits[0] <= 0.5);
  CHECK(waits[0] >= 0.375);  // 0.5 * (1 - 0.25)
  CHECK(waits[1] <= 0.8);    // min(1.0, cap 0.8)
  CHECK(waits[1] >= 0.6);
}

TEST_CASE("401 is not retried and the key is scrubbed from the error", "[llm][client]") {
  LocalChatServer server;
  server.Push(
      ErrorResponse(401, "invalid_api_key", std::string("Incorrect API key provided: ") + kKey));
  std::vector<double> waits;
  CurlLlmClient client(Config(server), [&](double s) { waits.push_back(s); });
  const LlmError e = Failure([&] { client.Chat(Hello()); });
  const std::string what = e.what();
  CHECK(e.status() == 401);
  CHECK(what.find("HTTP 401 (invalid_api_key)") != std::string::npos);
  CHECK_THAT(what, Catch::Contains("not retried"));
  CHECK_THAT(what, Catch::Contains("after 1 attempt"));
  CHECK(what.find(kKey) == std::string::npos);
  CHECK(e.body_excerpt().find(kKey) == std::string::npos);
  CHECK_THAT(what, Catch::Contains("[redacted]"));
  CHECK(waits.empty());
  CHECK(server.requests().size() == 1);
}

TEST_CASE("a key that straddles the excerpt's cut leaves no part of it", "[llm][client]") {
  // the key starts 20 characters before the 300-character cut of the error detail.
  LocalChatServer server;
  server.Push(ErrorResponse(401, "invalid_api_key", std::string(280, 'x') + " " + kKey));
  CurlLlmClient client(Config(server), [](double) {});
  const LlmError e = Failure([&] { client.Chat(Hello()); });
  const std::string head = std::string(kKey).substr(0, kMinSecretFragment);
  CHECK(std::string(e.what()).find(head) == std::string::npos);
  CHECK(e.body_excerpt().find(head) == std::string::npos);
  CHECK_THAT(std::string(e.what()), Catch::Contains("[redacted]"));
}

TEST_CASE("credentials in the base url never reach a message", "[llm][client]") {
  LocalChatServer server;
  LlmConfig config = Config(server);
  config.base_url = "http://lemca:hunter2@127.0.0.1:" + std::to_string(server.port()) + "/v1";
  config.max_retries = 0;
  server.Push(ErrorResponse(400, "bad_request", "no"));
  CurlLlmClient client(config, [](double) {});
  const LlmError e = Failure([&] { client.Chat(Hello()); });
  CHECK_THAT(std::string(e.what()), Catch::Contains("http://[redacted]@127.0.0.1:"));
  CHECK(std::string(e.what()).find("hunter2") == std::string::npos);
  CHECK(config.Describe().find("hunter2") == std::string::npos);
  // curl sent them as basic auth (the server saw the request).
  REQUIRE(server.requests().size() == 1);
  CHECK(server.requests()[0].headers.count("authorization") == 1);

  // unreachable: the message names the endpoint, redacted.
  server.Stop();
  CurlLlmClient closed(config, [](double) {});
  const LlmError down = Failure([&] { closed.Chat(Hello()); });
  CHECK_THAT(std::string(down.what()), Catch::StartsWith("LLM endpoint http://[redacted]@"));
  CHECK(std::string(down.what()).find("hunter2") == std::string::npos);
}

TEST_CASE("429 insufficient_quota is not retried", "[llm][client]") {
  LocalChatServer server;
  server.Push(ErrorResponse(429, "insufficient_quota", "You exceeded your current quota",
                            {{"Retry-After", "1"}}));
  std::vector<double> waits;
  CurlLlmClient client(Config(server), [&](double s) { waits.push_back(s); });
  const LlmError e = Failure([&] { client.Chat(Hello()); });
  CHECK(e.status() == 429);
  CHECK_THAT(std::string(e.what()), Catch::Contains("quota exhausted, not retried"));
  CHECK(waits.empty());
  CHECK(server.requests().size() == 1);
}

TEST_CASE("a Retry-After past the limit stops instead of waiting", "[llm][client]") {
  LocalChatServer server;
  server.Push(ErrorResponse(429, "rate_limit_exceeded", "later", {{"Retry-After", "3600"}}));
  std::vector<double> waits;
  CurlLlmClient client(Config(server), [&](double s) { waits.push_back(s); });
  const LlmError e = Failure([&] { client.Chat(Hello()); });
  CHECK_THAT(std::string(e.what()), Catch::Contains("LEMCA_LLM_MAX_RETRY_AFTER_S"));
  CHECK(waits.empty());
}

TEST_CASE("a server slower than the timeout fails after the retries", "[llm][client]") {
  LocalChatServer server;
  for (int i = 0; i < 2; ++i) {
    ScriptedResponse slow = Completion("late");
    slow.delay_s = 5.0;
    server.Push(slow);
  }
  LlmConfig config = Config(server);
  config.timeout_s = 0.4;
  config.max_retries = 1;
  std::vector<double> waits;
  CurlLlmClient client(config, [&](double s) { waits.push_back(s); });
  const auto start = std::chrono::steady_clock::now();
  const LlmError e = Failure([&] { client.Chat(Hello()); });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK_THAT(std::string(e.what()), Catch::Contains("timed out"));
  CHECK_THAT(std::string(e.what()), Catch::Contains("after 2 attempts"));
  CHECK(waits.size() == 1);
  CHECK(seconds < 3.0);
  server.Stop();
  CHECK(server.requests().size() == 2);
}

TEST_CASE("a request that times out is retried once, whatever max_retries says", "[llm][client]") {
  LocalChatServer server;
  for (int i = 0; i < 4; ++i) {
    ScriptedResponse slow = Completion("late");
    slow.delay_s = 5.0;
    server.Push(slow);
  }
  LlmConfig config = Config(server);
  config.timeout_s = 0.3;
  config.max_retries = 3;
  CurlLlmClient client(config, [](double) {});
  const LlmError e = Failure([&] { client.Chat(Hello()); });
  CHECK_THAT(std::string(e.what()),
             Catch::Contains("timed out") && Catch::Contains("after 2 attempts"));
  server.Stop();
  CHECK(server.requests().size() == 2);
}

TEST_CASE("truncated JSON is a clear error, not retried", "[llm][client]") {
  LocalChatServer server;
  ScriptedResponse cut;
  cut.body = CompletionBody("a long reply").substr(0, 60);
  server.Push(cut);
  CurlLlmClient client(Config(server), [](double) {});
  const LlmError e = Failure([&] { client.Chat(Hello()); });
  CHECK_THAT(std::string(e.what()), Catch::Contains("invalid or truncated JSON"));
  CHECK_THAT(std::string(e.what()), Catch::Contains(server.base_url()));
  CHECK(server.requests().size() == 1);
}

TEST_CASE("finish_reason length comes back flagged as truncated", "[llm][client]") {
  LocalChatServer server;
  server.Push(Completion("NAME: half\n<<<<<<< SEARCH\n  approach:", "length"));
  CurlLlmClient client(Config(server), [](double) {});
  const ChatReply reply = client.Chat(Hello());
  CHECK(reply.truncated);
  CHECK(reply.finish_reason == "length");
  CHECK_THROWS_WITH(ApplyReply(kParent, reply.content),
                    Catch::Contains("no ======= before the reply ends"));
}

TEST_CASE("a closed port reads as an unreachable endpoint after the retries", "[llm][client]") {
  std::string base;
  LlmConfig config;
  {
    LocalChatServer server;
    config = Config(server);
    base = server.base_url();
  }
  std::vector<double> waits;
  CurlLlmClient client(config, [&](double s) { waits.push_back(s); });
  const LlmError e = Failure([&] { client.Chat(Hello()); });
  CHECK(std::string(e.what()).find("LLM endpoint " + base + " is not reachable") == 0);
  CHECK_THAT(std::string(e.what()), Catch::Contains("after 3 attempts"));
  CHECK(waits.size() == 2);
  CHECK(e.status() == 0);
}

TEST_CASE("the key never reaches raw_json, and no key means no Authorization", "[llm][client]") {
  LocalChatServer server;
  server.Push(Completion(std::string("you sent ") + kKey));
  server.Push(Completion("no key"));
  CurlLlmClient client(Config(server), [](double) {});
  const ChatReply reply = client.Chat(Hello());
  CHECK(reply.raw_json.find(kKey) == std::string::npos);
  CHECK(reply.content.find(kKey) == std::string::npos);

  LlmConfig keyless = Config(server);
  keyless.api_key.clear();
  keyless.max_tokens = 77;
  keyless.temperature.reset();
  CurlLlmClient local(keyless, [](double) {});
  CHECK(local.Chat(Hello()).content == "no key");
  const RecordedRequest seen = server.requests().at(1);
  CHECK(seen.headers.count("authorization") == 0);
  const nlohmann::json body = nlohmann::json::parse(seen.body);
  CHECK(body["max_tokens"] == 77);
  CHECK_FALSE(body.contains("temperature"));
}

TEST_CASE("the usage meter counts real calls and stops at the cap", "[llm][client]") {
  LocalChatServer server;
  server.Push(Completion("one", "stop", 600, 300));
  server.Push(Completion("two", "stop", 600, 300));
  CurlLlmClient curl(Config(server), [](double) {});
  UsageMeter meter(PriceTable{2.0, 8.0}, UsageBudget{1500, std::nullopt});
  MeteredLlmClient client(&curl, &meter);
  client.Chat(Hello());
  CHECK(meter.totals().total_tokens == 900);
  CHECK(meter.totals().usd == Approx((600 * 2.0 + 300 * 8.0) / 1e6));
  client.Chat(Hello());  // starts under the cap (900 < 1500), ends past it
  CHECK(meter.totals().total_tokens == 1800);
  CHECK_THROWS_AS(client.Chat(Hello()), LlmBudgetExceeded);
  CHECK(server.requests().size() == 2);  // the refused call never left
}

}  // namespace
}  // namespace lemca::llm
