#include "jobs/generation.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <set>

#include "engine/core/check.h"
#include "engine/core/data_dirs.h"
#include "engine/core/text.h"
#include "engine/core/yaml_io.h"
#include "jobs/scheduler/executor.h"
#include "jobs/scheduler/file_lock.h"
#include "jobs/scheduler/progress.h"
#include "jobs/search/designer.h"
#include "jobs/search/llm_usage.h"
#include "jobs/search/selection.h"
#include "jobs/stages/stage.h"
#include "tasks/task_registry.h"

namespace lemca::jobs {
namespace {

using text::Fixed;

std::string Pad(const std::string& s, size_t width) {
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

size_t MetricWidth(const std::string& name) { return std::max<size_t>(13, name.size() + 2); }

// the jobs of one generation after select: four per design, then summarize and survive.
// the round's jobs: propose -> validate -> synthesize -> evaluate per design, then (the GA's
// generations) summarize -> survive.
std::vector<Job> BuildJobs(const StageContext& base, const GenerationPlan& plan,
                           const fs::path& lemca, int threads, bool generation_stages) {
  const fs::path run_abs = fs::absolute(base.tree.run());
  std::vector<Job> jobs;
  auto add = [&](const Stage& stage, const std::string& design, std::vector<int> deps) {
    StageContext ctx = base;
    ctx.design = design;
    Job j;
    j.spec = stage.Spec(ctx);
    j.deps = std::move(deps);
    const Stage* s = &stage;
    j.body = [s, ctx]() { return s->Run(ctx); };
    j.heavy = stage.heavy();
    j.command = {lemca.string()};
    for (const auto& a : StageArgs(j, run_abs)) j.command.push_back(a);
    j.env = {{"LEMCA_THREADS", std::to_string(threads)}};
    j.log = base.tree.logs(base.generation) /
            ((design.empty() ? std::string("generation") : design) + "." + j.spec.stage + ".log");
    jobs.push_back(std::move(j));
    return static_cast<int>(jobs.size()) - 1;
  };
  std::vector<int> evaluations, validations, syntheses;
  // single-chat: offspring k is proposed after k-1 (its conversation holds k-1's exchange).
  const bool chain = base.planner == nullptr && base.config->variant == "single-chat";
  int previous_propose = -1;
  for (const PlanEntry& e : plan.designs) {
    std::vector<int> propose_deps;
    if (chain && previous_propose >= 0) propose_deps.push_back(previous_propose);
    int prev = add(GetStage("propose"), e.id, propose_deps);
    previous_propose = prev;
    prev = add(GetStage("validate"), e.id, {prev});
    // a design is synthesized once every earlier one is validated, and after the training of
    // an earlier one that is the same controller, whose training it then reuses.
    std::vector<int> synth_deps = validations;
    synth_deps.push_back(prev);
    validations.push_back(prev);
    prev = add(GetStage("synthesize"), e.id, synth_deps);
    StageContext ctx = base;
    ctx.design = e.id;
    jobs[prev].late_deps = [ctx, earlier = syntheses, plan]() {
      std::vector<int> twins;
      for (size_t k = 0; k < earlier.size(); ++k) {
        if (SameControllerAs(ctx, plan.designs[k].id)) twins.push_back(earlier[k]);
      }
      return twins;
    };
    syntheses.push_back(prev);
    evaluations.push_back(add(GetStage("evaluate"), e.id, {prev}));
  }
  if (generation_stages) {
    const int summarize = add(GetStage("summarize"), "", evaluations);
    add(GetStage("survive"), "", {summarize});
  }
  return jobs;
}

}  // namespace

fs::path DefaultConfigFile(const fs::path& run_dir) {
  const TaskEntry& task = GetTask(kDefaultTask);
  const fs::path named = task.run_file(run_dir.filename().string());
  std::error_code ec;
  if (!run_dir.filename().empty() && fs::is_regular_file(named, ec)) return named;
  return task.run_file("default");
}

fs::path NamedRunConfig(const RunTree& tree) {
  const TaskEntry& task = GetTask(kDefaultTask);
  const std::string name = tree.run().filename().string();
  const fs::path file = task.run_file(name);
  std::error_code ec;
  if (!name.empty() && fs::is_regular_file(file, ec)) return file;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(file.parent_path(), ec)) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  throw Error(tree.run().string() +
              ": not a run folder yet, and no --config was given (make: CONFIG=FILE); a new run "
              "without one takes the config named after its folder, and there is no " +
              file.string() + " (there are: " + list + ")");
}

namespace {

// the copy of run.yaml taken when the run started: a hand edit of run.yaml is refused.
fs::path FrozenCopy(const RunTree& tree) { return tree.run() / ".lemca" / "run.frozen.yaml"; }

}  // namespace

RunConfig LoadFrozenConfig(const FileSystem& fs, const RunTree& tree) {
  if (!fs.IsFile(tree.run_yaml())) {
    throw Error(tree.run().string() +
                ": not a run folder (no run.yaml); start the run with "
                "`lemca generation --run " +
                tree.run().string() + " --gen 0`");
  }
  RunConfig config = ParseRunConfig(fs.Read(tree.run_yaml()), tree.run_yaml().string());
  // an edited run.yaml would silently recompute the run: refuse it as a conflicting
  // --config is refused (runs older than the copy take their run.yaml as it is).
  if (fs.IsFile(FrozenCopy(tree))) {
    const RunConfig started = ParseRunConfig(fs.Read(FrozenCopy(tree)), FrozenCopy(tree).string());
    const auto diffs = DiffRunConfigs(started, config);
    if (!diffs.empty()) {
      std::string msg = tree.run_yaml().string() +
                        ": edited since the run started; it differs from the config the run "
                        "was started with (" +
                        FrozenCopy(tree).string() + ") in:";
      for (const auto& d : diffs) msg += "\n  " + d;
      msg += "\nrestore it, or start a new --run folder for the new config";
      throw Error(msg);
    }
  }
  return config;
}

RunConfig ResolveRunConfig(FileSystem* fs, const RunTree& tree,
                           const std::optional<fs::path>& config_file) {
  if (fs->IsFile(tree.run_yaml())) {
    RunConfig frozen = LoadFrozenConfig(*fs, tree);
    if (config_file) {
      const RunConfig given = LoadRunConfig(*config_file);
      const auto diffs = DiffRunConfigs(frozen, given);
      if (!diffs.empty()) {
        std::string msg = tree.run_yaml().string() +
                          ": this run was started with another config; " + config_file->string() +
                          " differs in:";
        for (const auto& d : diffs) msg += "\n  " + d;
        msg += "\nuse a new --run folder for the new config, or drop --config to continue the run";
        throw Error(msg);
      }
      frozen.executor = given.executor;  // where work runs is not frozen
    }
    if (!fs->IsFile(FrozenCopy(tree))) fs->Write(FrozenCopy(tree), fs->Read(tree.run_yaml()));
    return frozen;
  }
  const fs::path file = config_file ? *config_file : NamedRunConfig(tree);
  if (!config_file) {
    std::fprintf(stderr,
                 "lemca: new run %s: config %s (named after the run folder; --config picks "
                 "another)\n",
                 tree.run().c_str(), file.c_str());
  }
  RunConfig config = LoadRunConfig(file);
  fs->Write(FrozenCopy(tree), SaveRunConfig(config));
  fs->Write(tree.run_yaml(), SaveRunConfig(config));
  return config;
}

std::unique_ptr<Executor> MakeExecutor(FileSystem* fs, const ExecutorParams& params,
                                       const fs::path& slurm_logs, Progress* progress) {
  if (params.kind == "slurm") {
    return std::make_unique<SlurmExecutor>(fs, params.slurm, slurm_logs, progress);
  }
  return std::make_unique<LocalExecutor>(fs, params.max_parallel, progress);
}

PlanRun RunPlan(const StageContext& base,
                const std::function<std::vector<Job>(const GenerationPlan&, int threads)>& build) {
  LEMCA_CHECK(base.progress != nullptr, "RunPlan needs the driver's progress");
  const int g = base.generation;
  const Stage& select = GetStage("select");
  RunJob(
      base.fs, select.Spec(base), [&]() { return select.Run(base); }, false);
  PlanRun out;
  out.plan = LoadPlan(*base.fs, base.tree, g);
  const std::unique_ptr<Executor> executor =
      MakeExecutor(base.fs, base.config->executor, base.tree.logs(g) / "slurm", base.progress);
  const int designs = static_cast<int>(out.plan.designs.size());
  base.progress->BeginGeneration(g, 2 * designs, executor->Parallelism(designs));
  out.errors = executor->Run(build(out.plan, executor->ThreadsPerJob(designs)));
  out.limit_reached = executor->limit_reached();
  return out;
}

std::string UnfinishedJobs(const std::string& what, const std::vector<std::string>& errors) {
  std::string msg = what + ": " + std::to_string(errors.size()) + " job(s) did not finish:";
  for (const auto& e : errors) msg += "\n  " + e;
  return msg;
}

std::string SummaryTable(const std::vector<DesignResult>& designs, double target) {
  // J is what selection ranks and the target is on (ToCandidate: clutter-nav's inv_cpt90,
  // else the mean return); the task's own metrics follow by name.
  std::set<std::string> metric_names;
  for (const DesignResult& r : designs) {
    if (r.status != "ok" || !r.metrics) continue;
    for (const auto& [name, value] : r.metrics->task_metrics) metric_names.insert(name);
  }
  std::string t = Pad("id", 22) + Pad("parent", 22) + Pad("J", 10);
  for (const std::string& name : metric_names) t += Pad(name, MetricWidth(name));
  t += Pad("R/step", 11) + Pad("feasible", 10) + "status\n";
  for (const DesignResult& r : designs) {
    const bool ok = r.status == "ok" && r.metrics;
    const bool feasible = ok && Feasible(ToCandidate(r), target);
    std::string status = r.status;
    if (!r.reason.empty()) status += ": " + r.reason.substr(0, r.reason.find('\n')).substr(0, 80);
    t += Pad(r.id, 22) + Pad(r.parent.empty() ? "-" : r.parent, 22) +
         Pad(ok ? Fixed(ToCandidate(r).J, 1) : "-", 10);
    for (const std::string& name : metric_names) {
      std::string cell = "-";
      if (ok) {
        const auto it = r.metrics->task_metrics.find(name);
        if (it != r.metrics->task_metrics.end()) cell = Fixed(it->second, 3);
      }
      t += Pad(cell, MetricWidth(name));
    }
    t += Pad(ok ? Fixed(r.metrics->R_per_step_mean, 5) : "-", 11) +
         Pad(ok ? (feasible ? "yes" : "no") : "-", 10) + status + "\n";
  }
  if (metric_names.count("inv_cpt90")) {
    t += "J is inv_cpt90 (1/cpt90, what the target is on); feasible also needs success_rate >= " +
         FormatNumber(kSuccessConstraint) + "\n";
  }
  return t;
}

std::vector<GenerationOutcome> RunGenerations(const DriverOptions& options) {
  RealFileSystem fs;
  RunTree tree(options.run_dir);
  // a bad config, or none for a new run: no folder made.
  if (options.config_file) LoadRunConfig(*options.config_file);
  if (!options.config_file && !fs.IsFile(tree.run_yaml())) NamedRunConfig(tree);
  fs.MakeDirs(tree.run());
  const FileLock lock(tree.run() / ".lemca" / "driver.lock", "run " + tree.run().string(),
                      /*wait_s=*/1.0);
  if (fs.IsFile(tree.run() / "bo.yaml")) {
    throw Error(tree.run().string() +
                ": a BO-MSC run (bo.yaml); continue it with `lemca bo --out " +
                tree.run().string() + " ...`");
  }
  RunConfig config = ResolveRunConfig(&fs, tree, options.config_file);
  if (!options.executor.empty()) config.executor.kind = options.executor;
  LEMCA_CHECK(config.executor.kind == "local" || config.executor.kind == "slurm",
              "unknown executor '" + config.executor.kind + "' (local or slurm)");
  const int last = options.generation >= 0 ? options.generation : config.generations;
  std::string announcement;
  std::unique_ptr<Designer> designer = MakeDesigner(config, &announcement, tree.run());

  Progress progress(options.progress);
  progress.Note(DescribeDataDirs());
  progress.Note(announcement);
  progress.Note("run " + tree.run().string() + ": " + config.task + " [" + config.cost_structure +
                "], target J >= " + FormatNumber(config.target) + ", budget " +
                SynthesizerSetting(config, "budget").value_or("-") + ", executor " +
                config.executor.kind + ", generations 0.." + std::to_string(last));

  RoundSource ga;
  ga.noun = "generation";
  ga.designer = designer.get();
  // what the designer's calls cost, also when some job stopped (a budget stop says so).
  ga.after_jobs = [&](int g) { WriteUsageTotals(tree, g, designer->kind() == "llm"); };
  ga.limit_note = [&] {
    return "the run's LLM usage budget is spent (" + DescribeUsage(RunUsage(tree)) + ", see " +
           (tree.run() / "usage.json").string() +
           "); raise LEMCA_LLM_BUDGET_TOKENS or LEMCA_LLM_BUDGET_USD and rerun the same "
           "command to resume (finished work is kept)";
  };
  ga.finished = [&](const GenerationOutcome& outcome) {
    // archive.h5 is derived: a deleted or edited one is remade from every summarized
    // generation, with no job rerun.
    if (const std::string note = RebuildArchive(fs, tree, config.target); !note.empty()) {
      progress.Note(note);
    }
    progress.Note("generation " + std::to_string(outcome.generation) + " (" +
                  Fixed(outcome.wall_s, 1) + " s):\n" +
                  SummaryTable(outcome.designs, config.target));
    return true;
  };
  return RunRounds(&fs, tree, config, &progress, last, options.lemca_binary, ga);
}

std::vector<GenerationOutcome> RunRounds(FileSystem* fs, const RunTree& tree,
                                         const RunConfig& config, Progress* progress, int last,
                                         const fs::path& lemca_binary, const RoundSource& source) {
  const TaskInfo& task = GetTaskInfo(config.task);
  std::vector<GenerationOutcome> outcomes;
  for (int g = 0; g <= last; ++g) {
    const auto start = std::chrono::steady_clock::now();
    StageContext base;
    base.tree = tree;
    base.config = &config;
    base.task = &task;
    base.fs = fs;
    base.progress = progress;
    base.generation = g;
    base.designer = source.designer;
    base.planner = source.planner;
    // select runs here: the plan names the designs every later job is about.
    const PlanRun done = RunPlan(base, [&](const GenerationPlan& plan, int threads) {
      return BuildJobs(base, plan, lemca_binary, threads, source.planner == nullptr);
    });
    if (source.after_jobs) source.after_jobs(g);
    if (!done.errors.empty()) {
      std::string msg = UnfinishedJobs(source.noun + " " + std::to_string(g), done.errors);
      if (done.limit_reached && source.limit_note) {
        msg += "\n" + source.limit_note();
      } else {
        msg += "\nrerun the same command to resume (finished work is kept)";
      }
      throw Error(msg);
    }
    GenerationOutcome outcome;
    outcome.generation = g;
    for (const PlanEntry& e : done.plan.designs) {
      outcome.designs.push_back(LoadDesignResult(*fs, tree, e, g));
    }
    outcome.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const bool go_on = source.finished(outcome);
    // an empty plan: the planner had nothing left to try.
    if (outcome.designs.empty()) break;
    outcomes.push_back(std::move(outcome));
    if (!go_on) break;
  }
  return outcomes;
}

}  // namespace lemca::jobs
