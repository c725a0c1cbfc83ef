// Where the designer's LLM lives and how to talk to it, read from LEMCA_LLM_* variables.
// The api key is held here only; Describe() and every message print "set"/"none" instead, and
// credentials in the base url (http://user:pw@host/v1) show as "[redacted]".
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace lemca::llm {

struct LlmConfig {
  // endpoint
  std::string base_url;  // e.g. https://api.openai.com/v1, http://localhost:11434/v1
  std::string model;     // sent as "model"
  std::string api_key;   // optional for local servers; sent as Bearer only when set

  // sampling (omitted from the request when unset)
  std::optional<double> temperature;
  std::optional<int> max_tokens;
  std::string max_tokens_field = "max_tokens";  // or "max_completion_tokens" (o-series, gpt-5)
  std::string reasoning_effort;                 // sent when non-empty ("low", "medium", "high")

  // time limits and retries
  double timeout_s = 600.0;          // second, whole request (thinking models are slow)
  double connect_timeout_s = 10.0;   // second
  double stall_timeout_s = 0.0;      // second below 1 byte/s before giving up; 0 = off
  int max_retries = 3;               // retries after the first attempt
  double backoff_base_s = 0.5;       // second, first retry delay before jitter
  double backoff_cap_s = 20.0;       // second, largest computed delay
  double max_retry_after_s = 120.0;  // second; a longer server Retry-After is not waited for
  uint64_t jitter_seed = 1;          // lemca::Rng seed of the backoff jitter

  // accounting (usage_meter.h)
  std::optional<double> price_prompt_per_m;      // USD per 1M prompt tokens
  std::optional<double> price_completion_per_m;  // USD per 1M completion tokens
  std::optional<long long> budget_tokens;        // hard cap on total tokens
  std::optional<double> budget_usd;              // hard cap on USD (needs both prices)

  // Reads LEMCA_LLM_BASE_URL, _MODEL, _API_KEY, _TEMPERATURE, _MAX_TOKENS, _MAX_TOKENS_FIELD,
  // _REASONING_EFFORT, _TIMEOUT_S, _CONNECT_TIMEOUT_S, _STALL_TIMEOUT_S, _MAX_RETRIES,
  // _BACKOFF_BASE_S, _BACKOFF_CAP_S, _MAX_RETRY_AFTER_S, _PRICE_PROMPT, _PRICE_COMPLETION,
  // _BUDGET_TOKENS, _BUDGET_USD. Returns nullopt when LEMCA_LLM_BASE_URL is unset or empty;
  // throws lemca::Error naming the variable for a missing model or a malformed value.
  static std::optional<LlmConfig> FromEnv();
  // The same, reading variables through `get` (nullptr = unset); for tests.
  static std::optional<LlmConfig> FromVariables(
      const std::function<const char*(const char* name)>& get);

  // Throws lemca::Error when a field is out of its domain (url scheme, timeouts, retries).
  void Check() const;

  // {base}/chat/completions, without a doubled path when the base already ends in it.
  std::string ChatUrl() const;

  // One line for logs: url (credentials redacted), model, limits, "key: set|none". Never the
  // key itself.
  std::string Describe() const;
};

}  // namespace lemca::llm
