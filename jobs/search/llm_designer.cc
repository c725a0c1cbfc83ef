#include "jobs/search/llm_designer.h"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <utility>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/design/design_yaml.h"
#include "engine/design/validate.h"
#include "engine/llm/chat_protocol.h"
#include "engine/llm/designer_prompts.h"
#include "engine/llm/feedback_table.h"
#include "engine/llm/refine.h"
#include "engine/llm/reply.h"
#include "jobs/scheduler/job.h"
#include "jobs/search/llm_usage.h"
#include "jobs/search/results.h"
#include "tasks/task_registry.h"

namespace lemca::jobs {
namespace {

using json = nlohmann::json;

const TaskInfo& Lookup(std::string_view name) { return GetTaskInfo(name); }

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

// the metrics the stage read back from metrics.h5, as the prompts show them.
std::string MetricsText(const io::MetricsSummary& m, bool feasible) {
  std::vector<std::pair<std::string, double>> rows = {
      {"J mean", m.J_mean},
      {"J std", m.J_std},
      {"R per step", m.R_per_step_mean},
      {"R per step std", m.R_per_step_std},
      {"R per episode", m.R_per_episode_mean},
      {"episodes", static_cast<double>(m.episodes)}};
  if (m.J_oracle_ratio) rows.push_back({"J / J_oracle", *m.J_oracle_ratio});
  for (const auto& [name, value] : m.task_metrics) rows.push_back({name, value});
  for (size_t i = 0; i < m.mode_names.size() && i < m.mode_occupancy.size(); ++i) {
    rows.push_back({"occupancy of mode " + m.mode_names[i], m.mode_occupancy[i]});
  }
  std::string text = llm::FormatMetrics(rows);
  text += std::string("- feasible (J meets the target): ") + (feasible ? "yes" : "no") + "\n";
  return text;
}

llm::PromptDesign PromptOf(const DesignerInput& in) {
  return {in.id, in.design.name, in.yaml, MetricsText(in.metrics, in.feasible),
          llm::FormatFeedback(in.metrics.feedback)};
}

llm::TaskBrief BriefOf(const TaskInfo& task, const RunConfig& config) {
  llm::TaskBrief b;
  b.task_name = config.task;
  // the card without the other cost structures' text (the prompt gives the run's own).
  b.task_card =
      llm::TaskCardForRun(ReadFile(std::filesystem::path(TaskDir(config.task)) / "task_card.md"),
                          config.cost_structure);
  b.cost_structure = config.cost_structure;
  b.cost_model = task.CostModelText(config.cost_structure);
  b.target = TargetText(config);
  return b;
}

std::string Readable(const std::vector<llm::ChatMessage>& messages) {
  std::string md;
  for (const llm::ChatMessage& m : messages) md += "## " + m.role + "\n\n" + m.content + "\n\n";
  return md;
}

// a client that reports each call while it is in flight: "llm call 1: 35 s (timeout 600 s)"
// every few seconds, so a slow or dripping endpoint is never a silent stall.
class HeartbeatClient : public llm::LlmClient {
 public:
  HeartbeatClient(llm::LlmClient* inner, std::function<void(const std::string&)> progress,
                  double timeout_s)
      : inner_(inner), progress_(std::move(progress)), timeout_s_(timeout_s) {}

  llm::ChatReply Chat(const llm::ChatRequest& request) override {
    if (!progress_) return inner_->Chat(request);
    const int call = ++calls_;
    std::mutex mu;
    std::condition_variable cv;
    bool done = false;
    std::thread ticker([&] {
      const auto start = std::chrono::steady_clock::now();
      std::unique_lock<std::mutex> lock(mu);
      while (!cv.wait_for(lock, std::chrono::seconds(5), [&] { return done; })) {
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        progress_("llm call " + std::to_string(call) + " in flight: " + Num(std::round(s)) +
                  " s (timeout " + Num(timeout_s_) + " s per attempt)");
      }
    });
    const auto stop = [&] {
      {
        std::lock_guard<std::mutex> lock(mu);
        done = true;
      }
      cv.notify_all();
      ticker.join();
    };
    try {
      llm::ChatReply reply = inner_->Chat(request);
      stop();
      return reply;
    } catch (...) {
      stop();
      throw;
    }
  }

