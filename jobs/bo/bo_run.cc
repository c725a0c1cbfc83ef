#include "jobs/bo/bo_run.h"

#include <yaml-cpp/yaml.h>

#include <limits>

#include "engine/core/check.h"
#include "engine/core/diff.h"
#include "engine/core/yaml_io.h"
#include "jobs/stages/stages.h"

namespace lemca::jobs::bo {
namespace {

std::string ValuesText(const Template& t, const ParamValues& v) {
  std::string s = "{";
  for (const TemplateParam& p : t.params) {
    if (s.size() > 1) s += ", ";
    s += p.name + ": " + FormatNumber(v.at(p.name));
  }
  return s + "}";
}

std::string HyperText(const GpHyper& h) {
  return "{length: " + FormatNumber(h.length) + ", noise: " + FormatNumber(h.noise) +
         ", log_marginal: " + FormatNumber(h.log_marginal) + "}";
}

ParamValues ReadValues(const YAML::Node& node, const std::string& file, const Template& t) {
  RequireMap(node, file, "values");
  ParamValues v;
  for (const auto& kv : node) {
    const std::string name = kv.first.as<std::string>();
    if (t.Index(name) < 0)
      FailAt(file, kv.first, "'" + name + "' is not a parameter of template " + t.name);
    v[name] = ReadDouble(kv.second, file, "values." + name);
  }
  if (const std::string bad = t.Check(v); !bad.empty()) FailAt(file, node, bad);
  return v;
}

// the round's template, from the copy frozen in the run folder.
Template RunTemplate(const StageContext& c) { return LoadTemplate(TemplateCopy(c.tree)); }

BoSettings RunSettings(const StageContext& c) {
  return ParseSettings(c.fs->Read(SettingsFile(c.tree)), SettingsFile(c.tree).string());
}

}  // namespace

bool IsBoRun(const FileSystem& fs, const RunTree& tree) { return fs.IsFile(SettingsFile(tree)); }

std::string SaveSettings(const BoSettings& s) {
  return "# BO-MSC settings of this run (lemca bo), frozen at its start.\ntemplate: " +
         YAML::Dump(YAML::Node(s.template_name)) + "\nrounds: " + std::to_string(s.rounds) +
         "\nper_round: " + std::to_string(s.per_round) + "\n";
}

BoSettings ParseSettings(const std::string& text, const std::string& file) {
  const YAML::Node root = ParseYaml(text, file);
  CheckKeys(root, file, {"template", "rounds", "per_round"}, {});
  BoSettings s;
  s.template_name = ReadString(root["template"], file, "template");
  s.rounds = static_cast<int>(ReadInt(root["rounds"], file, "rounds", 1, 1000));
  s.per_round = static_cast<int>(ReadInt(root["per_round"], file, "per_round", 1, 64));
  return s;
}

std::string SaveState(const RoundState& s, const Template& t) {
  std::string y = "# BO-MSC round " + std::to_string(s.round) + " of template " + s.template_name +
                  ": what the optimiser saw and chose (lemca bo).\n";
  y += "template: " + YAML::Dump(YAML::Node(s.template_name)) + "\n";
  y += "template_hash: " + s.template_hash + "\n";
  y += "target: " + FormatNumber(s.target) + "\n";
  y += "round: " + std::to_string(s.round) + "\n";
  y += "acquisition: " + YAML::Dump(YAML::Node(s.plan.acquisition)) + "\n";
  y += "gp_R: " + HyperText(s.plan.hyper_R) + "\n";
  y += "gp_J: " + HyperText(s.plan.hyper_J) + "\n";
  y += "observations:" + std::string(s.observations.empty() ? " []" : "") + "\n";
  for (const Observation& o : s.observations) {
    y += "  - {id: " + o.id + ", round: " + std::to_string(o.round) +
         ", ok: " + (o.ok ? "true" : "false") + ", J: " + FormatNumber(o.J) +
         ", R: " + FormatNumber(o.R) + ", values: " + ValuesText(t, o.values) + "}\n";
  }
  y += "candidates:\n";
  for (const Candidate& c : s.plan.candidates) {
    y += "  - {id: " + c.id + ", acquisition: " + FormatNumber(c.acquisition) +
         ", mean_J: " + FormatNumber(c.mean_J) + ", mean_R: " + FormatNumber(c.mean_R) +
         ", p_feasible: " + FormatNumber(c.p_feasible) + ", values: " + ValuesText(t, c.values) +
         "}\n";
  }
  return y;
}

RoundState ParseState(const std::string& text, const std::string& file, const Template& expected) {
  const YAML::Node root = ParseYaml(text, file);
  CheckKeys(root, file,
            {"template", "template_hash", "target", "round", "acquisition", "gp_R", "gp_J",
             "observations", "candidates"},
            {});
  RoundState s;
  s.template_name = ReadString(root["template"], file, "template");
  s.template_hash = ReadString(root["template_hash"], file, "template_hash");
  if (s.template_name != expected.name || s.template_hash != expected.hash) {
    FailAt(file, root["template"],
           "this state is from template " + s.template_name + " (" + s.template_hash +
               "), but the run's template is " + expected.name + " (" + expected.hash + ", " +
               expected.file + "); a state file of another template cannot be resumed");
  }
  s.target = ReadDouble(root["target"], file, "target");
  s.round = static_cast<int>(ReadInt(root["round"], file, "round", 0, 100000));
  s.plan.acquisition = ReadString(root["acquisition"], file, "acquisition");
  for (const char* key : {"gp_R", "gp_J"}) {
    CheckKeys(root[key], file, {"length", "noise", "log_marginal"}, {}, key);
    GpHyper& h = std::string(key) == "gp_R" ? s.plan.hyper_R : s.plan.hyper_J;
    h.length = ReadDouble(root[key]["length"], file, "length");
    h.noise = ReadDouble(root[key]["noise"], file, "noise");
    h.log_marginal = ReadDouble(root[key]["log_marginal"], file, "log_marginal");
  }
  RequireSequence(root["observations"], file, "observations");
  for (const auto& n : root["observations"]) {
    CheckKeys(n, file, {"id", "round", "ok", "J", "R", "values"}, {}, "observations");
    Observation o;
    o.id = ReadString(n["id"], file, "id");
    o.round = static_cast<int>(ReadInt(n["round"], file, "round", 0, 100000));
    o.ok = ReadBool(n["ok"], file, "ok");
    o.J = ReadDouble(n["J"], file, "J");
    o.R = ReadDouble(n["R"], file, "R");
    o.values = ReadValues(n["values"], file, expected);
    s.observations.push_back(o);
  }
  RequireSequence(root["candidates"], file, "candidates");
  for (const auto& n : root["candidates"]) {
    CheckKeys(n, file, {"id", "acquisition", "mean_J", "mean_R", "p_feasible", "values"}, {},
              "candidates");
    Candidate c;
    c.id = ReadString(n["id"], file, "id");
    c.acquisition = ReadDouble(n["acquisition"], file, "acquisition");
    c.mean_J = ReadDouble(n["mean_J"], file, "mean_J");
    c.mean_R = ReadDouble(n["mean_R"], file, "mean_R");
    c.p_feasible = ReadDouble(n["p_feasible"], file, "p_feasible");
    c.values = ReadValues(n["values"], file, expected);
    s.plan.candidates.push_back(c);
  }
  return s;
}

JobSpec RoundSpec(const StageContext& c) {
  JobSpec s = stage_util::GenerationJob(c, "select");
  s.outputs = {c.tree.plan(c.generation), StateFile(c.tree, c.generation)};
  // the settings by value: more rounds asked later do not redo the earlier ones.
  s.inputs = {TemplateCopy(c.tree)};
  for (int r = 0; r < c.generation; ++r) {
    s.inputs.push_back(StateFile(c.tree, r));
    s.inputs.push_back(c.tree.plan(r));
    for (const PlanEntry& e : LoadPlan(*c.fs, c.tree, r).designs) {
      const fs::path dir = c.tree.design(r, e.id);
      s.inputs.push_back(dir / "validation.txt");
      s.digested.push_back(stage_util::MetricsInput(dir / "metrics.h5"));
      s.upstream.push_back(RunTree::Record(dir, "evaluate"));
    }
  }
  // the optimiser reads failures too: an earlier candidate that failed is an observation.
  s.needs_ok_upstream = false;
  s.config = {{"target", FormatNumber(c.config->target)},
              {"seed", std::to_string(c.config->seed)},
              {"round", std::to_string(c.generation)},
              {"bo.per_round", std::to_string(RunSettings(c).per_round)}};
  return s;
}

BodyResult PlanRound(const StageContext& c) {
  const Template t = RunTemplate(c);
  const BoSettings settings = RunSettings(c);
  RoundState state;
  state.template_name = t.name;
  state.template_hash = t.hash;
  state.target = c.config->target;
  state.round = c.generation;
  for (int r = 0; r < c.generation; ++r) {
    const fs::path file = StateFile(c.tree, r);
    const RoundState earlier = ParseState(c.fs->Read(file), file.string(), t);
    for (const Candidate& cand : earlier.plan.candidates) {
      PlanEntry e;
      e.id = cand.id;
      e.objective = "bo";
      const DesignResult result = LoadDesignResult(*c.fs, c.tree, e, r);
      Observation o;
      o.id = cand.id;
      o.round = r;
      o.values = cand.values;
      o.ok = result.status == "ok" && result.metrics.has_value();
      if (o.ok) {
        const jobs::Candidate ranked = ToCandidate(result);
        o.J = ranked.J;
        o.R = ranked.R;
      }
      state.observations.push_back(o);
    }
  }
  state.plan = ProposeRound(t, state.observations, c.config->target, c.generation,
                            settings.per_round, c.config->seed);
  GenerationPlan plan;
  plan.generation = c.generation;
  plan.variant = "bo";
  plan.seed = c.config->seed;
  for (const Candidate& cand : state.plan.candidates) {
    PlanEntry e;
    e.id = cand.id;
    e.objective = "bo";
    plan.designs.push_back(e);
  }
  c.fs->Write(StateFile(c.tree, c.generation), SaveState(state, t));
  c.fs->Write(c.tree.plan(c.generation), SavePlan(plan));
  return {};
}

void ProposeCandidate(const StageContext& c, std::vector<fs::path>* inputs) {
  inputs->push_back(c.tree.plan(c.generation));
  inputs->push_back(StateFile(c.tree, c.generation));
  inputs->push_back(TemplateCopy(c.tree));
}

BodyResult WriteCandidate(const StageContext& c) {
  const Template t = RunTemplate(c);
  const fs::path file = StateFile(c.tree, c.generation);
  const RoundState state = ParseState(c.fs->Read(file), file.string(), t);
  const fs::path dir = c.tree.design(c.generation, c.design);
  for (const Candidate& cand : state.plan.candidates) {
    if (cand.id != c.design) continue;
    const std::string yaml = t.Instantiate(cand.values, cand.id, file.string());
    const std::string centre = t.Instantiate(t.Centre(), t.name + "_centre", t.file);
    c.fs->MakeDirs(dir / "proposal");
    c.fs->Write(dir / "proposal" / "diff.patch",
                UnifiedDiff(centre, yaml, t.name + " centre", c.design + "/design.yaml"));
    c.fs->Write(dir / "proposal" / "bo.md",
                "BO-MSC template " + t.name + ", round " + std::to_string(c.generation) + " (" +
                    state.plan.acquisition + "): " + DescribeValues(t, cand.values) +
                    "\nacquisition " + FormatNumber(cand.acquisition) + ", predicted J " +
                    FormatNumber(cand.mean_J) + ", R " + FormatNumber(cand.mean_R) +
                    ", P(J >= target) " + FormatNumber(cand.p_feasible) + "\n");
    c.fs->Write(dir / "design.yaml", yaml);
    return {};
  }
  throw Error(file.string() + ": no candidate '" + c.design + "' in round " +
              std::to_string(c.generation));
}

std::vector<double> BestFeasibleCurve(const std::vector<DesignResult>& designs, double target) {
  std::vector<double> curve;
  double best = std::numeric_limits<double>::infinity();
  for (const DesignResult& r : designs) {
    if (r.status == "ok" && r.metrics && Feasible(ToCandidate(r), target)) {
      best = std::min(best, r.metrics->R_per_step_mean);
    }
    curve.push_back(best);
  }
  return curve;
}

namespace {

class BoPlanner : public RoundPlanner {
 public:
  JobSpec PlanSpec(const StageContext& c) const override { return RoundSpec(c); }
  BodyResult Plan(const StageContext& c) const override { return PlanRound(c); }
  void CandidateInputs(const StageContext& c, std::vector<fs::path>* inputs) const override {
    ProposeCandidate(c, inputs);
  }
  BodyResult WriteCandidate(const StageContext& c) const override { return bo::WriteCandidate(c); }
};

}  // namespace

const RoundPlanner& Planner() {
  static const BoPlanner planner;
  return planner;
}

}  // namespace lemca::jobs::bo
