#include "engine/llm/llm_config.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "engine/core/check.h"
#include "engine/core/text.h"
#include "engine/llm/chat_protocol.h"

namespace lemca::llm {
namespace {

// values pasted into shells often carry blanks at either end.
using text::Trim;

double ParseReal(const char* name, const std::string& text) {
  const std::string t = Trim(text);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE || !std::isfinite(v)) {
    throw Error(std::string(name) + ": '" + text + "' is not a finite number");
  }
  return v;
}

long long ParseInteger(const char* name, const std::string& text) {
  const std::string t = Trim(text);
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE) {
    throw Error(std::string(name) + ": '" + text + "' is not an integer");
  }
  return v;
}

}  // namespace

std::optional<LlmConfig> LlmConfig::FromEnv() {
  return FromVariables([](const char* name) { return std::getenv(name); });
}

std::optional<LlmConfig> LlmConfig::FromVariables(
    const std::function<const char*(const char* name)>& get) {
  // a variable counts as set when present and not blank.
  auto value = [&](const char* name) -> std::optional<std::string> {
    const char* v = get(name);
    if (v == nullptr || Trim(v).empty()) return std::nullopt;
    return std::string(v);
  };
  auto real = [&](const char* name, auto* field) {
    if (auto v = value(name)) *field = ParseReal(name, *v);
  };
  auto integer = [&](const char* name, int* field) {
    if (auto v = value(name)) {
      const long long n = ParseInteger(name, *v);
      if (n < -1'000'000 || n > 1'000'000)
        throw Error(std::string(name) + ": " + *v + " is out of range");
      *field = static_cast<int>(n);
    }
  };

  auto base = value("LEMCA_LLM_BASE_URL");
  if (!base) return std::nullopt;
  LlmConfig c;
  c.base_url = Trim(*base);
  auto model = value("LEMCA_LLM_MODEL");
  if (!model) {
    throw Error("LEMCA_LLM_BASE_URL is set (" + RedactUrlCredentials(c.base_url) +
                ") but LEMCA_LLM_MODEL is not: name the model to ask, e.g. "
                "LEMCA_LLM_MODEL=gpt-4o-mini");
  }
  c.model = Trim(*model);
  if (auto key = value("LEMCA_LLM_API_KEY")) c.api_key = Trim(*key);

  // sampling
  if (auto v = value("LEMCA_LLM_TEMPERATURE"))
    c.temperature = ParseReal("LEMCA_LLM_TEMPERATURE", *v);
  if (auto v = value("LEMCA_LLM_MAX_TOKENS")) {
    const long long n = ParseInteger("LEMCA_LLM_MAX_TOKENS", *v);
    if (n <= 0 || n > 10'000'000)
      throw Error("LEMCA_LLM_MAX_TOKENS: " + *v + " is not in [1, 1e7]");
    c.max_tokens = static_cast<int>(n);
  }
  if (auto v = value("LEMCA_LLM_MAX_TOKENS_FIELD")) c.max_tokens_field = Trim(*v);
  if (auto v = value("LEMCA_LLM_REASONING_EFFORT")) c.reasoning_effort = Trim(*v);

  // limits and retries
  real("LEMCA_LLM_TIMEOUT_S", &c.timeout_s);
  real("LEMCA_LLM_CONNECT_TIMEOUT_S", &c.connect_timeout_s);
  real("LEMCA_LLM_STALL_TIMEOUT_S", &c.stall_timeout_s);
  integer("LEMCA_LLM_MAX_RETRIES", &c.max_retries);
  real("LEMCA_LLM_BACKOFF_BASE_S", &c.backoff_base_s);
  real("LEMCA_LLM_BACKOFF_CAP_S", &c.backoff_cap_s);
  real("LEMCA_LLM_MAX_RETRY_AFTER_S", &c.max_retry_after_s);

  // accounting
  if (auto v = value("LEMCA_LLM_PRICE_PROMPT"))
    c.price_prompt_per_m = ParseReal("LEMCA_LLM_PRICE_PROMPT", *v);
  if (auto v = value("LEMCA_LLM_PRICE_COMPLETION")) {
    c.price_completion_per_m = ParseReal("LEMCA_LLM_PRICE_COMPLETION", *v);
  }
  if (auto v = value("LEMCA_LLM_BUDGET_TOKENS"))
    c.budget_tokens = ParseInteger("LEMCA_LLM_BUDGET_TOKENS", *v);
  if (auto v = value("LEMCA_LLM_BUDGET_USD")) c.budget_usd = ParseReal("LEMCA_LLM_BUDGET_USD", *v);

  c.Check();
  return c;
}