 private:
  llm::LlmClient* inner_;
  std::function<void(const std::string&)> progress_;
  double timeout_s_;
  int calls_ = 0;
};

// a client that appends every answered call to its generation's ledger (llm_usage.h) as
// soon as it returns, so no rerun, cleared folder or crash later can hide what it cost.
class LedgerClient : public llm::LlmClient {
 public:
  LedgerClient(llm::LlmClient* inner, const llm::UsageMeter* meter, RunTree tree, int generation,
               std::string where)
      : inner_(inner),
        meter_(meter),
        tree_(std::move(tree)),
        generation_(generation),
        where_(std::move(where)) {}

  llm::ChatReply Chat(const llm::ChatRequest& request) override {
    llm::ChatReply reply = inner_->Chat(request);
    llm::UsageTotals call;
    call.calls = 1;
    call.prompt_tokens = reply.prompt_tokens;
    call.completion_tokens = reply.completion_tokens;
    call.total_tokens = reply.prompt_tokens + reply.completion_tokens;
    call.usd = meter_->CostUsd(reply.prompt_tokens, reply.completion_tokens);
    AppendCallUsage(tree_, generation_, where_, call);
    return reply;
  }

 private:
  llm::LlmClient* inner_;
  const llm::UsageMeter* meter_;
  RunTree tree_;
  int generation_;
  std::string where_;
};

// writes one call's artifacts under dir/call_<n>.*, with the key scrubbed from every byte.
void SaveCall(const std::filesystem::path& dir, int n, const llm::RefineAttempt& a,
              const std::string& key) {
  const std::string stem = "call_" + std::to_string(n);
  json messages = json::array();
  for (const llm::ChatMessage& m : a.messages)
    messages.push_back({{"role", m.role}, {"content", m.content}});
  WriteFileAtomic(dir / (stem + ".messages.json"), llm::Scrub(messages.dump(2) + "\n", key));
  WriteFileAtomic(dir / (stem + ".prompt.md"), llm::Scrub(Readable(a.messages), key));
  WriteFileAtomic(dir / (stem + ".reply.md"), llm::Scrub(a.reply.content, key));
  const json meta = {{"call", n},
                     {"retry_round", n - 1},
                     {"model", a.reply.model},
                     {"finish_reason", a.reply.finish_reason},
                     {"truncated", a.reply.truncated},
                     {"prompt_tokens", a.reply.prompt_tokens},
                     {"completion_tokens", a.reply.completion_tokens},
                     {"total_tokens", a.reply.total_tokens},
                     {"latency_s", a.reply.latency_s},
                     {"http_attempts", a.reply.attempts},
                     {"request_id", a.reply.request_id},
                     {"accepted", a.error.empty()},
                     {"error", a.error},
                     {"warnings", a.reply.warnings}};
  WriteFileAtomic(dir / (stem + ".json"), llm::Scrub(meta.dump(2) + "\n", key));
  for (const std::string& w : a.reply.warnings) {
    std::fprintf(stderr, "warning: %s: %s\n", (dir / stem).c_str(), llm::Scrub(w, key).c_str());
  }
}

void SaveUsage(const std::filesystem::path& dir, const std::vector<llm::RefineAttempt>& attempts,
               const llm::UsageMeter& meter, const std::string& key) {
  long long prompt = 0, completion = 0;
  for (const llm::RefineAttempt& a : attempts) {
    prompt += a.reply.prompt_tokens;
    completion += a.reply.completion_tokens;
  }
  const json usage = {{"calls", attempts.size()},
                      {"prompt_tokens", prompt},
                      {"completion_tokens", completion},
                      {"total_tokens", prompt + completion},
                      {"usd", meter.CostUsd(prompt, completion)}};
  WriteFileAtomic(dir / "usage.json", llm::Scrub(usage.dump(2) + "\n", key));
}

// the validator RefineDesign calls: the design checker plus "is it for this run's task".
void ValidateFor(const std::string& yaml, const std::string& task) {
  const Validation v = ValidateDesignText(yaml, "design.yaml", Lookup);
  if (!v.ok()) throw Error(v.Message());
  if (v.design.task != task) {
    throw Error("design.yaml: the design is for task '" + v.design.task + "' but the run is for '" +
                task + "'");
  }
}

// the accepted YAML with NAME/DESCRIPTION captured as the design's name and rationale.
std::string WithNameAndRationale(const llm::ProposalResult& r, const TaskInfo* task) {
  const Validation v = ValidateDesignText(r.new_yaml, "design.yaml", Lookup);
  if (!v.ok()) return r.new_yaml;
  Design d = v.design;
  if ((r.name.empty() || d.name == r.name) &&
      (r.description.empty() || d.rationale == r.description)) {
    return r.new_yaml;
  }
  if (!r.name.empty()) d.name = r.name;
  if (!r.description.empty()) d.rationale = r.description;
  return SaveDesign(d, task);
}

// how a single-chat conversation reports an earlier offspring.
std::string StatusText(const DesignResult& r) {
  if (r.status == "ok") return "evaluated";
  if (r.status == "invalid") return "invalid, so it was not trained: " + r.reason;
  if (r.status == "failed") return "training or evaluation failed: " + r.reason;
  return "not evaluated yet (proposed earlier in this generation; its result comes later)";
}

size_t TurnChars(const llm::ChatTurn& t) {
  return t.user.size() + t.reply.size() + t.design.metrics.size() + t.design.feedback.size() +
         t.status.size();
}

// single-chat: the earlier exchanges of the run (exchange.json of each offspring in
// context.chat_history), with what came of them; the oldest dropped past kSingleChatMaxChars.
std::vector<llm::ChatTurn> ChatHistory(const ProposalContext& c) {
  const RunTree tree(c.run_dir);
  std::vector<llm::ChatTurn> turns;
  for (const DesignResult& r : c.chat_history) {
    const fs::path file = tree.design(r.generation, r.id) / "proposal" / "exchange.json";
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) continue;  // not proposed by the LLM designer
    json j;
    try {
      j = json::parse(ReadFile(file));
    } catch (const json::exception& e) {
      throw Error(file.string() + ": not an exchange record (" + e.what() + ")");
    }
    if (!j.is_object() || !j.contains("user") || !j["user"].is_string() || !j.contains("reply") ||
        !j["reply"].is_string()) {
      throw Error(file.string() + ": an exchange record needs string fields 'user' and 'reply'");
    }
    llm::ChatTurn t;
    t.user = j["user"].get<std::string>();
    t.reply = j["reply"].get<std::string>();
    t.design.id = r.id;
    t.design.name = r.name;
    if (r.metrics) {
      t.design.metrics = MetricsText(*r.metrics, Feasible(ToCandidate(r), c.config->target));
      t.design.feedback = llm::FormatFeedback(r.metrics->feedback);
    }
    t.status = StatusText(r);
    turns.push_back(std::move(t));
  }
  size_t total = 0;
  for (const llm::ChatTurn& t : turns) total += TurnChars(t);
  while (turns.size() > 1 && total > kSingleChatMaxChars) {
    total -= TurnChars(turns.front());
    turns.erase(turns.begin());
  }
  return turns;
}

}  // namespace

