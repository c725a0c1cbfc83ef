// An in-process LlmClient that answers from a script: for tests of the designer stage, with
// no server at all. It fakes the LLM, a boundary we do not own; everything downstream of
// Chat() is the real code. Test support only: no production binary links it.
#pragma once

#include <deque>
#include <mutex>
#include <string>
#include <vector>

#include "engine/llm/llm_client.h"

namespace lemca::llm {

class ScriptedLlmClient : public LlmClient {
 public:
  // Queues a reply with this content (finish_reason "stop", tokens estimated as bytes / 4).
  void PushContent(const std::string& content);
  // Queues a full reply.
  void PushReply(ChatReply reply);
  // Queues an LlmError thrown by the next call.
  void PushError(const std::string& message, int status = 0);

  // Pops the next scripted entry; records the request. Throws LlmError when the script is
  // empty, naming how many calls were answered.
  ChatReply Chat(const ChatRequest& request) override;

  std::vector<ChatRequest> requests() const;  // every request seen, in order
  size_t pending() const;                     // entries not yet served

 private:
  struct Entry {
    ChatReply reply;
    bool is_error = false;
    std::string error;
    int status = 0;
  };
  mutable std::mutex mutex_;
  std::deque<Entry> script_;
  std::vector<ChatRequest> requests_;
};

}  // namespace lemca::llm
