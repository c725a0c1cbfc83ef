// RunBo: the BO-MSC driver. Freezes the run config (target and budget as asked), the BO
// settings and the template's text; then per round the select job (the optimiser) here and
// propose -> validate -> synthesize -> evaluate per candidate on the run's executor.
#include <cmath>

#include "engine/core/check.h"
#include "engine/core/data_dirs.h"
#include "engine/core/text.h"
#include "engine/core/yaml_io.h"
#include "jobs/bo/bo_run.h"
#include "jobs/generation.h"
#include "jobs/scheduler/file_lock.h"
#include "jobs/scheduler/progress.h"
#include "tasks/task_registry.h"

namespace lemca::jobs::bo {
namespace {

fs::path FrozenCopy(const RunTree& tree) { return tree.run() / ".lemca" / "run.frozen.yaml"; }

// the run config: frozen at the first use with the asked target and budget; later uses
// must ask for the same.
RunConfig ResolveConfig(FileSystem* fs, const RunTree& tree, const BoOptions& o) {
  if (fs->IsFile(tree.run_yaml())) {
    RunConfig frozen = LoadFrozenConfig(*fs, tree);
    std::string diffs;
    if (frozen.target != o.target) {
      diffs += "\n  target: " + FormatNumber(frozen.target) +
               " (frozen) != " + FormatNumber(o.target) + " (given)";
    }
    const std::string frozen_budget = SynthesizerSetting(frozen, "budget").value_or("");
    if (!o.budget.empty() && frozen_budget != o.budget) {
      diffs += "\n  budget: " + frozen_budget + " (frozen) != " + o.budget + " (given)";
    }
    if (!diffs.empty()) {
      throw Error(tree.run_yaml().string() + ": this BO run was started with other settings:" +
                  diffs + "\nuse a new --out folder, or give the run's settings to continue it");
    }
    if (!fs->IsFile(FrozenCopy(tree))) fs->Write(FrozenCopy(tree), fs->Read(tree.run_yaml()));
    return frozen;
  }
  RunConfig config = LoadRunConfig(o.config_file ? *o.config_file : DefaultConfigFile(tree.run()));
  config.target = o.target;
  if (!o.budget.empty()) SetSynthesizerSetting(&config, "budget", o.budget, "lemca bo --budget");
  config.designer = "offline";  // no designer proposes here; summarize does not run
  const std::string text = SaveRunConfig(config);
  ParseRunConfig(text, tree.run_yaml().string());  // the budget file exists, the task knows it
  fs->Write(FrozenCopy(tree), text);
  fs->Write(tree.run_yaml(), text);
  return config;
}

// bo.yaml and bo_template.yaml: frozen at the first use. More rounds may be asked later;
// another template or batch size is refused, and so is a template file edited since.
Template ResolveTemplate(FileSystem* fs, const RunTree& tree, const BoOptions& o,
                         const RunConfig& config) {
  const fs::path file = ResolveTemplateFile(config.task, o.template_name);
  if (fs->IsFile(SettingsFile(tree))) {
    const BoSettings s = ParseSettings(fs->Read(SettingsFile(tree)), SettingsFile(tree).string());
    if (s.template_name != o.template_name || s.per_round != o.per_round) {
      throw Error(SettingsFile(tree).string() + ": this BO run uses template " + s.template_name +
                  " with " + std::to_string(s.per_round) + " candidates per round; asked for " +
                  o.template_name + " with " + std::to_string(o.per_round) +
                  " (use a new --out folder for another template)");
    }
    const Template frozen = LoadTemplate(TemplateCopy(tree));
    if (fs->IsFile(file) && fs->Read(file) != fs->Read(TemplateCopy(tree))) {
      throw Error(file.string() + ": the template changed since this run started (its copy: " +
                  TemplateCopy(tree).string() + "); use a new --out folder for the new template");
    }
    if (s.rounds != o.rounds) {
      BoSettings more = s;
      more.rounds = o.rounds;
      fs->Write(SettingsFile(tree), SaveSettings(more));
    }
    return frozen;
  }
  const Template t = LoadTemplate(file);  // a bad template: nothing is frozen
  if (t.task != config.task) {
    throw Error(file.string() + ": template is for task '" + t.task + "' but the run is for '" +
                config.task + "'");
  }
  fs->Write(TemplateCopy(tree), fs->Read(file));
  fs->Write(SettingsFile(tree), SaveSettings({o.template_name, o.rounds, o.per_round}));
  return t;
}

using text::Fixed;

}  // namespace

std::vector<GenerationOutcome> RunBo(const BoOptions& o) {
  LEMCA_CHECK(o.rounds >= 1 && o.per_round >= 1, "lemca bo: --rounds and --per-round must be >= 1");
  RealFileSystem fs;
  const RunTree tree(o.run_dir);
  if (o.config_file) LoadRunConfig(*o.config_file);  // a bad config: no folder made
  fs.MakeDirs(tree.run());
  const FileLock lock(tree.run() / ".lemca" / "driver.lock", "run " + tree.run().string(),
                      /*wait_s=*/1.0);
  if (fs.IsFile(tree.run_yaml()) && !IsBoRun(fs, tree)) {
    throw Error(tree.run().string() + ": a GA run (no bo.yaml); give lemca bo a new --out folder");
  }
  RunConfig config = ResolveConfig(&fs, tree, o);
  const Template t = ResolveTemplate(&fs, tree, o, config);
  if (!o.executor.empty()) config.executor.kind = o.executor;
  LEMCA_CHECK(config.executor.kind == "local" || config.executor.kind == "slurm",
              "unknown executor '" + config.executor.kind + "' (local or slurm)");

  Progress progress(o.progress);
  progress.Note(DescribeDataDirs());
  progress.Note("bo run " + tree.run().string() + ": template " + t.name + " (" +
                std::to_string(t.dims()) + " parameters), " + config.task + " [" +
                config.cost_structure + "], target J >= " + FormatNumber(config.target) +
                ", budget " + SynthesizerSetting(config, "budget").value_or("-") + ", rounds 0.." +
                std::to_string(o.rounds - 1) + " x " + std::to_string(o.per_round) + ", executor " +
                config.executor.kind);
  std::vector<DesignResult> all;
  RoundSource source;
  source.noun = "bo round";
  // select is the optimiser on a BO run: its plan names the round's candidates.
  source.planner = &Planner();
  source.finished = [&](const GenerationOutcome& outcome) {
    const int r = outcome.generation;
    if (outcome.designs.empty()) {
      progress.Note("bo round " + std::to_string(r) + ": the template's space is exhausted (" +
                    std::to_string(all.size()) + " points, all evaluated); stopping");
      return false;
    }
    all.insert(all.end(), outcome.designs.begin(), outcome.designs.end());
    const double best = BestFeasibleCurve(all, config.target).back();
    progress.Note("bo round " + std::to_string(r) + " (" + Fixed(outcome.wall_s, 1) + " s), " +
                  std::to_string(all.size()) + " evaluations, best feasible R/step " +
                  (std::isfinite(best) ? FormatNumber(best) : std::string("none yet")) + ":\n" +
                  SummaryTable(outcome.designs, config.target));
    // a round that came short, or one that tried the last point: nothing is left to try.
    const size_t points = t.Points(kExhaustiblePoints).size();
    if (static_cast<int>(outcome.designs.size()) < o.per_round || all.size() == points) {
      progress.Note("bo: the template's space is exhausted after round " + std::to_string(r) +
                    " (" + std::to_string(all.size()) + " points, all evaluated); stopping");
      return false;
    }
    return true;
  };
  return RunRounds(&fs, tree, config, &progress, o.rounds - 1, o.lemca_binary, source);
}

}  // namespace lemca::jobs::bo