std::string TargetText(const RunConfig& config) { return "J >= " + Num(config.target); }

LlmDesigner::LlmDesigner(llm::LlmConfig config, llm::PromptSet prompts)
    : config_(std::move(config)),
      prompts_(std::move(prompts)),
      meter_(llm::UsageMeter::FromConfig(config_)) {
  config_.Check();
}

LlmDesigner::LlmDesigner(llm::LlmConfig config, llm::PromptSet prompts, llm::LlmClient* client)
    : LlmDesigner(std::move(config), std::move(prompts)) {
  client_ = client;
}

std::string LlmDesigner::Fingerprint() const {
  return "llm:" + config_.model + ":prompts=" + prompts_.hash;
}

llm::LlmClient* LlmDesigner::ClientFor(std::unique_ptr<llm::LlmClient>* owned) const {
  if (client_ != nullptr) return client_;
  *owned = std::make_unique<llm::CurlLlmClient>(config_);
  return owned->get();
}

Proposal LlmDesigner::Propose(const ProposalContext& c) {
  LEMCA_CHECK(c.task != nullptr && c.config != nullptr,
              "LlmDesigner::Propose needs a task and config");
  // the conversation: system + user (parent, inspirations, log), or for single-chat the
  // run's earlier exchanges and results before this proposal's own user turn.
  const llm::PromptDesign parent = PromptOf(c.parent);
  std::vector<llm::ChatMessage> messages;
  std::string own_turn;  // this proposal's user turn, for later single-chat conversations
  if (c.config->variant == "single-chat") {
    llm::ChatInputs in;
    in.task = BriefOf(*c.task, *c.config);
    in.explore = c.objective == "explore";
    in.history = ChatHistory(c);
    in.parent = parent;
    messages = llm::BuildChatMessages(prompts_, in);
    own_turn = llm::BuildChatUserTurn(prompts_, parent);
  } else {
    llm::ProposalInputs in;
    in.task = BriefOf(*c.task, *c.config);
    in.explore = c.objective == "explore";
    in.parent = parent;
    for (const DesignerInput& insp : c.inspirations) in.inspirations.push_back(PromptOf(insp));
    in.design_log = c.design_log;
    messages = llm::BuildProposalMessages(prompts_, in);
    own_turn = messages.back().content;
  }

  std::unique_ptr<llm::LlmClient> owned;
  HeartbeatClient watched(ClientFor(&owned), c.progress, config_.timeout_s);
  // proposal_dir is gen_<g>/designs/<id>/proposal: the run folder is four up.
  const fs::path gen_dir = c.proposal_dir.parent_path().parent_path().parent_path();
  LedgerClient recorded(&watched, &meter_, RunTree(gen_dir.parent_path()), c.generation,
                        "designs/" + c.offspring_id + "/proposal");
  llm::MeteredLlmClient llm(&recorded, &meter_);
  const std::string task = c.config->task;
  const llm::RefineOutcome out = llm::RefineConversation(
      &llm, prompts_, std::move(messages), c.parent.yaml,
      [&](const std::string& yaml) { ValidateFor(yaml, task); }, c.config->ga.validation_retries);

  // every call, then what came of them.
  std::filesystem::create_directories(c.proposal_dir);
  for (size_t i = 0; i < out.attempts.size(); ++i) {
    SaveCall(c.proposal_dir, static_cast<int>(i) + 1, out.attempts[i], config_.api_key);
  }
  SaveUsage(c.proposal_dir, out.attempts, meter_, config_.api_key);
  std::string outcome = "# llm proposal " + c.offspring_id + "\n\nparent: " + c.parent.id +
                        "\nobjective: " + c.objective + "\nmodel: " + config_.model +
                        "\ncalls: " + std::to_string(out.attempts.size()) + "\n";
  for (size_t i = 0; i < out.attempts.size(); ++i) {
    const std::string& e = out.attempts[i].error;
    outcome +=
        "call " + std::to_string(i + 1) + ": " + (e.empty() ? "accepted" : "rejected: " + e) + "\n";
  }
  if (!out.llm_error.empty()) {
    outcome += "endpoint error: " + out.llm_error + "\n";
    WriteFileAtomic(c.proposal_dir / "outcome.md", llm::Scrub(outcome, config_.api_key));
    const std::string why =
        " while proposing " + c.offspring_id + ": " + llm::Scrub(out.llm_error, config_.api_key);
    if (out.budget_exceeded) throw LimitReached("llm usage budget reached" + why);
    throw Error("llm endpoint failed" + why);
  }

  Proposal p;
  if (out.result) {
    p.yaml = WithNameAndRationale(*out.result, c.task);
    p.name = out.result->name;
    p.rationale = out.result->description;
    outcome += "result: accepted\n";
  } else {
    // the last candidate that applied (validation then says why it is invalid), else none.
    // (a candidate that validates was refused for another cause, e.g. a truncated reply.)
    const std::string reason = out.attempts.empty() ? "no reply" : out.attempts.back().error;
    if (!out.attempts.empty()) {
      try {
        p.yaml = llm::ApplyReply(c.parent.yaml, out.attempts.back().reply.content).new_yaml;
        ValidateFor(p.yaml, task);
        p.yaml.clear();
      } catch (const Error&) {
      }
    }
    // one line: the propose stage writes it as a comment into an empty design file.
    std::string one_line = reason;
    for (char& ch : one_line) ch = ch == '\n' ? ' ' : ch;
    p.rationale = "the LLM designer's replies failed " + std::to_string(out.attempts.size()) +
                  " time(s); last: " + one_line;
    outcome += "result: invalid: " + reason + "\n";
  }
  if (!out.attempts.empty()) {
    const json exchange = {{"offspring", c.offspring_id},
                           {"user", own_turn},
                           {"reply", out.attempts.back().reply.content},
                           {"accepted", out.result.has_value()}};
    WriteFileAtomic(c.proposal_dir / "exchange.json",
                    llm::Scrub(exchange.dump(2) + "\n", config_.api_key));
  }
  WriteFileAtomic(c.proposal_dir / "outcome.md", llm::Scrub(outcome, config_.api_key));
  return p;
}

