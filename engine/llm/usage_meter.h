// Token and USD accounting across LLM calls, with a hard cap checked before each call.
// A MeteredLlmClient wraps any client (curl or scripted) so every call is counted.
#pragma once

#include <mutex>
#include <optional>

#include "engine/llm/llm_client.h"

namespace lemca::llm {

struct PriceTable {
  double prompt_usd_per_m = 0.0;      // USD per 1M prompt tokens
  double completion_usd_per_m = 0.0;  // USD per 1M completion tokens
};

struct UsageBudget {
  std::optional<long long> max_tokens;  // total tokens (prompt + completion)
  std::optional<double> max_usd;        // needs a price table
};

struct UsageTotals {
  long long calls = 0;
  long long prompt_tokens = 0;
  long long completion_tokens = 0;
  long long total_tokens = 0;
  double usd = 0.0;  // 0 without a price table
};

// Thread-safe: offspring proposed in parallel may share one meter.
class UsageMeter {
 public:
  // Throws lemca::Error for a USD cap without prices.
  explicit UsageMeter(std::optional<PriceTable> prices = std::nullopt, UsageBudget budget = {});
  // Prices and caps from LEMCA_LLM_PRICE_* / LEMCA_LLM_BUDGET_* (already in the config).
  static UsageMeter FromConfig(const LlmConfig& config);

  // Throws LlmBudgetExceeded when the totals already reach a cap: a call would start past it.
  void CheckBudget() const;
  // Adds one reply's usage (and its price).
  void Record(const ChatReply& reply);
  // Adds totals spent earlier (e.g. read back from a previous stage's record).
  void Add(const UsageTotals& earlier);

  UsageTotals totals() const;
  bool priced() const { return prices_.has_value(); }
  // USD of a call with these token counts (0 without prices).
  double CostUsd(long long prompt_tokens, long long completion_tokens) const;

 private:
  std::optional<PriceTable> prices_;
  UsageBudget budget_;
  mutable std::mutex mutex_;
  UsageTotals totals_;
};

// Checks the budget, forwards to `inner`, records the usage. Both pointers must outlive it.
class MeteredLlmClient : public LlmClient {
 public:
  MeteredLlmClient(LlmClient* inner, UsageMeter* meter) : inner_(inner), meter_(meter) {}
  ChatReply Chat(const ChatRequest& request) override;

 private:
  LlmClient* inner_;
  UsageMeter* meter_;
};

}  // namespace lemca::llm
