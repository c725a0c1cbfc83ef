// The LLM designer (SPEC §4, §6; the paper's Algorithm 3): a proposal is one RefineDesign
// call of engine/llm (prompt -> chat -> apply the SEARCH/REPLACE reply to the parent ->
// validate -> retry once with the exact error), and the design log is one compaction call
// after each generation. Everything sent and received is saved under the design's
// proposal/ (or the generation's summary/) so a propose stage can be audited and rerun;
// the api key is never written.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

#include "engine/llm/llm_client.h"
#include "engine/llm/llm_config.h"
#include "engine/llm/prompt_template.h"
#include "engine/llm/usage_meter.h"
#include "jobs/search/designer.h"

namespace lemca::jobs {

// Variant single-chat: the conversation keeps at most this many characters of earlier
// exchanges (about 50k tokens); the oldest go first, the newest always stays.
inline constexpr size_t kSingleChatMaxChars = 200000;

class LlmDesigner : public Designer {
 public:
  // Talks to config's endpoint through a CurlLlmClient made per call (a curl client is not
  // thread-safe; proposals may run in parallel). Prices and caps come from the config.
  LlmDesigner(llm::LlmConfig config, llm::PromptSet prompts);
  // Talks through `client` instead (not owned; must outlive the designer). For replays.
  LlmDesigner(llm::LlmConfig config, llm::PromptSet prompts, llm::LlmClient* client);

  std::string_view kind() const override { return "llm"; }
  // "llm:<model>:prompts=<hash>": a new model or an edited template re-runs proposals.
  std::string Fingerprint() const override;

  // Writes to proposal/: call_<n>.messages.json and call_<n>.prompt.md (what was sent),
  // call_<n>.reply.md (what came back), call_<n>.json (retry round, tokens, latency, model,
  // finish reason, error), outcome.md, usage.json and
  // exchange.json (this proposal's own user turn and its accepted or last reply: what a later
  // single-chat conversation replays). Variant single-chat: the conversation is rebuilt from
  // the exchange.json files of context.chat_history (BuildChatMessages). A reply that fails twice
  // gives a Proposal whose yaml is the last rejected candidate (or
  // "" when none applied) and whose rationale says why: validation then records it invalid.
  // Throws lemca::Error when the endpoint fails or the usage budget is reached (the attempts
  // made are saved first): the stage stops cleanly and a rerun resumes it.
  Proposal Propose(const ProposalContext& context) override;

  // Compacts the log (compact_system.md, compact_user.md) over the generation's designs;
  // saves call_1.* in save_dir like a proposal. Throws lemca::Error when the call fails.
  std::string Summarize(const SummaryContext& context) override;

  const llm::UsageMeter& meter() const { return meter_; }
  // Counts usage spent before this designer existed (earlier processes of the run) against
  // the budget cap.
  void SeedUsage(const llm::UsageTotals& earlier) { meter_.Add(earlier); }

 private:
  // A client for one stage: the injected one, or a fresh curl client.
  llm::LlmClient* ClientFor(std::unique_ptr<llm::LlmClient>* owned) const;

  llm::LlmConfig config_;
  llm::PromptSet prompts_;
  llm::LlmClient* client_ = nullptr;
  llm::UsageMeter meter_;
};

// The "J >= <target>" text the prompts show for a run.
std::string TargetText(const RunConfig& config);

// The LLM half of MakeDesigner: an LlmDesigner from LEMCA_LLM_* and the prompt folder
// (DefaultPromptDir). Throws lemca::Error before any work when LEMCA_LLM_BASE_URL is unset
// or a variable is malformed. With `run_dir`, the meter is seeded with RunUsage(run_dir).
// `announcement` gets "designer: llm (<LlmConfig::Describe()>)", plus "; this run has used
// <usage>" when the run already spent some.
std::unique_ptr<Designer> MakeLlmDesigner(const RunConfig& config, std::string* announcement,
                                          const std::filesystem::path& run_dir = {});

}  // namespace lemca::jobs