std::string LlmDesigner::Summarize(const SummaryContext& c) {
  LEMCA_CHECK(c.task != nullptr && c.config != nullptr,
              "LlmDesigner::Summarize needs a task and config");
  llm::CompactInputs in;
  in.task = BriefOf(*c.task, *c.config);
  in.generation = c.generation;
  in.design_log = c.previous_log;
  // save_dir is gen_<g>/summary: the run folder is two up.
  const RunTree tree(c.save_dir.parent_path().parent_path());
  for (const DesignResult& r : c.new_designs) {
    llm::PromptDesign d;
    d.id = r.id;
    d.name = r.name;
    const auto yaml = tree.design(r.generation, r.id) / "design.yaml";
    if (std::filesystem::exists(yaml)) d.yaml = ReadFile(yaml);
    if (r.metrics) {
      d.metrics = MetricsText(*r.metrics, r.metrics->J_mean >= c.config->target);
      if (!r.note.empty()) d.metrics += "- note: " + r.note + "\n";
    } else {
      d.metrics = "- status: " + r.status + (r.reason.empty() ? "" : " (" + r.reason + ")") + "\n";
    }
    in.new_designs.push_back(std::move(d));
  }

  llm::RefineAttempt call;
  call.messages = llm::BuildCompactMessages(prompts_, in);
  std::unique_ptr<llm::LlmClient> owned;
  HeartbeatClient watched(ClientFor(&owned), c.progress, config_.timeout_s);
  LedgerClient recorded(&watched, &meter_, tree, c.generation, "summary");
  llm::MeteredLlmClient llm(&recorded, &meter_);
  std::filesystem::create_directories(c.save_dir);
  try {
    llm::ChatRequest request;
    request.messages = call.messages;
    call.reply = llm.Chat(request);
  } catch (const llm::LlmError& e) {
    call.error = e.what();
    SaveCall(c.save_dir, 1, call, config_.api_key);
    const std::string why = " while compacting the design log of generation " +
                            std::to_string(c.generation) + ": " +
                            llm::Scrub(e.what(), config_.api_key);
    if (dynamic_cast<const llm::LlmBudgetExceeded*>(&e)) {
      throw LimitReached("llm usage budget reached" + why);
    }
    throw Error("llm endpoint failed" + why);
  }
  // an oversized reply is stored once, truncated, like a proposal's (refine.h).
  const size_t reply_bytes = call.reply.content.size();
  if (reply_bytes > llm::kMaxReplyBytes) {
    call.reply.content = llm::TruncatedReply(call.reply.content);
    call.reply.raw_json.clear();
    call.error = "the reply is " + std::to_string(reply_bytes) + " bytes, more than the " +
                 std::to_string(llm::kMaxReplyBytes) + "-byte limit";
  }
  SaveCall(c.save_dir, 1, call, config_.api_key);
  SaveUsage(c.save_dir, {call}, meter_, config_.api_key);
  if (!call.error.empty()) {
    throw Error("the LLM's design-log reply for generation " + std::to_string(c.generation) + ": " +
                call.error + " (kept truncated in " + (c.save_dir / "call_1.reply.md").string() +
                ")");
  }
  const std::string log = llm::ParseDesignLog(call.reply.content);
  if (log.empty()) {
    throw Error("the LLM's design-log reply for generation " + std::to_string(c.generation) +
                " is empty (see " + (c.save_dir / "call_1.reply.md").string() + ")");
  }
  return llm::Scrub(log, config_.api_key);
}

