// synthesize: MSC-PPO training (engine/rl) of one design into checkpoint.h5 and train.h5.
// Training writes into a scratch folder first and its files are renamed into the design
// folder, so a design folder never holds a half-trained checkpoint.
#include "engine/rl/synthesize.h"

#include <system_error>

#include "engine/core/check.h"
#include "engine/core/yaml_io.h"
#include "jobs/stages/stages.h"

namespace lemca::jobs {
namespace {

class Synthesize : public Stage {
 public:
  std::string_view name() const override { return "synthesize"; }
  bool per_design() const override { return true; }
  bool heavy() const override { return true; }

  JobSpec Spec(const StageContext& c) const override {
    const fs::path dir = c.tree.design(c.generation, c.design);
    const RunConfig& rc = *c.config;
    JobSpec s = stage_util::DesignJob(c, "synthesize");
    s.inputs = {dir / "design.yaml", BudgetFile(rc)};
    s.upstream = {RunTree::Record(dir, "validate")};
    s.outputs = {dir / "checkpoint.h5", dir / "train.h5"};
    s.scratch = {dir / ".lemca" / "synthesize.tmp"};
    s.config = {{"budget", rc.budget},
                {"synthesis.seeds", std::to_string(rc.synthesis_seeds)},
                {"seed", std::to_string(rc.seed)},
                {"cost_structure", rc.cost_structure}};
    return s;
  }

  BodyResult Run(const StageContext& c) const override {
    const fs::path dir = c.tree.design(c.generation, c.design);
    const fs::path tmp = dir / ".lemca" / "synthesize.tmp";
    c.fs->Remove(tmp);
    c.fs->MakeDirs(tmp);
    rl::SynthesisOptions options;
    options.budget = c.config->budget;
    options.seeds = c.config->synthesis_seeds;
    options.seed = c.config->seed;
    options.cost_structure = c.config->cost_structure;
    options.quiet = c.quiet;
    try {
      rl::Synthesize(dir / "design.yaml", options, tmp);
    } catch (const Error& e) {
      c.fs->Remove(tmp);
      return {Outcome::kFailed, e.what()};
    }
    // publish: same-filesystem renames, train log first, checkpoint last.
    for (const char* file : {"train.h5", "checkpoint.h5"}) {
      std::error_code ec;
      fs::rename(tmp / file, dir / file, ec);
      if (ec)
        throw Error((tmp / file).string() + ": cannot move into " + dir.string() + ": " +
                    ec.message());
    }
    c.fs->Remove(tmp);
    return {};
  }
};

}  // namespace

const Stage& SynthesizeStage() {
  static const Synthesize stage;
  return stage;
}

}  // namespace lemca::jobs
