// The offline designer (SPEC §6): the built-in search operator when no LLM is configured, and
// the no-LLM ablation. A proposal applies one or two typed mutations (two or three when
// exploring) to the parent, directed by the parent's standing: cheaper sensing when it meets
// the target, richer when it does not, either when exploring. Every candidate is validated;
// an invalid one, or one that repeats the parent, an inspiration or any design of the archive
// (the same controller, whatever its name and rationale), is redrawn (up to kMaxAttempts). The
// design log is the deterministic summary of design_log.h.
#pragma once

#include <string>
#include <string_view>

#include "jobs/search/designer.h"

namespace lemca::jobs {

// Equal but for the name and rationale (people's text): the same controller to train.
bool SameController(const Design& a, const Design& b);

class OfflineDesigner : public Designer {
 public:
  static constexpr int kMaxAttempts = 24;

  std::string_view kind() const override { return "offline"; }
  std::string Fingerprint() const override { return "offline-designer-v3"; }
  bool UsesArchive() const override { return true; }
  // Writes proposal/operators.md (every attempt and why a rejected one failed); the propose
  // stage adds proposal/diff.patch.
  Proposal Propose(const ProposalContext& context) override;
  std::string Summarize(const SummaryContext& context) override;
};

// The mutation names a rationale written by the offline designer lists ("- split: ...").
std::vector<std::string> OperatorsOf(const std::string& rationale);

}  // namespace lemca::jobs