std::unique_ptr<Designer> MakeLlmDesigner(const RunConfig& config, std::string* announcement,
                                          const std::filesystem::path& run_dir) {
  const std::optional<llm::LlmConfig> llm = llm::LlmConfig::FromEnv();
  if (!llm) {
    throw Error(
        "designer: llm needs an OpenAI-compatible endpoint in LEMCA_LLM_BASE_URL (and "
        "LEMCA_LLM_MODEL); set them, or use designer: offline or auto in the run config");
  }
  llm::PromptSet prompts = llm::LoadPromptDir(llm::DefaultPromptDir());
  if (config.variant == "single-chat") {
    prompts.Get("chat_user");  // the variant's templates, checked before any work
    prompts.Get("chat_result");
  }
  auto designer = std::make_unique<LlmDesigner>(*llm, std::move(prompts));
  llm::UsageTotals earlier;
  std::error_code ec;
  if (!run_dir.empty() && fs::is_directory(run_dir, ec)) earlier = RunUsage(RunTree(run_dir));
  designer->SeedUsage(earlier);
  if (announcement) {
    *announcement = "designer: llm (" + llm->Describe() + ")";
    if (earlier.calls > 0) *announcement += "; this run has used " + DescribeUsage(earlier);
  }
  return designer;
}

}  // namespace lemca::jobs