void LlmConfig::Check() const {
  if (!base_url.starts_with("http://") && !base_url.starts_with("https://")) {
    throw Error("LEMCA_LLM_BASE_URL: '" + RedactUrlCredentials(base_url) +
                "' must start with http:// or https://");
  }
  if (model.empty()) throw Error("LEMCA_LLM_MODEL: the model name is empty");
  if (temperature && (*temperature < 0.0 || *temperature > 2.0)) {
    throw Error("LEMCA_LLM_TEMPERATURE: " + std::to_string(*temperature) + " is not in [0, 2]");
  }
  if (max_tokens_field != "max_tokens" && max_tokens_field != "max_completion_tokens") {
    throw Error("LEMCA_LLM_MAX_TOKENS_FIELD: '" + max_tokens_field +
                "' must be max_tokens or max_completion_tokens");
  }
  auto positive = [](const char* name, double v) {
    if (!(v > 0.0)) throw Error(std::string(name) + ": " + std::to_string(v) + " must be > 0");
  };
  auto non_negative = [](const char* name, double v) {
    if (!(v >= 0.0)) throw Error(std::string(name) + ": " + std::to_string(v) + " must be >= 0");
  };
  positive("LEMCA_LLM_TIMEOUT_S", timeout_s);
  positive("LEMCA_LLM_CONNECT_TIMEOUT_S", connect_timeout_s);
  non_negative("LEMCA_LLM_STALL_TIMEOUT_S", stall_timeout_s);
  if (max_retries < 0 || max_retries > 20) {
    throw Error("LEMCA_LLM_MAX_RETRIES: " + std::to_string(max_retries) + " is not in [0, 20]");
  }
  non_negative("LEMCA_LLM_BACKOFF_BASE_S", backoff_base_s);
  non_negative("LEMCA_LLM_BACKOFF_CAP_S", backoff_cap_s);
  non_negative("LEMCA_LLM_MAX_RETRY_AFTER_S", max_retry_after_s);
  if (price_prompt_per_m) non_negative("LEMCA_LLM_PRICE_PROMPT", *price_prompt_per_m);
  if (price_completion_per_m) non_negative("LEMCA_LLM_PRICE_COMPLETION", *price_completion_per_m);
  if (budget_tokens && *budget_tokens <= 0) {
    throw Error("LEMCA_LLM_BUDGET_TOKENS: " + std::to_string(*budget_tokens) + " must be > 0");
  }
  if (budget_usd) {
    positive("LEMCA_LLM_BUDGET_USD", *budget_usd);
    if (!price_prompt_per_m || !price_completion_per_m) {
      throw Error(
          "LEMCA_LLM_BUDGET_USD is set but the price table is not: set LEMCA_LLM_PRICE_PROMPT "
          "and LEMCA_LLM_PRICE_COMPLETION (USD per 1M tokens)");
    }
  }
}

std::string LlmConfig::ChatUrl() const {
  std::string base = base_url;
  while (!base.empty() && base.back() == '/') base.pop_back();
  if (base.ends_with("/chat/completions")) return base;
  return base + "/chat/completions";
}

std::string LlmConfig::Describe() const {
  std::ostringstream out;
  out << "llm " << RedactUrlCredentials(ChatUrl()) << " model=" << model
      << " key=" << (api_key.empty() ? "none" : "set") << " timeout=" << timeout_s
      << "s connect=" << connect_timeout_s << "s retries=" << max_retries;
  if (temperature) out << " temperature=" << *temperature;
  if (max_tokens) out << " " << max_tokens_field << "=" << *max_tokens;
  if (!reasoning_effort.empty()) out << " reasoning_effort=" << reasoning_effort;
  if (budget_tokens) out << " budget_tokens=" << *budget_tokens;
  if (budget_usd) out << " budget_usd=" << *budget_usd;
  return out.str();
}

}  // namespace lemca::llm
