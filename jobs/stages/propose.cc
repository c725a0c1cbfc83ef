// propose: gen 0 copies a seed design; gen g >= 1 asks the designer for an offspring of the
// planned parent and inspirations (design.yaml + proposal/); a BO-MSC candidate (objective
// bo) is its template with the values of the round's bo_state.yaml.
#include <initializer_list>

#include "engine/core/check.h"
#include "engine/core/diff.h"
#include "engine/core/rng.h"
#include "engine/core/yaml_io.h"
#include "engine/design/validate.h"
#include "jobs/stages/stages.h"
#include "tasks/task_registry.h"

namespace lemca::jobs {
namespace {

using stage_util::DesignDirOf;
using stage_util::EntryOf;

// reads design `id` of generation g (its folder `dir`) into `in`: id, generation, dir, yaml
// and, when it validates, the parsed design. Returns the validation.
Validation ReadDesignInput(const StageContext& c, const std::string& id, int g, const fs::path& dir,
                           DesignerInput* in) {
  in->id = id;
  in->generation = g;
  in->dir = dir;
  in->yaml = c.fs->Read(dir / "design.yaml");
  const auto lookup = [](std::string_view name) -> const TaskInfo& { return GetTaskInfo(name); };
  Validation v = ValidateDesignText(in->yaml, (dir / "design.yaml").string(), lookup);
  if (v.ok()) in->design = v.design;
  return v;
}

DesignerInput InputOf(const StageContext& c, const Candidate& cand) {
  DesignerInput in;
  const Validation v = ReadDesignInput(c, cand.id, cand.generation, DesignDirOf(c.tree, cand), &in);
  if (!v.ok()) throw Error("design " + cand.id + " no longer validates:\n" + v.Message());
  in.metrics = io::ReadMetrics(in.dir / "metrics.h5");
  in.feasible = Feasible(cand, c.config->target);
  return in;
}

// single-chat: the earlier offspring the conversation of c.design shows, oldest first, in
// (generation, plan order): every offspring of generations 1..g-1 and those planned before
// c.design in g, the last kSingleChatTurns of them.
std::vector<std::pair<int, PlanEntry>> ChatWindow(const StageContext& c) {
  std::vector<std::pair<int, PlanEntry>> window;
  for (int g = 1; g <= c.generation; ++g) {
    if (g < c.generation && !c.fs->IsFile(c.tree.plan(g))) continue;
    for (const PlanEntry& e : LoadPlan(*c.fs, c.tree, g).designs) {
      if (g == c.generation && e.id == c.design) break;
      if (e.objective != "seed") window.emplace_back(g, e);
    }
  }
  if (window.size() > static_cast<size_t>(kSingleChatTurns)) {
    window.erase(window.begin(), window.end() - kSingleChatTurns);
  }
  return window;
}

// what a single-chat prompt shows of an earlier offspring, as fingerprint text.
std::string ResultDigest(const FileSystem& fs, const RunTree& tree, const PlanEntry& e, int g) {
  const DesignResult r = LoadDesignResult(fs, tree, e, g);
  std::string text = r.status + "\n" + r.reason + "\n";
  if (r.metrics) text += MetricsDigest(tree.design(g, e.id) / "metrics.h5");
  return text;
}

// the design files of every generation before this one, in plan order.
std::vector<std::pair<int, std::string>> ArchiveEntries(const StageContext& c) {
  std::vector<std::pair<int, std::string>> out;
  for (int g = 0; g < c.generation; ++g) {
    for (const PlanEntry& e : LoadPlan(*c.fs, c.tree, g).designs) out.emplace_back(g, e.id);
  }
  return out;
}

bool WantsArchive(const StageContext& c) { return c.designer && c.designer->UsesArchive(); }

class Propose : public Stage {
 public:
  std::string_view name() const override { return "propose"; }
  bool per_design() const override { return true; }

