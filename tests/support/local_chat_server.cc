#include "tests/support/local_chat_server.h"

#include <httplib.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "engine/core/check.h"
#include "engine/core/text.h"

namespace lemca::llm {

using Json = nlohmann::json;

std::string CompletionBody(const std::string& content, const std::string& finish_reason,
                           int prompt_tokens, int completion_tokens, const std::string& model) {
  Json body = {
      {"id", "chatcmpl-local"},
      {"object", "chat.completion"},
      {"created", 0},
      {"model", model},
      {"choices",
       {{{"index", 0},
         {"message", {{"role", "assistant"}, {"content", content}}},
         {"finish_reason", finish_reason}}}},
      {"usage",
       {{"prompt_tokens", prompt_tokens},
        {"completion_tokens", completion_tokens},
        {"total_tokens", prompt_tokens + completion_tokens}}},
  };
  return body.dump();
}

ScriptedResponse Completion(const std::string& content, const std::string& finish_reason,
                            int prompt_tokens, int completion_tokens) {
  ScriptedResponse r;
  r.body = CompletionBody(content, finish_reason, prompt_tokens, completion_tokens);
  return r;
}

ScriptedResponse ErrorResponse(int status, const std::string& code, const std::string& message,
                               std::vector<std::pair<std::string, std::string>> headers) {
  ScriptedResponse r;
  r.status = status;
  r.body = Json{{"error", {{"message", message}, {"type", code}, {"code", code}}}}.dump();
  r.headers = std::move(headers);
  return r;
}

struct LocalChatServer::State {
  httplib::Server server;
  std::thread thread;
  int port = 0;
  mutable std::mutex mutex;
  std::condition_variable stopping_cv;
  bool stopping = false;
  std::deque<ScriptedResponse> script;
  std::vector<RecordedRequest> requests;
};

LocalChatServer::LocalChatServer() : state_(std::make_unique<State>()) {
  State* s = state_.get();

  // every chat request is recorded, then answered from the script.
  s->server.Post("/v1/chat/completions", [s](const httplib::Request& req, httplib::Response& res) {
    RecordedRequest rec;
    rec.method = req.method;
    rec.path = req.path;
    rec.body = req.body;
    for (const auto& [name, value] : req.headers) rec.headers[text::Lower(name)] = value;
    ScriptedResponse answer;
    {
      std::unique_lock<std::mutex> lock(s->mutex);
      s->requests.push_back(std::move(rec));
      if (s->script.empty()) {
        answer = ErrorResponse(500, "script_empty", "local chat server: no scripted response left");
      } else {
        answer = std::move(s->script.front());
        s->script.pop_front();
      }
      // a delayed answer waits, but never past Stop().
      if (answer.delay_s > 0.0) {
        s->stopping_cv.wait_for(lock, std::chrono::duration<double>(answer.delay_s),
                                [s] { return s->stopping; });
      }
    }
    res.status = answer.status;
    for (const auto& [name, value] : answer.headers) res.set_header(name, value);
    res.set_content(answer.body, "application/json");
  });

  s->port = s->server.bind_to_any_port("127.0.0.1");
  if (s->port <= 0) throw Error("local chat server: cannot bind 127.0.0.1");
  s->thread = std::thread([s] { s->server.listen_after_bind(); });
  // wait (bounded) until the accept loop runs.
  for (int i = 0; i < 2000 && !s->server.is_running(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

LocalChatServer::~LocalChatServer() { Stop(); }

int LocalChatServer::port() const { return state_->port; }

std::string LocalChatServer::base_url() const {
  return "http://127.0.0.1:" + std::to_string(state_->port) + "/v1";
}

void LocalChatServer::Push(ScriptedResponse response) {
  std::lock_guard<std::mutex> lock(state_->mutex);
  state_->script.push_back(std::move(response));
}

std::vector<RecordedRequest> LocalChatServer::requests() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->requests;
}

size_t LocalChatServer::pending() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->script.size();
}

void LocalChatServer::Stop() {
  {
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->stopping = true;
  }
  state_->stopping_cv.notify_all();
  state_->server.stop();
  if (state_->thread.joinable()) state_->thread.join();
}

}  // namespace lemca::llm
