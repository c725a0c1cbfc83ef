// select: gen 0 lists the seed designs; gen g >= 1 plans the offspring from the previous
// population (feasible-first tournaments, or the variant's parent rule). A run with a round
// planner (a BO-MSC run, jobs/bo/bo_run.h) has the planner plan each round instead.
#include <algorithm>
#include <cctype>

#include "engine/core/check.h"
#include "engine/core/yaml_io.h"
#include "jobs/stages/stages.h"
#include "tasks/task_registry.h"

namespace lemca::jobs {
namespace {

// a seed's id: its file stem, with anything but [A-Za-z0-9._-] replaced by '_'.
std::string SeedId(const fs::path& file) {
  std::string id = file.stem().string();
  for (char& ch : id) {
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '_' && ch != '-')
      ch = '_';
  }
  return id;
}

class Select : public Stage {
 public:
  std::string_view name() const override { return "select"; }
  bool per_design() const override { return false; }

  JobSpec Spec(const StageContext& c) const override {
    if (c.planner != nullptr) return c.planner->PlanSpec(c);
    JobSpec s = stage_util::GenerationJob(c, "select");
    s.outputs = {c.tree.plan(c.generation)};
    const RunConfig& rc = *c.config;
    if (c.generation == 0) {
      for (const auto& f : SeedFiles(rc)) s.inputs.push_back(f);
      s.config = {{"task", rc.task}};
      return s;
    }
    s.inputs = {c.tree.population(c.generation - 1)};
    s.upstream = {RunTree::Record(c.tree.gen(c.generation - 1), "survive")};
    s.config = {{"variant", rc.variant},
                {"seed", std::to_string(rc.seed)},
                {"target", FormatNumber(rc.target)},
                {"ga.offspring", std::to_string(rc.ga.offspring)},
                {"ga.tournament", std::to_string(rc.ga.tournament)},
                {"ga.inspirations", std::to_string(rc.ga.inspirations)},
                {"ga.explore", FormatNumber(rc.ga.explore)}};
    return s;
  }

  BodyResult Run(const StageContext& c) const override {
    if (c.planner != nullptr) return c.planner->Plan(c);
    GenerationPlan plan;
    plan.generation = c.generation;
    plan.variant = c.config->variant;
    plan.seed = c.config->seed;
    if (c.generation == 0) {
      const fs::path task_dir = TaskDir(c.config->task);
      std::vector<std::string> ids;
      for (const auto& f : SeedFiles(*c.config)) {
        PlanEntry e;
        e.id = SeedId(f);
        if (std::find(ids.begin(), ids.end(), e.id) != ids.end()) {
          throw Error(f.string() + ": two seed designs have the id '" + e.id + "'");
        }
        ids.push_back(e.id);
        e.seed = f.lexically_relative(task_dir).generic_string();
        e.objective = "seed";
        plan.designs.push_back(e);
      }
    } else {
      const fs::path pop_path = c.tree.population(c.generation - 1);
      const Population pop = ParsePopulation(c.fs->Read(pop_path), pop_path.string());
      // the newest evaluated design: every evaluated offspring enters the population.
      std::optional<Candidate> latest;
      for (const Candidate& d : pop.designs) {
        if (!latest || d.generation > latest->generation ||
            (d.generation == latest->generation && d.id > latest->id)) {
          latest = d;
        }
      }
      for (const OffspringPlan& o :
           PlanOffspring(*c.config, c.generation, pop.designs, pop.designs, latest)) {
        plan.designs.push_back({o.id, "", o.parent, o.inspirations, o.objective});
      }
    }
    c.fs->Write(c.tree.plan(c.generation), SavePlan(plan));
    return {};
  }
};

}  // namespace

const Stage& SelectStage() {
  static const Select stage;
  return stage;
}

}  // namespace lemca::jobs
