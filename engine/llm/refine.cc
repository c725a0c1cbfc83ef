#include "engine/llm/refine.h"

namespace lemca {

RefineOutcome RefineDesign(LlmClient* llm, const PromptSet& prompts, const ProposalInputs& inputs,
                           const DesignValidator& validate, int max_retries) {
  return RefineConversation(llm, prompts, BuildProposalMessages(prompts, inputs),
                            inputs.parent.yaml, validate, max_retries);
}

RefineOutcome RefineConversation(LlmClient* llm, const PromptSet& prompts,
                                 std::vector<ChatMessage> messages, const std::string& parent_yaml,
                                 const DesignValidator& validate, int max_retries) {
  RefineOutcome out;
  for (int attempt = 0; attempt <= max_retries; ++attempt) {
    RefineAttempt a;
    a.messages = messages;
    try {
      a.reply = llm->Chat(ChatRequest{messages, std::nullopt, std::nullopt});
    } catch (const LlmBudgetExceeded& e) {
      out.llm_error = e.what();
      out.budget_exceeded = true;
      return out;
    } catch (const LlmError& e) {
      out.llm_error = e.what();
      return out;
    }

    // apply, then validate; either failure becomes the next prompt's error text.
    try {
      if (a.reply.truncated) {
        throw ReplyError(
            "the reply was cut off at the output token limit (finish_reason: length); answer "
            "with fewer and smaller SEARCH/REPLACE blocks");
      }
      ProposalResult result = ApplyReply(parent_yaml, a.reply.content);
      if (validate) validate(result.new_yaml);
      out.attempts.push_back(std::move(a));
      out.result = std::move(result);
      return out;
    } catch (const Error& e) {
      a.error = e.what();
    }
    AppendRetry(prompts, a.reply.content, a.error, &messages);
    out.attempts.push_back(std::move(a));
  }
  return out;
}

}  // namespace lemca
