#include "engine/llm/llm_client.h"

#include <curl/curl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

#include "engine/core/rng.h"
#include "engine/core/text.h"
#include "engine/llm/chat_protocol.h"

namespace lemca::llm {
namespace {

constexpr size_t kMaxResponseBytes = 32u << 20;  // a chat reply is kilobytes; stop a runaway

// what one http exchange produced.
struct Exchange {
  CURLcode code = CURLE_OK;
  std::string curl_error;  // curl's error buffer
  long status = 0;
  std::string body;
  std::map<std::string, std::string> headers;  // lowercase names, last value wins
  double seconds = 0.0;                        // wall time of the exchange
};

size_t OnBody(char* data, size_t size, size_t count, void* user) {
  auto* body = static_cast<std::string*>(user);
  const size_t n = size * count;
  if (body->size() + n > kMaxResponseBytes) return 0;  // CURLE_WRITE_ERROR
  body->append(data, n);
  return n;
}

size_t OnHeader(char* data, size_t size, size_t count, void* user) {
  auto* headers = static_cast<std::map<std::string, std::string>*>(user);
  const size_t n = size * count;
  std::string line(data, n);
  // a new status line (redirect, 100-continue) starts a fresh header set.
  if (line.rfind("HTTP/", 0) == 0) {
    headers->clear();
    return n;
  }
  const size_t colon = line.find(':');
  if (colon == std::string::npos) return n;
  (*headers)[text::Lower(line.substr(0, colon))] = text::Trim(line.substr(colon + 1));
  return n;
}

// transport failures that a later attempt may not see.
bool IsRetryableTransport(CURLcode code) {
  switch (code) {
    case CURLE_COULDNT_CONNECT:
    case CURLE_COULDNT_RESOLVE_HOST:
    case CURLE_OPERATION_TIMEDOUT:
    case CURLE_SEND_ERROR:
    case CURLE_RECV_ERROR:
    case CURLE_GOT_NOTHING:
    case CURLE_PARTIAL_FILE:
    case CURLE_SSL_CONNECT_ERROR:
      return true;
    default:
      return false;
  }
}

std::string Attempts(int n) { return std::to_string(n) + (n == 1 ? " attempt" : " attempts"); }

// seconds as short text: "0.4", "120", "3600".
std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", s);
  return buf;
}

void RealSleep(double seconds) {
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
}

}  // namespace

// the reusable easy handle (keep-alive across calls).
struct CurlLlmClient::Handle {
  CURL* curl = nullptr;
  ~Handle() {
    if (curl != nullptr) curl_easy_cleanup(curl);
  }
};

