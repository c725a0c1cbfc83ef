// The OpenAI chat-completions wire format and the retry rules, as pure functions: the curl
// client is a loop around these, and tests check them without a network.
#pragma once

#include <ctime>
#include <map>
#include <optional>
#include <string>

#include "engine/llm/llm_client.h"

namespace lemca::llm {

// The JSON body {model, messages, temperature?, <max_tokens_field>?, reasoning_effort?}.
// Request values override the config's.
std::string BuildChatBody(const LlmConfig& config, const ChatRequest& request);

// Parses a 2xx body into a reply (content, finish_reason, usage, model). Throws LlmError
// naming `url` for invalid or truncated JSON, an error object, no choices, or null content.
// A usage count outside [0, kMaxReportedTokens] (or not a number) is clamped into it, with a
// line in reply.warnings: the endpoint's numbers never reach a saved file unchecked.
ChatReply ParseChatBody(const std::string& body, const std::string& url);

// The error an endpoint described, from {"error": {...}} or Gemini's [{"error": {...}}];
// empty fields when the body is not such JSON. `code` is text even when sent as a number.
struct ApiError {
  std::string message;
  std::string type;
  std::string code;
  std::string status;  // Gemini's "RESOURCE_EXHAUSTED" etc.
};
ApiError ParseApiError(const std::string& body);

// 429 that means "out of credit", not "slow down": never worth retrying.
bool IsQuotaError(int status, const std::string& body);

// Whether an HTTP status is worth another attempt: 408, 409, 429 (not quota), >= 500.
// An x-should-retry header ("true"/"false") overrides the status rule.
bool IsRetryableStatus(int status, const std::string& body,
                       const std::map<std::string, std::string>& headers);

// The wait the server asked for, in seconds: retry-after-ms first, then retry-after as
// seconds or an HTTP date (RFC 7231, e.g. "Wed, 21 Oct 2015 07:28:00 GMT") relative to
// `now`. nullopt when absent or unparsable. Header names are lowercase.
std::optional<double> ServerRetryDelay(const std::map<std::string, std::string>& headers,
                                       std::time_t now);

// Computed backoff before retry number `retry` (0-based): min(base * 2^retry, cap) scaled by
// (1 - 0.25 * jitter) with jitter in [0, 1).
double BackoffDelay(int retry, double base_s, double cap_s, double jitter);

// A secret's prefix at least this long is masked like the whole secret.
inline constexpr size_t kMinSecretFragment = 8;

// `text` with the user:password of every url in it ("http://u:p@host/v1") replaced by
// "[redacted]" ("http://[redacted]@host/v1").
std::string RedactUrlCredentials(std::string text);

// `text` with url credentials redacted, and every occurrence of `secret`, or of a prefix of
// it at least kMinSecretFragment characters long (a key cut short), replaced by "[redacted]".
// Scrub before cutting: a key that straddles a cut is masked only while whole.
std::string Scrub(std::string text, const std::string& secret);

// The first `max_chars` of `body` on one line (control characters shown as spaces), with
// "..." when cut; for error messages.
std::string Excerpt(const std::string& body, size_t max_chars = 300);

}  // namespace lemca::llm
