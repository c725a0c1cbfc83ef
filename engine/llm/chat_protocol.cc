#include "engine/llm/chat_protocol.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <vector>

#include "engine/core/text.h"

namespace lemca::llm {
namespace {

using Json = nlohmann::json;

using text::Lower;
using text::Trim;

// a json value as text: strings verbatim, numbers and others dumped, null as "".
std::string AsText(const Json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "";
  return v.dump();
}

// a finite number parsed from the whole of `text`, or nullopt.
std::optional<double> WholeNumber(const std::string& text) {
  const std::string t = Trim(text);
  if (t.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// a token count of the reply's usage, trusted only inside [0, kMaxReportedTokens]: a
// negative, fractional or absurd count (or one that is not a number) is clamped to that
// range, rounded, and explained in `warnings`, so no saved file ever holds it.
int UsageField(const Json& usage, const char* name, std::vector<std::string>* warnings) {
  auto it = usage.find(name);
  if (it == usage.end() || it->is_null()) return 0;
  const std::string field = std::string("usage.") + name;
  if (!it->is_number()) {
    warnings->push_back(field + " is not a number (" + Excerpt(it->dump(), 40) + "); counted 0");
    return 0;
  }
  const double v = it->get<double>();
  const double cap = static_cast<double>(kMaxReportedTokens);
  double kept = std::isnan(v) ? 0.0 : std::clamp(std::round(v), 0.0, cap);
  if (kept != v) {
    warnings->push_back(field + " = " + it->dump() + " is outside [0, " +
                        std::to_string(kMaxReportedTokens) + "] or not whole; counted " +
                        std::to_string(static_cast<long long>(kept)));
  }
  return static_cast<int>(kept);
}

// the assistant text of a choice: a string, or the text parts of a content array.
std::optional<std::string> MessageText(const Json& message) {
  auto it = message.find("content");
  if (it == message.end() || it->is_null()) return std::nullopt;
  if (it->is_string()) return it->get<std::string>();
  if (it->is_array()) {
    std::string text;
    for (const Json& part : *it) {
      if (part.is_object() && part.contains("text") && part["text"].is_string()) {
        text += part["text"].get<std::string>();
      }
    }
    return text;
  }
  return std::nullopt;
}

}  // namespace

std::string BuildChatBody(const LlmConfig& config, const ChatRequest& request) {
  Json body;
  body["model"] = config.model;
  Json messages = Json::array();
  for (const ChatMessage& m : request.messages) {
    messages.push_back({{"role", m.role}, {"content", m.content}});
  }
  body["messages"] = std::move(messages);
  const std::optional<double> temperature =
      request.temperature ? request.temperature : config.temperature;
  if (temperature) body["temperature"] = *temperature;
  const std::optional<int> max_tokens = request.max_tokens ? request.max_tokens : config.max_tokens;
  if (max_tokens) body[config.max_tokens_field] = *max_tokens;
  if (!config.reasoning_effort.empty()) body["reasoning_effort"] = config.reasoning_effort;
  // invalid utf-8 in a prompt is replaced, not thrown: the prompt text is ours to send.
  return body.dump(-1, ' ', false, Json::error_handler_t::replace);
}

ChatReply ParseChatBody(const std::string& body, const std::string& url) {
  Json j;
  try {
    j = Json::parse(body);
  } catch (const Json::parse_error& e) {
    throw LlmError("LLM endpoint " + url + " returned invalid or truncated JSON (" +
                   std::to_string(body.size()) + " bytes; " + e.what() +
                   "); body starts: " + Excerpt(body, 200));
  }
  if (!j.is_object()) {
    throw LlmError("LLM endpoint " + url +
                   " returned JSON that is not an object: " + Excerpt(body, 200));
  }
  if (j.contains("error") && !j["error"].is_null()) {
    const ApiError e = ParseApiError(body);
    throw LlmError("LLM endpoint " + url + " answered with an error: " +
                   (e.message.empty() ? Excerpt(body, 200) : e.message));
  }
  auto choices = j.find("choices");
  if (choices == j.end() || !choices->is_array() || choices->empty() ||
      !(*choices)[0].is_object()) {
    throw LlmError("LLM endpoint " + url + " returned no choices: " + Excerpt(body, 200));
  }
  const Json& choice = (*choices)[0];
  ChatReply reply;
  if (choice.contains("finish_reason")) reply.finish_reason = AsText(choice["finish_reason"]);
  reply.truncated = reply.finish_reason == "length";
  std::optional<std::string> text;
  if (choice.contains("message") && choice["message"].is_object()) {
    text = MessageText(choice["message"]);
  }
  if (!text) {
    throw LlmError(
        "LLM endpoint " + url + " returned a choice without message content (" +
        "finish_reason: " + (reply.finish_reason.empty() ? "none" : reply.finish_reason) + ")");
  }
  reply.content = std::move(*text);
  if (j.contains("model")) reply.model = AsText(j["model"]);
  if (j.contains("usage") && j["usage"].is_object()) {
    const Json& usage = j["usage"];
    reply.prompt_tokens = UsageField(usage, "prompt_tokens", &reply.warnings);
    reply.completion_tokens = UsageField(usage, "completion_tokens", &reply.warnings);
    reply.total_tokens = UsageField(usage, "total_tokens", &reply.warnings);
    // the total is at least its parts, whatever the server said.
    reply.total_tokens =
        std::max(reply.total_tokens, reply.prompt_tokens + reply.completion_tokens);
  }
  reply.raw_json = body;
  return reply;
}

ApiError ParseApiError(const std::string& body) {
  ApiError out;
  Json j = Json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return out;
  if (j.is_array() && !j.empty()) j = j[0];
  if (!j.is_object()) return out;
  const Json* e = &j;
  if (j.contains("error")) {
    if (j["error"].is_object()) {
      e = &j["error"];
    } else {
      out.message = AsText(j["error"]);
      return out;
    }
  }
  if (e->contains("message")) out.message = AsText((*e)["message"]);
  if (e->contains("type")) out.type = AsText((*e)["type"]);
  if (e->contains("code")) out.code = AsText((*e)["code"]);
  if (e->contains("status")) out.status = AsText((*e)["status"]);
  return out;
}

bool IsQuotaError(int status, const std::string& body) {
  if (status != 429) return false;
  const ApiError e = ParseApiError(body);
  if (e.code == "insufficient_quota" || e.type == "insufficient_quota") return true;
  return body.find("insufficient_quota") != std::string::npos;
}

bool IsRetryableStatus(int status, const std::string& body,
                       const std::map<std::string, std::string>& headers) {
  if (auto it = headers.find("x-should-retry"); it != headers.end()) {
    const std::string v = Lower(Trim(it->second));
    if (v == "true") return true;
    if (v == "false") return false;
  }
  if (status == 429) return !IsQuotaError(status, body);
  return status == 408 || status == 409 || status >= 500;
}

std::optional<double> ServerRetryDelay(const std::map<std::string, std::string>& headers,
                                       std::time_t now) {
  if (auto it = headers.find("retry-after-ms"); it != headers.end()) {
    if (auto ms = WholeNumber(it->second); ms && *ms >= 0.0) return *ms / 1000.0;
  }
  auto it = headers.find("retry-after");
  if (it == headers.end()) return std::nullopt;
  if (auto s = WholeNumber(it->second)) {
    if (*s >= 0.0) return *s;
    return std::nullopt;
  }
  // http date, always in gmt.
  std::tm tm{};
  const std::string text = Trim(it->second);
  const char* end = strptime(text.c_str(), "%a, %d %b %Y %H:%M:%S GMT", &tm);
  if (end == nullptr || *end != '\0') return std::nullopt;
  const std::time_t when = timegm(&tm);
  return std::max(0.0, std::difftime(when, now));
}

double BackoffDelay(int retry, double base_s, double cap_s, double jitter) {
  const double raw = base_s * std::pow(2.0, std::min(retry, 30));
  return std::min(raw, cap_s) * (1.0 - 0.25 * jitter);
}

std::string RedactUrlCredentials(std::string text) {
  static const std::string kMask = "[redacted]";
  // a url's authority runs from "://" to the first '/', '?', '#', blank or quote.
  for (size_t scheme = text.find("://"); scheme != std::string::npos;
       scheme = text.find("://", scheme + 3)) {
    const size_t start = scheme + 3;
    const size_t end = text.find_first_of("/?#\"' \t\r\n<>", start);
    const size_t at = text.rfind('@', end == std::string::npos ? std::string::npos : end - 1);
    if (at == std::string::npos || at < start || (end != std::string::npos && at >= end)) continue;
    text.replace(start, at - start, kMask);
  }
  return text;
}

std::string Scrub(std::string text, const std::string& secret) {
  text = RedactUrlCredentials(std::move(text));
  if (secret.empty()) return text;
  static const std::string kMask = "[redacted]";
  // the key, or its first kMinSecretFragment characters and as many more as follow: a key
  // cut short (an excerpt's limit, a server that echoes part of it) is masked too.
  const size_t head = std::min(secret.size(), kMinSecretFragment);
  const std::string_view start(secret.data(), head);
  std::string out;
  out.reserve(text.size());
  size_t pos = 0;
  for (size_t at = text.find(start); at != std::string::npos; at = text.find(start, pos)) {
    size_t n = head;
    while (n < secret.size() && at + n < text.size() && text[at + n] == secret[n]) ++n;
    out.append(text, pos, at - pos);
    out += kMask;
    pos = at + n;
  }
  out.append(text, pos, std::string::npos);
  return out;
}

std::string Excerpt(const std::string& body, size_t max_chars) {
  std::string out(text::Utf8Prefix(body, max_chars));
  const bool cut = body.size() > max_chars;
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  }
  return cut ? out + "..." : out;
}

}  // namespace lemca::llm
