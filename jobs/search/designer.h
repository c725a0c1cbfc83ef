// The designer: what proposes a new design from a parent and inspirations, and compacts the
// design log after each generation (the paper's RefineDesign and CompactSummary). The
// offline designer (typed mutations, offline_designer.h) is built in; an LLM designer plugs in
// behind the same interface. MakeDesigner picks one from the run config.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/rng.h"
#include "engine/design/design.h"
#include "engine/design/task_info.h"
#include "jobs/run_config.h"
#include "jobs/tree.h"

namespace lemca::jobs {

// A design shown to the designer, with what was measured for it.
struct DesignerInput {
  std::string id;
  int generation = 0;
  std::string yaml;  // the design file text
  Design design;     // parsed, defaults applied
  io::MetricsSummary metrics;
  bool feasible = false;      // J >= target
  std::filesystem::path dir;  // its folder in the artifacts tree
};

// Variant single-chat: how many earlier proposals of the run its conversation shows (the
// newest ones; older turns are dropped so the prompt stays within a model's context).
inline constexpr int kSingleChatTurns = 10;

struct ProposalContext {
  const TaskInfo* task = nullptr;
  const RunConfig* config = nullptr;
  int generation = 0;
  std::string offspring_id;  // "g001_o0"
  DesignerInput parent;
  std::vector<DesignerInput> inspirations;
  std::string design_log;              // previous generation's log ("" when the variant has none)
  std::string objective;               // "improve" | "explore"
  Rng* rng = nullptr;                  // Rng(seed, kProposeStream, generation, k)
  std::filesystem::path proposal_dir;  // designs/<id>/proposal/: save prompts, replies, diffs
  std::filesystem::path run_dir;
  // Variant single-chat: the run's earlier offspring, oldest first (at most kSingleChatTurns),
  // with what is known of each; those of this generation are "pending" (not evaluated when
  // this one is proposed, whatever order the stages ran in).
  std::vector<DesignResult> chat_history;
  // Every design of the earlier generations (filled when the designer UsesArchive()): an
  // offspring that repeats one of them would only retrain a known controller.
  std::vector<DesignerInput> archive;  // id, generation, yaml, design (no metrics)
  // a live progress line while the designer waits (e.g. an LLM call in flight); may be empty.
  std::function<void(const std::string& line)> progress;
};

struct Proposal {
  std::string yaml;  // the new design file (name and rationale inside)
  std::string name;
  std::string rationale;
};

struct SummaryContext {
  const TaskInfo* task = nullptr;
  const RunConfig* config = nullptr;
  int generation = 0;
  std::string previous_log;               // "" at generation 0
  std::vector<DesignResult> new_designs;  // this generation's designs, evaluated or not
  std::vector<DesignResult> archive;      // every design so far, this generation included
  std::filesystem::path save_dir;         // gen_<g>/summary/: what the designer saves
  // a live progress line while the designer waits (the compaction call in flight); may be empty.
  std::function<void(const std::string& line)> progress;
};

class Designer {
 public:
  virtual ~Designer() = default;
  virtual std::string_view kind() const = 0;  // "offline" | "llm"
  // Text that changes whenever the designer would answer differently (prompt templates'
  // hash, model name); part of the propose and summarize fingerprints.
  virtual std::string Fingerprint() const = 0;
  // Whether Propose reads ProposalContext::archive (the propose job then depends on every
  // earlier design file).
  virtual bool UsesArchive() const { return false; }
  // A new design. The proposal folder holds what the designer did (prompt, reply, diff).
  virtual Proposal Propose(const ProposalContext& context) = 0;
  // The new design log (markdown) after a generation.
  virtual std::string Summarize(const SummaryContext& context) = 0;
};

// The designer a run config asks for. `designer: auto` is the LLM designer when
// LEMCA_LLM_BASE_URL is set, else the offline one; `designer: llm` without an endpoint is an
// error. `announcement` gets the line to print at start ("designer: offline (no
// LEMCA_LLM_BASE_URL set)"). With `run_dir`, an LLM designer's usage meter starts from what
// the run's artifacts say was already spent (jobs/llm_usage.h), so its budget cap is the run's.
std::unique_ptr<Designer> MakeDesigner(const RunConfig& config, std::string* announcement,
                                       const std::filesystem::path& run_dir = {});

// The kind MakeDesigner would pick ("offline" | "llm"), without building it.
std::string ResolveDesignerKind(const RunConfig& config);

}  // namespace lemca::jobs
