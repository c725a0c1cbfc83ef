#include "tests/support/scripted_client.h"

namespace lemca::llm {

void ScriptedLlmClient::PushContent(const std::string& content) {
  ChatReply reply;
  reply.content = content;
  reply.finish_reason = "stop";
  reply.completion_tokens = static_cast<int>(content.size() / 4);
  reply.total_tokens = reply.completion_tokens;
  reply.model = "scripted";
  PushReply(std::move(reply));
}

void ScriptedLlmClient::PushReply(ChatReply reply) {
  std::lock_guard<std::mutex> lock(mutex_);
  Entry e;
  e.reply = std::move(reply);
  script_.push_back(std::move(e));
}

void ScriptedLlmClient::PushError(const std::string& message, int status) {
  std::lock_guard<std::mutex> lock(mutex_);
  Entry e;
  e.is_error = true;
  e.error = message;
  e.status = status;
  script_.push_back(std::move(e));
}

ChatReply ScriptedLlmClient::Chat(const ChatRequest& request) {
  std::lock_guard<std::mutex> lock(mutex_);
  requests_.push_back(request);
  if (script_.empty()) {
    throw LlmError("scripted LLM has no reply left for call " + std::to_string(requests_.size()) +
                   " (" + std::to_string(requests_.size() - 1) + " answered)");
  }
  Entry e = std::move(script_.front());
  script_.pop_front();
  if (e.is_error) throw LlmError(e.error, e.status);
  // prompt tokens estimated from the request, as a server would count them.
  if (e.reply.prompt_tokens == 0) {
    size_t bytes = 0;
    for (const ChatMessage& m : request.messages) bytes += m.content.size();
    e.reply.prompt_tokens = static_cast<int>(bytes / 4);
    e.reply.total_tokens = e.reply.prompt_tokens + e.reply.completion_tokens;
  }
  e.reply.attempts = 1;
  e.reply.truncated = e.reply.finish_reason == "length";
  return e.reply;
}

std::vector<ChatRequest> ScriptedLlmClient::requests() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return requests_;
}

size_t ScriptedLlmClient::pending() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return script_.size();
}

}  // namespace lemca::llm
