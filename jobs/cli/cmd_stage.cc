// lemca stage NAME --run DIR --gen G [--design ID]: reruns one stage from its artifacts,
// even when its fingerprint says it is done (--if-stale: only when it is not). A
// per-design stage without --design runs for every design of the generation.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>

#include "engine/core/check.h"
#include "engine/core/spellcheck.h"
#include "jobs/bo/bo_run.h"
#include "jobs/cli/command.h"
#include "jobs/generation.h"
#include "jobs/scheduler/file_lock.h"
#include "jobs/search/designer.h"
#include "jobs/search/llm_usage.h"
#include "jobs/stages/stage.h"
#include "tasks/task_registry.h"

namespace lemca::cli {
namespace {

struct StageArgs {
  std::string name;
  std::string run;
  int gen = 0;
  std::string design;
  bool if_stale = false;
  bool quiet = false;
  bool as_job = false;  // run by a generation's executor, which holds the driver lock
};

int RunStage(const StageArgs& a) {
  jobs::RealFileSystem fs;
  const jobs::RunTree tree(a.run);
  // an unknown stage and a folder that is not a run are refused before anything is written.
  const jobs::Stage& stage = jobs::GetStage(a.name);
  const jobs::RunConfig config = jobs::LoadFrozenConfig(fs, tree);
  // run by hand, a stage keeps a running generation off the run (and waits for none).
  std::optional<jobs::FileLock> driver;
  if (!a.as_job) {
    driver.emplace(tree.run() / ".lemca" / "driver.lock", "run " + tree.run().string(),
                   /*wait_s=*/1.0);
  }
  std::unique_ptr<jobs::Designer> designer;
  if (stage.name() == "propose" || stage.name() == "summarize") {
    designer = jobs::MakeDesigner(config, nullptr, tree.run());
  }
  jobs::StageContext base;
  base.tree = tree;
  base.config = &config;
  base.task = &GetTaskInfo(config.task);
  base.generation = a.gen;
  base.fs = &fs;
  base.designer = designer.get();
  base.quiet = a.quiet;
  if (jobs::bo::IsBoRun(fs, tree)) base.planner = &jobs::bo::Planner();

  std::vector<std::string> designs = {""};
  if (stage.per_design()) {
    std::vector<std::string> ids;
    for (const auto& e : jobs::LoadPlan(fs, tree, a.gen).designs) ids.push_back(e.id);
    designs = ids;
    if (!a.design.empty()) {
      if (std::find(ids.begin(), ids.end(), a.design) == ids.end()) {
        throw Error(tree.plan(a.gen).string() + ": " + UnknownName("design", a.design, ids));
      }
      designs = {a.design};
    }
  } else if (!a.design.empty()) {
    throw Error("stage " + a.name + " is per generation; it takes no --design");
  }
  // the generation's and the run's LLM usage are rewritten with what this stage spent, also
  // when it stopped (an endpoint failure, the budget cap).
  const bool llm = designer && designer->kind() == "llm";
  int failed = 0;
  try {
    for (const std::string& id : designs) {
      jobs::StageContext ctx = base;
      ctx.design = id;
      const jobs::JobSpec spec = stage.Spec(ctx);
      const jobs::FileLock lock(spec.record.parent_path() / "lock", spec.Label(),
                                /*wait_s=*/30.0);
      const jobs::JobRun run = jobs::RunJob(
          &fs, spec, [&]() { return stage.Run(ctx); }, /*force=*/!a.if_stale);
      std::cout << spec.Label() << ": " << (run.ran ? "" : "fresh, ")
                << jobs::OutcomeName(run.record.outcome)
                << (run.record.message.empty() ? "" : " (" + run.record.message + ")") << "\n";
      if (run.record.outcome == jobs::Outcome::kFailed) ++failed;
    }
  } catch (const Error&) {
    if (llm) jobs::WriteUsageTotals(tree, a.gen, true);
    throw;
  }
  if (llm) jobs::WriteUsageTotals(tree, a.gen, true);
  // a failed stage is an error of the command (exit 2), except for an executor's job, which
  // is judged by the record it left.
  if (failed > 0 && !a.as_job) {
    std::cerr << "lemca: stage " << a.name << " failed for " << failed
              << (failed == 1 ? " job" : " jobs") << "\n";
    return 2;
  }
  return 0;
}

const Registrar kStage(
    "stage", "rerun one stage of a generation from its artifacts", [](CLI::App* sub) {
      auto args = std::make_shared<StageArgs>();
      sub->add_option("NAME", args->name,
                      "select | propose | validate | synthesize | evaluate | summarize | survive")
          ->required();
      sub->add_option("--run", args->run, "run folder, e.g. artifacts/default")
          ->required()
          ->transform(AbsoluteFolder);
      sub->add_option("--gen", args->gen, "generation")->required()->check(CLI::NonNegativeNumber);
      sub->add_option("--design", args->design, "design id (per-design stages)");
      sub->add_flag("--if-stale", args->if_stale, "skip when the stage's fingerprint matches");
      sub->add_flag("--quiet", args->quiet, "no training progress on stderr");
      sub->add_flag("--as-job", args->as_job,
                    "run as a job of a generation: exit 0 once the outcome is recorded, and "
                    "take no driver lock (the generation holds it)");
      return [args]() { return RunStage(*args); };
    });

}  // namespace
}  // namespace lemca::cli
