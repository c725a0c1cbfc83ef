// The designer's conversations, assembled from the prompt templates (prompts/README.md
// lists each template's variables). The designer stage fills the inputs from the task, the
// run config and the metrics read back from HDF5; these functions only put words around them.
//
//   messages = BuildProposalMessages(prompts, inputs);           // system + user
//   reply = client->Chat({messages});
//   try { result = ApplyReply(parent_yaml, reply.content); validate(result.new_yaml); }
//   catch (const Error& e) {
//     AppendRetry(prompts, reply.content, e.what(), &messages);  // assistant + validation
//     reply = client->Chat({messages});  ...
//   }
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engine/llm/llm_client.h"
#include "engine/llm/prompt_template.h"

namespace lemca::llm {

// A design shown to the LLM: its YAML and its measured metrics, as text.
struct PromptDesign {
  std::string id;       // artifact id, e.g. "gen_002/d01"
  std::string name;     // the design's name
  std::string yaml;     // the design file
  std::string metrics;  // FormatMetrics(...) or any text the stage prefers
  // FormatFeedback(...) (feedback_table.h); "" shows kFeedbackNotRecorded.
  std::string feedback;
};

// What the system prompt describes: the task, its cost model and the target.
struct TaskBrief {
  std::string task_name;       // registry key
  std::string task_card;       // tasks/<task>/task_card.md
  std::string cost_structure;  // e.g. "CostlyGPS"
  std::string cost_model;      // TaskInfo::CostModelText(cost_structure)
  std::string target;          // the performance target, e.g. "J >= 300 (steps inside the disk)"
};

// The task card as a run's prompts show it: its "## Cost model" section (which gives the
// text of every cost structure) cut down to a pointer at the run's own cost model, which the
// prompt gives in full under "Cost model (<cost_structure>)". A card without the section is
// returned as it is.
std::string TaskCardForRun(const std::string& card, const std::string& cost_structure);

struct ProposalInputs {
  TaskBrief task;
  bool explore = false;  // the "explore" objective instead of "improve"
  PromptDesign parent;
  std::vector<PromptDesign> inspirations;  // K of them (may be empty)
  std::string design_log;                  // "" before the first compaction
};

// One earlier proposal of a single-chat conversation (the paper's single-chat ablation).
struct ChatTurn {
  std::string user;     // its own user turn, as BuildChatUserTurn made it
  std::string reply;    // its accepted reply (or the last one when none was accepted)
  PromptDesign design;  // the design it made: id, name and metrics ("" when not evaluated)
  std::string status;   // e.g. "evaluated", "invalid: <reason>", "not evaluated yet"
};

struct ChatInputs {
  TaskBrief task;
  bool explore = false;
  std::vector<ChatTurn> history;  // oldest first
  PromptDesign parent;            // the design to edit now
};

struct CompactInputs {
  TaskBrief task;
  int generation = 0;                     // the generation whose designs are new
  std::string design_log;                 // the previous log ("" for the first)
  std::vector<PromptDesign> new_designs;  // the designs just evaluated
};

// "- key: value" lines, in the order given (values printed with 6 significant digits).
std::string FormatMetrics(const std::vector<std::pair<std::string, double>>& metrics);

// [system, user] for one proposal (system.md with improve.md or explore.md as its
// objective; user.md with inspiration.md per inspiration).
std::vector<ChatMessage> BuildProposalMessages(const PromptSet& prompts, const ProposalInputs& in);

// The user turn of a single-chat proposal: chat_user.md with the parent.
std::string BuildChatUserTurn(const PromptSet& prompts, const PromptDesign& parent);

// One growing conversation: system.md once; per earlier proposal its user turn and reply,
// then chat_result.md with what came of it; then this proposal's user turn. A result and
// the next user turn are sent as one user message, so roles alternate (some chat templates
// of local servers reject two user messages in a row).
std::vector<ChatMessage> BuildChatMessages(const PromptSet& prompts, const ChatInputs& in);

// Appends the failed reply (as the assistant) and validation.md with the exact error.
void AppendRetry(const PromptSet& prompts, const std::string& failed_reply,
                 const std::string& error, std::vector<ChatMessage>* messages);

// [system, user] for the design-log compaction (compact_system.md, compact_user.md).
std::vector<ChatMessage> BuildCompactMessages(const PromptSet& prompts, const CompactInputs& in);

}  // namespace lemca::llm
