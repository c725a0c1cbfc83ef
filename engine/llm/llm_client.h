// The chat interface the designer talks to (SPEC §4 "LLM client"), and its libcurl
// implementation for OpenAI-compatible servers: POST {base}/chat/completions.
//
// The designer stage holds an LlmClient*; tests hand it a scripted fake
// (tests/support/scripted_client.h), production a CurlLlmClient built from
// LlmConfig::FromEnv.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/check.h"
#include "engine/llm/llm_config.h"

namespace lemca::llm {

// One message of a conversation.
struct ChatMessage {
  std::string role;  // "system" | "user" | "assistant"
  std::string content;
};

struct ChatRequest {
  std::vector<ChatMessage> messages;
  std::optional<double> temperature;  // overrides the config's when set
  std::optional<int> max_tokens;      // overrides the config's when set
};

struct ChatReply {
  std::string content;        // the assistant message text
  std::string finish_reason;  // "stop", "length", ... ("" when the server gave none)
  bool truncated = false;     // finish_reason == "length": the caller decides what to do
  int prompt_tokens = 0;
  int completion_tokens = 0;
  int total_tokens = 0;
  double latency_s = 0.0;  // second, the successful attempt alone
  int attempts = 0;        // HTTP attempts made, retries included
  std::string model;       // the model the server says answered
  std::string request_id;  // the x-request-id header, when sent
  std::string raw_json;    // the response body, with the api key scrubbed
  // what the reply said that could not be trusted (e.g. a negative token count, clamped).
  std::vector<std::string> warnings;
};

// The most tokens one call may report in a usage field; larger counts are clamped to it.
inline constexpr int kMaxReportedTokens = 100'000'000;

// An error talking to the LLM endpoint. The message is complete (url, status, cause, attempt
// count) and never contains the api key.
class LlmError : public Error {
 public:
  explicit LlmError(const std::string& message, int status = 0, std::string body_excerpt = "")
      : Error(message), status_(status), body_excerpt_(std::move(body_excerpt)) {}
  int status() const { return status_; }  // HTTP status; 0 for transport and parse errors
  const std::string& body_excerpt() const { return body_excerpt_; }

 private:
  int status_;
  std::string body_excerpt_;
};

// Thrown before a call when the usage meter's token or USD cap is already reached.
class LlmBudgetExceeded : public LlmError {
 public:
  using LlmError::LlmError;
};

class LlmClient {
 public:
  virtual ~LlmClient() = default;
  // Sends one conversation and returns the reply; throws LlmError on failure.
  virtual ChatReply Chat(const ChatRequest& request) = 0;
};

// libcurl client for OpenAI-compatible servers (OpenAI, Gemini's compat endpoint, Ollama,
// llama-server, vLLM). Retries 408/409/429/5xx and transport errors with capped exponential
// backoff and jitter, honouring retry-after-ms / Retry-After; never retries 400/401/403/404
// or a 429 whose body says insufficient_quota. One easy handle, reused (keep-alive): a
// client is not safe to share between threads; make one per thread.
class CurlLlmClient : public LlmClient {
 public:
  // `sleep(seconds)` waits between attempts; tests inject one that records instead.
  using SleepFn = std::function<void(double seconds)>;

  explicit CurlLlmClient(LlmConfig config, SleepFn sleep = {});
  ~CurlLlmClient() override;
  CurlLlmClient(const CurlLlmClient&) = delete;
  CurlLlmClient& operator=(const CurlLlmClient&) = delete;

  ChatReply Chat(const ChatRequest& request) override;
  const LlmConfig& config() const { return config_; }

 private:
  struct Handle;
  LlmConfig config_;
  SleepFn sleep_;
  std::unique_ptr<Handle> handle_;
  uint64_t calls_ = 0;  // jitter stream index
};

}  // namespace lemca::llm
