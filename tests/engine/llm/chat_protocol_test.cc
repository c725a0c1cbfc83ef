// The wire format, retry rules, configuration and accounting, without a network.
#include "engine/llm/chat_protocol.h"

#include <catch2/catch.hpp>
#include <map>
#include <nlohmann/json.hpp>

#include "engine/llm/usage_meter.h"
#include "tests/support/scripted_client.h"

namespace lemca::llm {
namespace {

using Headers = std::map<std::string, std::string>;

// a variable source for LlmConfig::FromVariables.
auto Vars(std::map<std::string, std::string> vars) {
  return [vars = std::move(vars)](const char* name) -> const char* {
    auto it = vars.find(name);
    return it == vars.end() ? nullptr : it->second.c_str();
  };
}

TEST_CASE("config from the environment", "[llm][config]") {
  CHECK_FALSE(LlmConfig::FromVariables(Vars({})).has_value());
  CHECK_FALSE(LlmConfig::FromVariables(Vars({{"LEMCA_LLM_MODEL", "m"}})).has_value());

  const auto c =
      LlmConfig::FromVariables(Vars({{"LEMCA_LLM_BASE_URL", "http://localhost:11434/v1/"},
                                     {"LEMCA_LLM_MODEL", "qwen3"},
                                     {"LEMCA_LLM_TEMPERATURE", "0.7"},
                                     {"LEMCA_LLM_MAX_TOKENS", "4096"},
                                     {"LEMCA_LLM_TIMEOUT_S", "30"},
                                     {"LEMCA_LLM_MAX_RETRIES", "5"}}));
  REQUIRE(c.has_value());
  CHECK(c->ChatUrl() == "http://localhost:11434/v1/chat/completions");
  CHECK(c->api_key.empty());
  CHECK(*c->temperature == 0.7);
  CHECK(*c->max_tokens == 4096);
  CHECK(c->timeout_s == 30.0);
  CHECK(c->max_retries == 5);
  CHECK(c->Describe().find("key=none") != std::string::npos);

  // a base that already ends in the chat path is not doubled.
  LlmConfig g = *c;
  g.base_url = "https://generativelanguage.googleapis.com/v1beta/openai/chat/completions";
  CHECK(g.ChatUrl() == g.base_url);

  // the key shows as "set", never as itself.
  g.api_key = "sk-hidden-value";
  CHECK(g.Describe().find("key=set") != std::string::npos);
  CHECK(g.Describe().find("sk-hidden-value") == std::string::npos);

  // so do credentials in the base url, also in an error.
  g.base_url = "http://lemca:hunter2@localhost:8080/v1";
  CHECK_THAT(g.Describe(), Catch::StartsWith("llm http://[redacted]@localhost:8080/v1/chat"));
  CHECK(g.Describe().find("hunter2") == std::string::npos);
  CHECK_THROWS_WITH(LlmConfig::FromVariables(Vars({{"LEMCA_LLM_BASE_URL", g.base_url}})),
                    !Catch::Contains("hunter2") && Catch::Contains("[redacted]@localhost"));
}

TEST_CASE("config errors name the variable", "[llm][config]") {
  CHECK_THROWS_WITH(LlmConfig::FromVariables(Vars({{"LEMCA_LLM_BASE_URL", "http://h/v1"}})),
                    Catch::StartsWith("LEMCA_LLM_BASE_URL is set (http://h/v1) but "
                                      "LEMCA_LLM_MODEL is not"));
  CHECK_THROWS_WITH(LlmConfig::FromVariables(Vars({{"LEMCA_LLM_BASE_URL", "http://h/v1"},
                                                   {"LEMCA_LLM_MODEL", "m"},
                                                   {"LEMCA_LLM_TIMEOUT_S", "soon"}})),
                    "LEMCA_LLM_TIMEOUT_S: 'soon' is not a finite number");
  CHECK_THROWS_WITH(
      LlmConfig::FromVariables(Vars({{"LEMCA_LLM_BASE_URL", "ftp://h"}, {"LEMCA_LLM_MODEL", "m"}})),
      Catch::StartsWith("LEMCA_LLM_BASE_URL: 'ftp://h' must start with http://"));
  CHECK_THROWS_WITH(LlmConfig::FromVariables(Vars({{"LEMCA_LLM_BASE_URL", "http://h"},
                                                   {"LEMCA_LLM_MODEL", "m"},
                                                   {"LEMCA_LLM_BUDGET_USD", "5"}})),
                    Catch::StartsWith("LEMCA_LLM_BUDGET_USD is set but the price table is not"));
}

TEST_CASE("request body follows the config", "[llm][wire]") {
  LlmConfig c;
  c.base_url = "http://h/v1";
  c.model = "o3";
  c.max_tokens = 1000;
  c.max_tokens_field = "max_completion_tokens";
  c.reasoning_effort = "high";
  ChatRequest r{{{"user", "hi"}}, 0.2, std::nullopt};
  const nlohmann::json body = nlohmann::json::parse(BuildChatBody(c, r));
  CHECK(body["model"] == "o3");
  CHECK(body["temperature"] == 0.2);
  CHECK(body["max_completion_tokens"] == 1000);
  CHECK_FALSE(body.contains("max_tokens"));
  CHECK(body["reasoning_effort"] == "high");
  CHECK(body["messages"][0]["content"] == "hi");
}

TEST_CASE("response parsing", "[llm][wire]") {
  const ChatReply r = ParseChatBody(
      R"({"model":"m1","choices":[{"message":{"role":"assistant","content":"x"},)"
      R"("finish_reason":"length"}],"usage":{"prompt_tokens":3,"completion_tokens":4}})",
      "U");
  CHECK(r.content == "x");
  CHECK(r.truncated);
  CHECK(r.total_tokens == 7);
  CHECK(r.model == "m1");
  CHECK_THROWS_WITH(ParseChatBody(R"({"choices":[]})", "U"),
                    Catch::StartsWith("LLM endpoint U returned no choices"));
  CHECK_THROWS_WITH(
      ParseChatBody(
          R"({"choices":[{"message":{"content":null},"finish_reason":"content_filter"}]})", "U"),
      "LLM endpoint U returned a choice without message content (finish_reason: content_filter)");
  CHECK_THROWS_WITH(ParseChatBody("<html>bad gateway</html>", "U"),
                    Catch::Contains("invalid or truncated JSON"));
}

TEST_CASE("usage counts an endpoint sends are clamped to a sane range with a warning",
          "[llm][wire]") {
  const auto parse = [](const std::string& usage) {
    return ParseChatBody(R"({"choices":[{"message":{"content":"x"}}],"usage":)" + usage + "}", "U");
  };
  const ChatReply fine = parse(R"({"prompt_tokens":3,"completion_tokens":4,"total_tokens":7})");
  CHECK(fine.warnings.empty());
  CHECK(fine.total_tokens == 7);

  const ChatReply negative = parse(R"({"prompt_tokens":-5,"completion_tokens":4})");
  CHECK(negative.prompt_tokens == 0);
  CHECK(negative.total_tokens == 4);
  REQUIRE(negative.warnings.size() == 1);
  CHECK_THAT(negative.warnings[0], Catch::Contains("usage.prompt_tokens = -5"));

  const ChatReply huge = parse(R"({"prompt_tokens":1e308,"completion_tokens":"many"})");
  CHECK(huge.prompt_tokens == kMaxReportedTokens);
  CHECK(huge.completion_tokens == 0);
  CHECK(huge.total_tokens == kMaxReportedTokens);
  CHECK(huge.warnings.size() == 2);

  // a total below its parts is raised to them.
  CHECK(parse(R"({"prompt_tokens":10,"completion_tokens":5,"total_tokens":-1})").total_tokens ==
        15);
}

TEST_CASE("error bodies as objects and as Gemini's arrays", "[llm][wire]") {
  const ApiError a =
      ParseApiError(R"({"error":{"message":"m","type":"t","code":"insufficient_quota"}})");
  CHECK(a.message == "m");
  CHECK(a.code == "insufficient_quota");
  const ApiError g = ParseApiError(
      R"([{"error":{"code":429,"message":"Resource has been exhausted","status":"RESOURCE_EXHAUSTED"}}])");
  CHECK(g.code == "429");
  CHECK(g.status == "RESOURCE_EXHAUSTED");
  CHECK(ParseApiError("not json").message.empty());
  CHECK(IsQuotaError(429, R"({"error":{"code":"insufficient_quota"}})"));
  CHECK_FALSE(IsQuotaError(429, R"([{"error":{"code":429,"status":"RESOURCE_EXHAUSTED"}}])"));
}

TEST_CASE("which statuses are retried", "[llm][retry]") {
  for (int s : {408, 409, 429, 500, 502, 503, 504}) CHECK(IsRetryableStatus(s, "", {}));
  for (int s : {400, 401, 403, 404, 422}) CHECK_FALSE(IsRetryableStatus(s, "", {}));
  CHECK_FALSE(IsRetryableStatus(429, R"({"error":{"type":"insufficient_quota"}})", {}));
  CHECK(IsRetryableStatus(400, "", {{"x-should-retry", "true"}}));
  CHECK_FALSE(IsRetryableStatus(503, "", {{"x-should-retry", "false"}}));
}

TEST_CASE("retry delays: server hints and backoff", "[llm][retry]") {
  const std::time_t now = 1445412480;  // Wed, 21 Oct 2015 07:28:00 GMT
  CHECK(*ServerRetryDelay({{"retry-after", "7"}}, now) == 7.0);
  CHECK(*ServerRetryDelay({{"retry-after-ms", "250"}, {"retry-after", "9"}}, now) == 0.25);
  CHECK(*ServerRetryDelay({{"retry-after", "Wed, 21 Oct 2015 07:28:30 GMT"}}, now) == 30.0);
  CHECK(*ServerRetryDelay({{"retry-after", "Wed, 21 Oct 2015 07:00:00 GMT"}}, now) == 0.0);
  CHECK_FALSE(ServerRetryDelay({{"retry-after", "tomorrow"}}, now).has_value());
  CHECK_FALSE(ServerRetryDelay({}, now).has_value());

  CHECK(BackoffDelay(0, 0.5, 20.0, 0.0) == 0.5);
  CHECK(BackoffDelay(3, 0.5, 20.0, 0.0) == 4.0);
  CHECK(BackoffDelay(10, 0.5, 20.0, 0.0) == 20.0);
  CHECK(BackoffDelay(1, 0.5, 20.0, 0.999) == Approx(1.0 * (1 - 0.25 * 0.999)));
}

TEST_CASE("scrubbing and excerpts", "[llm][wire]") {
  CHECK(Scrub("key=abc and abc again", "abc") == "key=[redacted] and [redacted] again");
  CHECK(Scrub("nothing", "") == "nothing");
  // a key cut short keeps none of its characters once 8 or more of them are left.
  const std::string key = "sk-live-0123456789abcdefghij";
  CHECK(Scrub("cut: " + key.substr(0, 15) + "...", key) == "cut: [redacted]...");
  CHECK(Scrub("sk-live- and sk-live-0", key) == "[redacted] and [redacted]");
  CHECK(Scrub("sk-live and " + key + key, key) == "sk-live and [redacted][redacted]");
  CHECK(Scrub("ab abc", "abc") == "ab [redacted]");  // a short key: only whole
  // credentials in a url are redacted whatever the key.
  CHECK(Scrub("to http://me:pw@host:8/v1/chat and https://h/x@y", "") ==
        "to http://[redacted]@host:8/v1/chat and https://h/x@y");
  CHECK(Scrub("'https://u@h' then http://a:b@c", "") ==
        "'https://[redacted]@h' then http://[redacted]@c");
  CHECK(Excerpt("a\nb", 10) == "a b");
  CHECK(Excerpt(std::string(400, 'x'), 300) == std::string(300, 'x') + "...");
  CHECK(Excerpt("ab\xC3\xA9", 3) == "ab...");  // never half a utf-8 sequence
}

TEST_CASE("usage meter prices, caps and restores", "[llm][usage]") {
  UsageMeter meter(PriceTable{1.0, 4.0}, UsageBudget{std::nullopt, 0.01});
  ChatReply r;
  r.prompt_tokens = 2000;
  r.completion_tokens = 1000;
  r.total_tokens = 3000;
  meter.CheckBudget();
  meter.Record(r);
  CHECK(meter.totals().usd == Approx(0.006));
  meter.CheckBudget();
  meter.Record(r);
  CHECK_THROWS_WITH(meter.CheckBudget(), Catch::StartsWith("LLM cost budget exhausted: 0.012 USD"));

  UsageMeter tokens(std::nullopt, UsageBudget{5000, std::nullopt});
  tokens.Add(UsageTotals{3, 3000, 2000, 5000, 0.0});
  CHECK_THROWS_AS(tokens.CheckBudget(), LlmBudgetExceeded);
  CHECK_THROWS_AS(UsageMeter(std::nullopt, UsageBudget{std::nullopt, 1.0}), Error);
}

TEST_CASE("scripted client serves its script and records requests", "[llm][scripted]") {
  ScriptedLlmClient client;
  client.PushContent("first");
  client.PushError("endpoint down", 503);
  CHECK(client.Chat({{{"user", "a"}}, {}, {}}).content == "first");
  CHECK_THROWS_WITH(client.Chat({{{"user", "b"}}, {}, {}}), "endpoint down");
  CHECK_THROWS_WITH(client.Chat({{{"user", "c"}}, {}, {}}),
                    "scripted LLM has no reply left for call 3 (2 answered)");
  REQUIRE(client.requests().size() == 3);
  CHECK(client.requests()[1].messages[0].content == "b");
}

}  // namespace
}  // namespace lemca::llm
