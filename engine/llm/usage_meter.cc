#include "engine/llm/usage_meter.h"

#include <sstream>

namespace lemca::llm {

UsageMeter::UsageMeter(std::optional<PriceTable> prices, UsageBudget budget)
    : prices_(prices), budget_(budget) {
  if (budget_.max_usd && !prices_) {
    throw Error("a USD budget needs a price table (USD per 1M prompt and completion tokens)");
  }
}

UsageMeter UsageMeter::FromConfig(const LlmConfig& config) {
  std::optional<PriceTable> prices;
  if (config.price_prompt_per_m || config.price_completion_per_m) {
    prices = PriceTable{config.price_prompt_per_m.value_or(0.0),
                        config.price_completion_per_m.value_or(0.0)};
  }
  return UsageMeter(prices, UsageBudget{config.budget_tokens, config.budget_usd});
}

void UsageMeter::CheckBudget() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (budget_.max_tokens && totals_.total_tokens >= *budget_.max_tokens) {
    throw LlmBudgetExceeded("LLM token budget exhausted: " + std::to_string(totals_.total_tokens) +
                            " tokens used in " + std::to_string(totals_.calls) + " calls, cap " +
                            std::to_string(*budget_.max_tokens) +
                            " (LEMCA_LLM_BUDGET_TOKENS); no further call is made");
  }
  if (budget_.max_usd && totals_.usd >= *budget_.max_usd) {
    std::ostringstream out;
    out << "LLM cost budget exhausted: " << totals_.usd << " USD spent in " << totals_.calls
        << " calls, cap " << *budget_.max_usd
        << " USD (LEMCA_LLM_BUDGET_USD); no further call is made";
    throw LlmBudgetExceeded(out.str());
  }
}

double UsageMeter::CostUsd(long long prompt_tokens, long long completion_tokens) const {
  if (!prices_) return 0.0;
  return (static_cast<double>(prompt_tokens) * prices_->prompt_usd_per_m +
          static_cast<double>(completion_tokens) * prices_->completion_usd_per_m) /
         1e6;
}

void UsageMeter::Record(const ChatReply& reply) {
  const double usd = CostUsd(reply.prompt_tokens, reply.completion_tokens);
  std::lock_guard<std::mutex> lock(mutex_);
  totals_.calls += 1;
  totals_.prompt_tokens += reply.prompt_tokens;
  totals_.completion_tokens += reply.completion_tokens;
  totals_.total_tokens += reply.total_tokens;
  totals_.usd += usd;
}

void UsageMeter::Add(const UsageTotals& earlier) {
  std::lock_guard<std::mutex> lock(mutex_);
  totals_.calls += earlier.calls;
  totals_.prompt_tokens += earlier.prompt_tokens;
  totals_.completion_tokens += earlier.completion_tokens;
  totals_.total_tokens += earlier.total_tokens;
  totals_.usd += earlier.usd;
}

UsageTotals UsageMeter::totals() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return totals_;
}

ChatReply MeteredLlmClient::Chat(const ChatRequest& request) {
  meter_->CheckBudget();
  ChatReply reply = inner_->Chat(request);
  meter_->Record(reply);
  return reply;
}

}  // namespace lemca::llm
