#include "jobs/search/plan_io.h"

#include <yaml-cpp/yaml.h>

#include "engine/core/check.h"
#include "engine/core/yaml_io.h"

namespace lemca::jobs {
namespace {

std::string Quote(const std::string& s) { return YAML::Dump(YAML::Node(s)); }

std::string CandidateText(const Candidate& c) {
  std::string s = "{id: " + Quote(c.id) + ", generation: " + std::to_string(c.generation) +
                  ", J: " + FormatNumber(c.J) + ", R: " + FormatNumber(c.R);
  if (c.success_rate) s += ", success_rate: " + FormatNumber(*c.success_rate);
  return s + "}";
}

Candidate ReadCandidate(const YAML::Node& node, const std::string& path) {
  CheckKeys(node, path, {"id", "generation", "J", "R"}, {"success_rate", "feasible", "rank"});
  Candidate c;
  c.id = ReadString(node["id"], path, "id");
  c.generation = static_cast<int>(ReadInt(node["generation"], path, "generation", 0, 100000));
  c.J = ReadDouble(node["J"], path, "J");
  c.R = ReadDouble(node["R"], path, "R");
  if (node["success_rate"]) c.success_rate = ReadDouble(node["success_rate"], path, "success_rate");
  return c;
}

const YamlLimits kLimits{1 << 22, 16, 1 << 20};

}  // namespace

std::string SavePlan(const GenerationPlan& plan) {
  std::string y = "# what each design of this generation is made from (stage select).\n";
  y += "generation: " + std::to_string(plan.generation) + "\n";
  y += "variant: " + Quote(plan.variant) + "\n";
  y += "seed: " + std::to_string(plan.seed) + "\n";
  y += "designs:\n";
  for (const PlanEntry& e : plan.designs) {
    y += "  - id: " + Quote(e.id) + "\n";
    y += "    objective: " + e.objective + "\n";
    if (!e.seed.empty()) y += "    seed: " + Quote(e.seed) + "\n";
    if (e.objective != "seed" && e.objective != "bo") {
      y += "    parent: " + CandidateText(e.parent) + "\n";
      y += "    inspirations:";
      if (e.inspirations.empty()) y += " []";
      y += "\n";
      for (const Candidate& c : e.inspirations) y += "      - " + CandidateText(c) + "\n";
    }
  }
  return y;
}

GenerationPlan ParsePlan(std::string_view text, const std::string& path) {
  const YAML::Node root = ParseYaml(text, path, kLimits);
  CheckKeys(root, path, {"generation", "variant", "seed", "designs"}, {});
  GenerationPlan plan;
  plan.generation = static_cast<int>(ReadInt(root["generation"], path, "generation", 0, 100000));
  plan.variant = ReadString(root["variant"], path, "variant");
  plan.seed = static_cast<uint64_t>(ReadInt(root["seed"], path, "seed", 0));
  RequireSequence(root["designs"], path, "designs");
  for (const auto& d : root["designs"]) {
    CheckKeys(d, path, {"id", "objective"}, {"seed", "parent", "inspirations"}, "designs");
    PlanEntry e;
    e.id = ReadString(d["id"], path, "id");
    e.objective = ReadString(d["objective"], path, "objective");
    if (d["seed"]) e.seed = ReadString(d["seed"], path, "seed");
    if (d["parent"]) e.parent = ReadCandidate(d["parent"], path);
    if (d["inspirations"]) {
      RequireSequence(d["inspirations"], path, "inspirations");
      for (const auto& c : d["inspirations"]) e.inspirations.push_back(ReadCandidate(c, path));
    }
    // a BO-MSC candidate (objective bo) is made from its round's bo_state.yaml instead.
    if (e.objective != "bo" && (e.objective == "seed" ? e.seed.empty() : !d["parent"])) {
      FailAt(
          path, d,
          "designs: entry '" + e.id + "' needs " + (e.objective == "seed" ? "a seed" : "a parent"));
    }
    plan.designs.push_back(std::move(e));
  }
  return plan;
}

std::string SavePopulation(const Population& p) {
  std::string y =
      "# surviving population after this generation, ranked by (max(target - J, 0), R).\n";
  y += "generation: " + std::to_string(p.generation) + "\n";
  y += "target: " + FormatNumber(p.target) + "\n";
  y += "designs:";
  if (p.designs.empty()) y += " []";
  y += "\n";
  for (size_t i = 0; i < p.designs.size(); ++i) {
    const Candidate& c = p.designs[i];
    std::string entry = CandidateText(c);
    entry.pop_back();
    y += "  - " + entry + ", feasible: " + (Feasible(c, p.target) ? "true" : "false") +
         ", rank: " + std::to_string(i + 1) + "}\n";
  }
  return y;
}

Population ParsePopulation(std::string_view text, const std::string& path) {
  const YAML::Node root = ParseYaml(text, path, kLimits);
  CheckKeys(root, path, {"generation", "target", "designs"}, {});
  Population p;
  p.generation = static_cast<int>(ReadInt(root["generation"], path, "generation", 0, 100000));
  p.target = ReadDouble(root["target"], path, "target");
  RequireSequence(root["designs"], path, "designs");
  for (const auto& d : root["designs"]) p.designs.push_back(ReadCandidate(d, path));
  return p;
}

}  // namespace lemca::jobs
