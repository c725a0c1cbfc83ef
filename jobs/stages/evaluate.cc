// evaluate: the synthesized controller of one design on fresh episodes into rollouts.h5 and
// metrics.h5 (both published atomically by engine/eval).
#include "engine/core/check.h"
#include "engine/core/environment_error.h"
#include "jobs/stages/stages.h"
#include "jobs/synthesis.h"

namespace lemca::jobs {
namespace {

class Evaluate : public Stage {
 public:
  std::string_view name() const override { return "evaluate"; }
  bool per_design() const override { return true; }
  bool heavy() const override { return true; }

  JobSpec Spec(const StageContext& c) const override {
    const fs::path dir = c.tree.design(c.generation, c.design);
    const RunConfig& rc = *c.config;
    JobSpec s = stage_util::DesignJob(c, "evaluate");
    s.inputs = {dir / SynthesizerOf(GetTask(rc.task)).outputs().back()};  // the controller
    s.upstream = {RunTree::Record(dir, "synthesize")};
    s.outputs = {dir / "metrics.h5", dir / "rollouts.h5"};
    s.config = {{"episodes", std::to_string(rc.eval_episodes)},
                {"evaluation.seed", std::to_string(rc.eval_seed)},
                {"cost_structure", rc.cost_structure}};
    // stopping early, the verdict depends on the target too (absent otherwise, so the
    // fingerprints of evaluations that run every episode stay as they were).
    if (rc.stop_early) {
      s.config.push_back({"evaluation.stop_early", StopEarlyText(rc)});
      s.config.push_back({"target", FormatNumber(rc.target)});
    }
    return s;
  }

  BodyResult Run(const StageContext& c) const override {
    const fs::path dir = c.tree.design(c.generation, c.design);
    eval::EvaluationOptions options;
    options.episodes = c.config->eval_episodes;
    options.seed = c.config->eval_seed;
    options.cost_structure = c.config->cost_structure;
    options.stop = c.config->stop_early;
    options.target = c.config->target;
    // only a property of the design is a verdict; an environment fault (disk full, I/O
    // error) stops the job unrecorded, so the next run retries it.
    try {
      // the run's synthesizer options: a controller it would not have made is refused.
      EvaluateDesign(dir, options, SynthesizerOptionsOf(*c.config).get());
    } catch (const EnvironmentError&) {
      throw;
    } catch (const Error& e) {
      // a failed re-evaluation leaves no metrics of an earlier run beside its record.
      for (const char* file : {"metrics.h5", "rollouts.h5"}) c.fs->Remove(dir / file);
      return {Outcome::kFailed, e.what()};
    }
    return {};
  }
};

}  // namespace

const Stage& EvaluateStage() {
  static const Evaluate stage;
  return stage;
}

}  // namespace lemca::jobs
