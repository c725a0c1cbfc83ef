#include "engine/llm/designer_prompts.h"

#include <cstdio>

#include "engine/core/text.h"
#include "engine/llm/feedback_table.h"

namespace lemca::llm {
namespace {

// the text a template sees for an optional part left empty.
std::string OrNone(const std::string& s, const char* none) {
  return text::Trim(s).empty() ? std::string(none) : text::TrimRight(s);
}

std::map<std::string, std::string> TaskVars(const TaskBrief& t) {
  return {
      {"task_name", t.task_name},
      {"task_card", text::TrimRight(t.task_card)},
      {"cost_structure", t.cost_structure},
      {"cost_model", text::TrimRight(t.cost_model)},
      {"target", t.target},
  };
}

std::map<std::string, std::string> DesignVars(const PromptDesign& d) {
  return {
      {"design_id", d.id},
      {"design_name", OrNone(d.name, "(unnamed)")},
      {"design_yaml", text::TrimRight(d.yaml)},
      {"design_metrics", OrNone(d.metrics, "(not evaluated)")},
      {"design_feedback", OrNone(d.feedback, kFeedbackNotRecorded)},
  };
}

}  // namespace

std::string TaskCardForRun(const std::string& card, const std::string& cost_structure) {
  static constexpr std::string_view kHeading = "## Cost model\n";
  const size_t start = card.rfind(kHeading, 0) == 0 ? 0 : card.find("\n" + std::string(kHeading));
  if (start == std::string::npos) return card;
  const size_t body = card.find('\n', start + (start == 0 ? 0 : 1)) + 1;
  const size_t next = card.find("\n## ", body);
  const std::string rest = next == std::string::npos ? "" : card.substr(next + 1);
  return card.substr(0, body) + "This run's cost structure is " + cost_structure +
         "; its cost model is given in full below, under \"Cost model (" + cost_structure +
         ")\".\n\n" + rest;
}

std::string FormatMetrics(const std::vector<std::pair<std::string, double>>& metrics) {
  std::string out;
  for (const auto& [name, value] : metrics) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.6g", value);
    out += "- " + name + ": " + buf + "\n";
  }
  return out;
}

std::vector<ChatMessage> BuildProposalMessages(const PromptSet& prompts, const ProposalInputs& in) {
  // system: task, cost, target and the objective of this proposal.
  std::map<std::string, std::string> vars = TaskVars(in.task);
  vars["objective"] = text::TrimRight(prompts.Render(in.explore ? "explore" : "improve", vars));
  const std::string system = prompts.Render("system", vars);

  // user: the inspirations, the design log and the parent to edit.
  std::string inspirations;
  for (size_t i = 0; i < in.inspirations.size(); ++i) {
    std::map<std::string, std::string> v = DesignVars(in.inspirations[i]);
    v["index"] = std::to_string(i + 1);
    inspirations += text::TrimRight(prompts.Render("inspiration", v)) + "\n\n";
  }
  std::map<std::string, std::string> user_vars = DesignVars(in.parent);
  user_vars["inspirations"] = OrNone(inspirations, "(no other designs yet)");
  user_vars["design_log"] = OrNone(in.design_log, "(empty: no generation has been summarised yet)");
  const std::string user = prompts.Render("user", user_vars);
  return {{"system", system}, {"user", user}};
}

std::string BuildChatUserTurn(const PromptSet& prompts, const PromptDesign& parent) {
  return prompts.Render("chat_user", DesignVars(parent));
}

std::vector<ChatMessage> BuildChatMessages(const PromptSet& prompts, const ChatInputs& in) {
  std::map<std::string, std::string> vars = TaskVars(in.task);
  vars["objective"] = text::TrimRight(prompts.Render(in.explore ? "explore" : "improve", vars));
  std::vector<ChatMessage> messages = {{"system", prompts.Render("system", vars)}};
  // a user turn, merged into the previous one when that is a user turn too.
  auto user = [&](const std::string& content) {
    if (messages.back().role == "user") {
      messages.back().content = text::TrimRight(messages.back().content) + "\n\n" + content;
    } else {
      messages.push_back({"user", content});
    }
  };
  for (const ChatTurn& turn : in.history) {
    user(turn.user);
    messages.push_back({"assistant", turn.reply});
    std::map<std::string, std::string> v = DesignVars(turn.design);
    v["status"] = OrNone(turn.status, "(unknown)");
    user(text::TrimRight(prompts.Render("chat_result", v)));
  }
  user(BuildChatUserTurn(prompts, in.parent));
  return messages;
}

void AppendRetry(const PromptSet& prompts, const std::string& failed_reply,
                 const std::string& error, std::vector<ChatMessage>* messages) {
  messages->push_back({"assistant", failed_reply});
  messages->push_back({"user", prompts.Render("validation", {{"error", text::TrimRight(error)}})});
}

std::vector<ChatMessage> BuildCompactMessages(const PromptSet& prompts, const CompactInputs& in) {
  const std::string system = prompts.Render("compact_system", TaskVars(in.task));
  // each new design as a heading, its metrics and its yaml; the words are the template's.
  std::string designs;
  for (const PromptDesign& d : in.new_designs) {
    designs += "### " + OrNone(d.name, "(unnamed)") + (d.id.empty() ? "" : " [" + d.id + "]") +
               "\n\n" + OrNone(d.metrics, "(not evaluated)") + "\n\n```yaml\n" +
               text::TrimRight(d.yaml) + "\n```\n\n";
  }
  const std::string user = prompts.Render(
      "compact_user", {{"generation", std::to_string(in.generation)},
                       {"design_log", OrNone(in.design_log, "(empty: this is the first summary)")},
                       {"new_designs", OrNone(designs, "(none)")}});
  return {{"system", system}, {"user", user}};
}

}  // namespace lemca::llm
