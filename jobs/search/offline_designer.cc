#include "jobs/search/offline_designer.h"

#include <sstream>

#include "engine/core/atomic_file.h"
#include "engine/design/design_yaml.h"
#include "engine/design/validate.h"
#include "jobs/search/design_log.h"
#include "jobs/search/feedback_moves.h"
#include "jobs/search/mutation_params.h"
#include "jobs/search/mutations.h"
#include "tasks/task_registry.h"

namespace lemca::jobs {

bool SameController(const Design& a, const Design& b) {
  Design x = a;
  x.name = b.name;
  x.rationale = b.rationale;
  return SameDesign(x, b);
}

std::vector<std::string> OperatorsOf(const std::string& rationale) {
  std::vector<std::string> ops;
  std::istringstream in(rationale);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("- ", 0) != 0) continue;
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string name = line.substr(2, colon - 2);
    for (const MutationOp& op : MutationOps()) {
      if (op.name == name) ops.push_back(name);
    }
  }
  return ops;
}

Proposal OfflineDesigner::Propose(const ProposalContext& c) {
  const bool explore = c.objective == "explore";
  MutationContext mc;
  mc.task = c.task;
  mc.cost_structure = c.config->cost_structure;
  mc.direction = explore ? 0 : (c.parent.feasible ? -1 : 1);
  mc.rng = c.rng;
  for (const DesignerInput& insp : c.inspirations) mc.donors.push_back(&insp.design);
  if (c.parent.metrics.feedback) mc.feedback = &*c.parent.metrics.feedback;
  const auto lookup = [](std::string_view name) -> const TaskInfo& { return GetTaskInfo(name); };

  std::string log = "# offline proposal " + c.offspring_id + "\n\nparent: " + c.parent.id +
                    " (gen " + std::to_string(c.parent.generation) + ", " +
                    (c.parent.feasible ? "feasible" : "infeasible") +
                    ")\nobjective: " + c.objective + "\ndirection: " +
                    (mc.direction < 0   ? "cheaper"
                     : mc.direction > 0 ? "richer"
                                        : "any") +
                    "\ninspirations:";
  for (const DesignerInput& insp : c.inspirations) log += " " + insp.id;
  log += "\nfeedback: " + std::string(mc.feedback ? "measured" : "not recorded") + "\n\n";

  // an offspring must be a new controller: not the parent, an inspiration or an archived one.
  std::vector<const DesignerInput*> known = {&c.parent};
  for (const DesignerInput& in : c.inspirations) known.push_back(&in);
  for (const DesignerInput& in : c.archive) known.push_back(&in);

  Proposal last;
  for (int attempt = 1; attempt <= kMaxAttempts; ++attempt) {
    // one or two mutations (two or three when exploring), each drawn until one applies.
    Design d = c.parent.design;
    const int count =
        explore ? 2 + static_cast<int>(c.rng->Below(2)) : (c.rng->Uniform() < 0.75 ? 1 : 2);
    std::vector<std::string> changes, names;
    for (int k = 0; k < count; ++k) {
      for (int draw = 0; draw < 8; ++draw) {
        // cheapen where the parent's feedback names a mode and cheaper is not unwanted.
        const bool cheapen = mc.direction <= 0 && detail::CheapenTarget(d, mc) >= 0;
        const auto weights = MutationWeights(d, explore, !mc.donors.empty(), cheapen);
        const MutationOp& op = MutationOps()[detail::PickWeighted(weights, c.rng)];
        const std::string change = op.apply(&d, mc);
        if (change.empty()) continue;
        changes.push_back(change);
        names.push_back(op.name);
        break;
      }
    }
    if (changes.empty()) {
      log += "attempt " + std::to_string(attempt) + ": no mutation applied\n";
      continue;
    }
    std::string joined;
    for (const auto& n : names) joined += (joined.empty() ? "" : "+") + n;
    d.name = joined + " of " + c.parent.id;
    d.rationale = "offline designer, objective " + c.objective + ", parent " + c.parent.id +
                  " (gen " + std::to_string(c.parent.generation) + "):\n";
    for (const auto& change : changes) d.rationale += "- " + change + "\n";
    last = {SaveDesign(d, c.task), d.name, d.rationale};

    log += "attempt " + std::to_string(attempt) + ":\n";
    for (const auto& change : changes) log += "  - " + change + "\n";
    const Validation v = ValidateDesignText(last.yaml, c.offspring_id + "/design.yaml", lookup);
    if (!v.ok()) {
      log += "  rejected: invalid: " + v.Message() + "\n";
      continue;
    }
    const DesignerInput* copy = nullptr;
    for (const DesignerInput* k : known) {
      if (SameController(v.design, k->design)) {
        copy = k;
        break;
      }
    }
    if (copy) {
      log += "  rejected: the same controller as " + copy->id + " (gen " +
             std::to_string(copy->generation) + ")\n";
      continue;
    }
    log += "  accepted\n";
    WriteFileAtomic(c.proposal_dir / "operators.md", log);
    return last;
  }
  // nothing valid: the last candidate goes to validation, which records why.
  log += "no valid candidate in " + std::to_string(kMaxAttempts) + " attempts\n";
  WriteFileAtomic(c.proposal_dir / "operators.md", log);
  if (last.yaml.empty()) {
    last.rationale = "the offline designer found no mutation that applies to " + c.parent.id;
  }
  return last;
}

std::string OfflineDesigner::Summarize(const SummaryContext& context) {
  return DeterministicDesignLog(context);
}

}  // namespace lemca::jobs