  JobSpec Spec(const StageContext& c) const override {
    const PlanEntry e = EntryOf(c);
    const fs::path dir = c.tree.design(c.generation, c.design);
    JobSpec s = stage_util::DesignJob(c, "propose");
    s.outputs = {dir / "design.yaml"};
    s.editable_outputs = true;  // a hand-edited design is validated and trained as it is
    s.scratch = {dir / "proposal"};
    s.upstream = {RunTree::Record(c.tree.gen(c.generation), "select")};
    if (e.objective == "seed") {
      s.inputs = {fs::path(TaskDir(c.config->task)) / e.seed};
      return s;
    }
    if (c.planner != nullptr) {
      c.planner->CandidateInputs(c, &s.inputs);
      return s;
    }
    s.inputs = {c.tree.plan(c.generation)};
    std::vector<Candidate> shown = {e.parent};
    shown.insert(shown.end(), e.inspirations.begin(), e.inspirations.end());
    for (const Candidate& cand : shown) {
      s.inputs.push_back(DesignDirOf(c.tree, cand) / "design.yaml");
      s.digested.push_back(stage_util::MetricsInput(DesignDirOf(c.tree, cand) / "metrics.h5"));
    }
    if (c.config->uses_log()) s.inputs.push_back(c.tree.design_log(c.generation - 1));
    if (c.config->variant == "single-chat") {
      // the conversation: each earlier offspring's exchange and design file, the results of
      // earlier generations; the previous offspring of this generation is proposed first.
      for (const auto& [g, entry] : ChatWindow(c)) {
        const fs::path d = c.tree.design(g, entry.id);
        s.inputs.push_back(d / "proposal" / "exchange.json");
        s.inputs.push_back(d / "design.yaml");
        if (g < c.generation) {
          s.digested.push_back(
              {d / "validation.txt", [fs = c.fs, tree = c.tree, e = entry, g = g](const fs::path&) {
                 return ResultDigest(*fs, tree, e, g);
               }});
        }
      }
      const auto& planned = LoadPlan(*c.fs, c.tree, c.generation).designs;
      for (size_t k = 1; k < planned.size(); ++k) {
        if (planned[k].id == c.design) {
          s.upstream.push_back(
              RunTree::Record(c.tree.design(c.generation, planned[k - 1].id), "propose"));
        }
      }
    }
    if (WantsArchive(c)) {
      for (const auto& [g, id] : ArchiveEntries(c)) {
        s.inputs.push_back(c.tree.design(g, id) / "design.yaml");
      }
    }
    s.config = {{"designer", c.designer ? std::string(c.designer->kind()) : "?"},
                {"designer.fingerprint", c.designer ? c.designer->Fingerprint() : "?"},
                {"cost_structure", c.config->cost_structure},
                {"target", FormatNumber(c.config->target)},
                {"seed", std::to_string(c.config->seed)}};
    return s;
  }

  BodyResult Run(const StageContext& c) const override {
    const PlanEntry e = EntryOf(c);
    const fs::path dir = c.tree.design(c.generation, c.design);
    if (e.objective == "seed") {
      c.fs->Write(dir / "design.yaml", c.fs->Read(fs::path(TaskDir(c.config->task)) / e.seed));
      return {};
    }
    if (c.planner != nullptr) return c.planner->WriteCandidate(c);
    LEMCA_CHECK(c.designer != nullptr, "stage propose needs a designer");
    const GenerationPlan plan = LoadPlan(*c.fs, c.tree, c.generation);
    uint64_t k = 0;
    while (k < plan.designs.size() && plan.designs[k].id != c.design) ++k;
    Rng rng(c.config->seed, kProposeStream, static_cast<uint64_t>(c.generation), k);

    ProposalContext pc;
    pc.task = c.task;
    pc.config = c.config;
    pc.generation = c.generation;
    pc.offspring_id = c.design;
    pc.parent = InputOf(c, e.parent);
    for (const Candidate& insp : e.inspirations) pc.inspirations.push_back(InputOf(c, insp));
    if (c.config->uses_log()) pc.design_log = c.fs->Read(c.tree.design_log(c.generation - 1));
    pc.objective = e.objective;
    pc.rng = &rng;
    pc.proposal_dir = dir / "proposal";
    pc.run_dir = c.tree.run();
    if (c.progress != nullptr) {
      pc.progress = [progress = c.progress, label = stage_util::DesignJob(c, "propose").Label()](
                        const std::string& line) { progress->Update(label, line); };
    }
    if (c.config->variant == "single-chat") {
      for (const auto& [g, entry] : ChatWindow(c)) {
        DesignResult r = LoadDesignResult(*c.fs, c.tree, entry, g);
        if (g == c.generation) {
          r.status = "pending";
          r.reason.clear();
          r.metrics.reset();
        }
        pc.chat_history.push_back(std::move(r));
      }
    }
    if (WantsArchive(c)) {
      // designs that no longer parse (an invalid offspring) cannot be repeated: skipped.
      for (const auto& [g, id] : ArchiveEntries(c)) {
        const fs::path design_dir = c.tree.design(g, id);
        if (!c.fs->IsFile(design_dir / "design.yaml")) continue;
        DesignerInput in;
        if (ReadDesignInput(c, id, g, design_dir, &in).ok()) pc.archive.push_back(std::move(in));
      }
    }
    c.fs->MakeDirs(pc.proposal_dir);
    const Proposal p = c.designer->Propose(pc);
    // an empty proposal still leaves a design file: validation then records why. diff.patch
    // is the diff to the file as written (the same diff the report shows), written first.
    const std::string yaml =
        p.yaml.empty() ? "# no design was proposed: " + p.rationale + "\n" : p.yaml;
    c.fs->Write(pc.proposal_dir / "diff.patch",
                UnifiedDiff(pc.parent.yaml, yaml, pc.parent.id + "/design.yaml",
                            c.design + "/design.yaml"));
    c.fs->Write(dir / "design.yaml", yaml);
    return {};
  }
};

}  // namespace

const Stage& ProposeStage() {
  static const Propose stage;
  return stage;
}

}  // namespace lemca::jobs