CurlLlmClient::CurlLlmClient(LlmConfig config, SleepFn sleep)
    : config_(std::move(config)), sleep_(sleep ? std::move(sleep) : SleepFn(RealSleep)) {
  config_.Check();
  static std::once_flag global_init;
  std::call_once(global_init, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
  handle_ = std::make_unique<Handle>();
  handle_->curl = curl_easy_init();
  if (handle_->curl == nullptr) throw LlmError("libcurl could not create an easy handle");
}

CurlLlmClient::~CurlLlmClient() = default;

ChatReply CurlLlmClient::Chat(const ChatRequest& request) {
  const std::string url = config_.ChatUrl();
  const std::string& key = config_.api_key;
  const std::string body = BuildChatBody(config_, request);
  Rng jitter(config_.jitter_seed, calls_++);

  // headers live in a curl list; the key goes there, never on a command line.
  curl_slist* headers = nullptr;
  headers = curl_slist_append(headers, "Content-Type: application/json");
  headers = curl_slist_append(headers, "Accept: application/json");
  headers = curl_slist_append(headers, "Expect:");  // no 100-continue round trip
  if (!key.empty()) headers = curl_slist_append(headers, ("Authorization: Bearer " + key).c_str());
  std::unique_ptr<curl_slist, void (*)(curl_slist*)> header_guard(headers, curl_slist_free_all);

  const int max_attempts = config_.max_retries + 1;
  for (int attempt = 1;; ++attempt) {
    // one exchange on the reused handle.
    Exchange ex;
    char error_buffer[CURL_ERROR_SIZE] = {0};
    CURL* c = handle_->curl;
    curl_easy_reset(c);
    curl_easy_setopt(c, CURLOPT_URL, url.c_str());
    curl_easy_setopt(c, CURLOPT_POST, 1L);
    curl_easy_setopt(c, CURLOPT_POSTFIELDS, body.data());
    curl_easy_setopt(c, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(body.size()));
    curl_easy_setopt(c, CURLOPT_HTTPHEADER, headers);
    curl_easy_setopt(c, CURLOPT_WRITEFUNCTION, OnBody);
    curl_easy_setopt(c, CURLOPT_WRITEDATA, &ex.body);
    curl_easy_setopt(c, CURLOPT_HEADERFUNCTION, OnHeader);
    curl_easy_setopt(c, CURLOPT_HEADERDATA, &ex.headers);
    curl_easy_setopt(c, CURLOPT_ERRORBUFFER, error_buffer);
    curl_easy_setopt(c, CURLOPT_NOSIGNAL, 1L);
    curl_easy_setopt(c, CURLOPT_CONNECTTIMEOUT_MS,
                     static_cast<long>(std::ceil(config_.connect_timeout_s * 1000.0)));
    curl_easy_setopt(c, CURLOPT_TIMEOUT_MS,
                     static_cast<long>(std::ceil(config_.timeout_s * 1000.0)));
    if (config_.stall_timeout_s > 0.0) {
      curl_easy_setopt(c, CURLOPT_LOW_SPEED_LIMIT, 1L);
      curl_easy_setopt(c, CURLOPT_LOW_SPEED_TIME,
                       std::max(1L, static_cast<long>(std::ceil(config_.stall_timeout_s))));
    }
    curl_easy_setopt(c, CURLOPT_ACCEPT_ENCODING, "");  // whatever curl can decode
    curl_easy_setopt(c, CURLOPT_FOLLOWLOCATION, 0L);   // a redirect would drop the POST body
    const auto start = std::chrono::steady_clock::now();
    ex.code = curl_easy_perform(c);
    ex.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ex.curl_error = error_buffer[0] != '\0' ? error_buffer : curl_easy_strerror(ex.code);
    curl_easy_getinfo(c, CURLINFO_RESPONSE_CODE, &ex.status);
    // scrubbed before any of it is parsed or cut: a key that an excerpt would cut short is
    // still whole here.
    ex.body = Scrub(std::move(ex.body), key);
    const bool attempts_left = attempt < max_attempts;

    // transport failure: no http answer at all.
    if (ex.code != CURLE_OK) {
      // a request that used its whole timeout is retried once, not max_retries times: at the
      // defaults a dripping endpoint costs 2 x 600 s, not 40 minutes.
      const bool timeout_again = ex.code == CURLE_OPERATION_TIMEDOUT && attempt > 1;
      if (IsRetryableTransport(ex.code) && attempts_left && !timeout_again) {
        sleep_(BackoffDelay(attempt - 1, config_.backoff_base_s, config_.backoff_cap_s,
                            jitter.Uniform()));
        continue;
      }
      std::string message;
      if (ex.code == CURLE_COULDNT_CONNECT || ex.code == CURLE_COULDNT_RESOLVE_HOST) {
        message = "LLM endpoint " + config_.base_url + " is not reachable: " + ex.curl_error;
      } else if (ex.code == CURLE_OPERATION_TIMEDOUT) {
        message = "LLM request to " + url + " timed out (timeout " + Seconds(config_.timeout_s) +
                  " s, connect " + Seconds(config_.connect_timeout_s) + " s): " + ex.curl_error;
      } else if (ex.code == CURLE_WRITE_ERROR &&
                 ex.body.size() + CURL_MAX_WRITE_SIZE > kMaxResponseBytes) {
        message = "LLM request to " + url + " failed: the response exceeds " +
                  std::to_string(kMaxResponseBytes >> 20) + " MB";
      } else {
        message = "LLM request to " + url + " failed: " + ex.curl_error;
      }
      throw LlmError(Scrub(message + " (after " + Attempts(attempt) + ")", key));
    }

    // success: parse, or fail clearly on a malformed body.
    if (ex.status >= 200 && ex.status < 300) {
      ChatReply reply;
      try {
        reply = ParseChatBody(ex.body, url);
      } catch (const LlmError& e) {
        throw LlmError(Scrub(std::string(e.what()) + " (after " + Attempts(attempt) + ")", key),
                       static_cast<int>(ex.status), Scrub(Excerpt(ex.body), key));
      }
      reply.content = Scrub(std::move(reply.content), key);
      reply.raw_json = Scrub(std::move(reply.raw_json), key);
      reply.latency_s = ex.seconds;
      reply.attempts = attempt;
      if (auto it = ex.headers.find("x-request-id"); it != ex.headers.end()) {
        reply.request_id = it->second;
      }
      return reply;
    }

    // http error: retry when the status and the server allow it.
    const int status = static_cast<int>(ex.status);
    const ApiError api = ParseApiError(ex.body);
    std::string detail = api.message.empty() ? Excerpt(ex.body) : Excerpt(api.message);
    std::string label =
        !api.code.empty() ? api.code : (!api.status.empty() ? api.status : api.type);
    std::string cause = "HTTP " + std::to_string(status) +
                        (label.empty() ? "" : " (" + label + ")") +
                        (detail.empty() ? "" : ": " + detail);
    const bool retryable = IsRetryableStatus(status, ex.body, ex.headers);
    if (retryable && attempts_left) {
      const std::optional<double> asked = ServerRetryDelay(ex.headers, std::time(nullptr));
      if (asked && *asked > config_.max_retry_after_s) {
        throw LlmError(
            Scrub("LLM request to " + url + " failed: " + cause +
                      "; the server asks to retry after " + Seconds(*asked) +
                      " s, longer than the " + Seconds(config_.max_retry_after_s) +
                      " s limit (LEMCA_LLM_MAX_RETRY_AFTER_S) (after " + Attempts(attempt) + ")",
                  key),
            status, Scrub(Excerpt(ex.body), key));
      }
      const double delay = asked && *asked > 0.0
                               ? *asked
                               : BackoffDelay(attempt - 1, config_.backoff_base_s,
                                              config_.backoff_cap_s, jitter.Uniform());
      sleep_(delay);
      continue;
    }
    std::string why;
    if (IsQuotaError(status, ex.body)) {
      why = "; quota exhausted, not retried";
    } else if (!retryable) {
      why = "; not retried";
    }
    throw LlmError(Scrub("LLM request to " + url + " failed: " + cause + why + " (after " +
                             Attempts(attempt) + ")",
                         key),
                   status, Scrub(Excerpt(ex.body), key));
  }
}

}  // namespace lemca::llm
