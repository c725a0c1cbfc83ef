// The paper's RefineDesign (Algorithm 3) as one call: prompt, chat, apply the reply to the
// parent, let the caller validate, and on failure send the exact error back and try again.
// The caller keeps every attempt (prompt, reply, error) for the proposal/ artifacts.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/llm/designer_prompts.h"
#include "engine/llm/reply.h"

namespace lemca::llm {

// The first kMaxReplyBytes of an oversized reply (cut at a utf-8 boundary) and a line that
// says so: what is stored of a reply over the limit, wherever it came from.
std::string TruncatedReply(const std::string& content);

// One LLM call of a refinement.
struct RefineAttempt {
  std::vector<ChatMessage> messages;  // the conversation sent
  ChatReply reply;                    // what came back
  std::string error;                  // why it was not accepted ("" for the accepted one)
};

struct RefineOutcome {
  std::optional<ProposalResult> result;  // set when an attempt applied and validated
  std::vector<RefineAttempt> attempts;   // in order; the last holds the accepted reply
  std::string llm_error;                 // the endpoint failed (after the client's retries)
  bool budget_exceeded = false;          // llm_error came from the usage meter's cap
};

// Checks a candidate design text; throws lemca::Error (e.g. "design.yaml:7:5: ...") when it
// is not valid. The message is sent to the LLM verbatim.
using DesignValidator = std::function<void(const std::string& yaml)>;

// Edits inputs.parent.yaml. Runs up to 1 + max_retries chats (the paper: max_retries = 1).
// A reply cut off at the token limit, a reply that does not apply, and a design the
// validator rejects are failed attempts, each answered with validation.md and its error.
// An LlmError (endpoint down, budget reached) ends the refinement without a result; it is
// reported in llm_error, with the attempts made so far, and never thrown.
RefineOutcome RefineDesign(LlmClient* llm, const PromptSet& prompts, const ProposalInputs& inputs,
                           const DesignValidator& validate, int max_retries = 1);

// The same loop from a conversation the caller built (e.g. BuildChatMessages), whose
// replies edit `parent_yaml`.
RefineOutcome RefineConversation(LlmClient* llm, const PromptSet& prompts,
                                 std::vector<ChatMessage> messages, const std::string& parent_yaml,
                                 const DesignValidator& validate, int max_retries = 1);

}  // namespace lemca::llm
