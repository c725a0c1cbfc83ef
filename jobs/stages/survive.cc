// survive: the ranked population the next generation selects from (population.yaml).
#include "engine/core/yaml_io.h"
#include "jobs/stages/stages.h"

namespace lemca::jobs {
namespace {

using stage_util::DesignFiles;

class SurviveStep : public Stage {
 public:
  std::string_view name() const override { return "survive"; }
  bool per_design() const override { return false; }

  JobSpec Spec(const StageContext& c) const override {
    JobSpec s = stage_util::GenerationJob(c, "survive");
    s.upstream = {RunTree::Record(c.tree.gen(c.generation), "summarize")};
    for (const auto& f : DesignFiles(c, "metrics.h5"))
      s.digested.push_back(stage_util::MetricsInput(f));
    if (c.generation > 0) {
      s.inputs.push_back(c.tree.population(c.generation - 1));
      s.upstream.push_back(RunTree::Record(c.tree.gen(c.generation - 1), "survive"));
    }
    s.outputs = {c.tree.population(c.generation)};
    s.config = {{"target", FormatNumber(c.config->target)},
                {"ga.population", std::to_string(c.config->ga.population)},
                {"ga.offspring", std::to_string(c.config->ga.offspring)}};
    return s;
  }

  BodyResult Run(const StageContext& c) const override {
    std::vector<Candidate> evaluated;
    for (const PlanEntry& e : LoadPlan(*c.fs, c.tree, c.generation).designs) {
      const DesignResult r = LoadDesignResult(*c.fs, c.tree, e, c.generation);
      if (r.status == "ok") evaluated.push_back(ToCandidate(r));
    }
    Population pop;
    pop.generation = c.generation;
    pop.target = c.config->target;
    if (c.generation == 0) {
      pop.designs = Ranked(evaluated, c.config->target);
      if (pop.designs.size() > static_cast<size_t>(c.config->ga.population)) {
        pop.designs.resize(c.config->ga.population);
      }
    } else {
      const fs::path prev = c.tree.population(c.generation - 1);
      const Population previous = ParsePopulation(c.fs->Read(prev), prev.string());
      pop.designs = jobs::Survive(*c.config, previous.designs, evaluated);
    }
    c.fs->Write(c.tree.population(c.generation), SavePopulation(pop));
    return {};
  }
};

}  // namespace

const Stage& SurviveStage() {
  static const SurviveStep stage;
  return stage;
}

}  // namespace lemca::jobs
