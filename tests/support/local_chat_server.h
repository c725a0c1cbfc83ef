// A scripted OpenAI-compatible server on 127.0.0.1 (cpp-httplib): it answers
// POST /v1/chat/completions from a queue of canned responses and records every request.
// It stands in for the LLM endpoint, a boundary we do not own, so the real curl client,
// retries and reply handling run end to end in tests. Test support only: no production
// binary links it (or cpp-httplib).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace lemca::llm {

struct ScriptedResponse {
  int status = 200;
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  double delay_s = 0.0;  // second to wait before answering (cut short when the server stops)
};

// A chat.completion body carrying `content` (as an OpenAI server would send it).
std::string CompletionBody(const std::string& content, const std::string& finish_reason = "stop",
                           int prompt_tokens = 100, int completion_tokens = 50,
                           const std::string& model = "local-model");
// 200 with CompletionBody(...).
ScriptedResponse Completion(const std::string& content, const std::string& finish_reason = "stop",
                            int prompt_tokens = 100, int completion_tokens = 50);
// An OpenAI-shaped error {"error": {"message", "type", "code"}} with this status.
ScriptedResponse ErrorResponse(int status, const std::string& code, const std::string& message,
                               std::vector<std::pair<std::string, std::string>> headers = {});

struct RecordedRequest {
  std::string method;
  std::string path;
  std::map<std::string, std::string> headers;  // lowercase names
  std::string body;
};

class LocalChatServer {
 public:
  // Binds 127.0.0.1 on a free port and serves from a thread; throws lemca::Error on failure.
  LocalChatServer();
  ~LocalChatServer();  // Stop()
  LocalChatServer(const LocalChatServer&) = delete;
  LocalChatServer& operator=(const LocalChatServer&) = delete;

  int port() const;
  std::string base_url() const;  // http://127.0.0.1:<port>/v1

  // Queues the answer to the next chat request. With the queue empty, requests get 500.
  void Push(ScriptedResponse response);
  std::vector<RecordedRequest> requests() const;
  size_t pending() const;

  // Stops serving (waiting answers are released) and joins the thread; idempotent.
  void Stop();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace lemca::llm
