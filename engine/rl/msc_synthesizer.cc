#include "engine/rl/msc_synthesizer.h"

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/core/clock.h"
#include "engine/core/yaml_io.h"
#include "engine/design/design_yaml.h"
#include "engine/io/artifacts.h"
#include "engine/rl/msc_checkpoint.h"
#include "engine/rl/msc_controller.h"
#include "engine/rl/msc_options.h"
#include "engine/rl/trainer.h"

namespace lemca::rl {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string OracleDesignYaml(std::string_view task) {
  return "task: " + std::string(task) +
         "\nname: oracle\n"
         "rationale: |\n"
         "  Full-state reference controller: observes the privileged state, one mode, no\n"
         "  sensing cost. Its evaluation return is the task's J_oracle.\n"
         "modes:\n"
         "  full_state:\n"
         "    sensors: []\n";
}

}  // namespace

SynthesisResult MscSynthesizer::Synthesize(const TaskHandle& task, const Design& design,
                                           const SynthesisOptions& options,
                                           const fs::path& out_dir) const {
  const auto start = Clock::now();
  const double cpu_start = ProcessCpuSeconds();
  const TaskInfo& info = *task.info;
  const TaskEnv* task_env = task.env;
  const std::shared_ptr<const MscOptions> msc = MscOptionsOf(options, task);
  const Budget budget = LoadBudget(task.dir, msc->budget);
  const int seeds = msc->seeds > 0 ? msc->seeds : budget.seeds;
  const std::string cost = ResolveCostStructure(info, options.cost_structure);
  const std::optional<double> target = options.J_target;
  const MonitorInput monitors = msc->monitors;
  if (budget.shaping_k != 0.0 && !task_env->has_potential()) {
    throw Error(budget.path + ": shaping_k needs a shaping potential, and task '" +
                std::string(info.name()) + "' defines none");
  }

  fs::create_directories(out_dir);
  const std::string design_yaml = SaveDesign(design, &info);  // canonical, in the checkpoint

  MscMeta meta;
  meta.task = std::string(info.name());
  meta.design_yaml = design_yaml;
  meta.fingerprint = DesignFingerprint(design, info);
  meta.budget = budget;
  meta.cost_structure = cost;
  meta.oracle = options.oracle;
  meta.base_seed = static_cast<int64_t>(options.seed);

  io::TrainLog log;
  log.config_yaml = "budget: " + budget.name + "\nseeds: " + std::to_string(seeds) +
                    "\nbase_seed: " + std::to_string(options.seed) + "\ncost_structure: " + cost +
                    "\noracle: " + (options.oracle ? "true" : "false") +
                    "\nmonitor_input: " + MonitorInputName(monitors) + "\nselect: " +
                    (target ? "objective (J_target " + FormatNumber(*target) + ")" : "return") +
                    "\nbudget_yaml: |\n";
  const std::string budget_yaml = budget.ToYaml();
  for (size_t a = 0; a < budget_yaml.size();) {
    const size_t b = budget_yaml.find('\n', a);
    log.config_yaml += "  " + budget_yaml.substr(a, b - a) + "\n";
    a = b + 1;
  }
  log.design_fingerprint = meta.fingerprint;
  for (const auto& m : design.modes) log.mode_names.push_back(m.name);
  const fs::path train_path = out_dir / "train.h5";
  const fs::path ckpt_path = out_dir / "checkpoint.h5";

  // the checkpoint on disk is the best deployable controller so far (stage III of any seed),
  // or, until one exists, the best stage-I weights.
  int disk_stage = 0;
  Score disk_score;
  auto publish = [&](const MscPolicy& policy, int stage, int iter, const Score& score,
                     int64_t seed) {
    const bool better =
        stage > disk_stage || (stage == disk_stage && Better(score, disk_score, target));
    if (!better) return;
    MscMeta m = meta;
    m.seed = seed;
    m.stage = stage;
    m.iteration = iter;
    m.J_eval = score.J;
    io::WriteCheckpoint(ckpt_path, ToCheckpoint(policy, design, m));
    disk_stage = stage;
    disk_score = score;
  };

  const int64_t batches_per_seed = budget.stage1_batches + budget.stage3_batches +
                                   (design.modes.size() > 1 ? budget.stage2_batches : 0);
  Progress progress(options.quiet, batches_per_seed * seeds);
  int64_t done_batches = 0;

  // seeds side by side: with T threads, min(seeds, T) seeds train at once, each in a task
  // arena of its share of the threads. A seed's result does not depend on its thread count
  // (fixed chunks), so it is the same alone or beside others; results combine in seed order.
  const int threads = std::max(1, std::min(tbb::this_task_arena::max_concurrency(),
                                           static_cast<int>(tbb::global_control::active_value(
                                               tbb::global_control::max_allowed_parallelism))));
  const int side_by_side = std::clamp(threads, 1, seeds);
  std::mutex shared;
  std::atomic<bool> cancel{false};
  std::vector<std::vector<io::TrainRow>> seed_rows(seeds);  // (seeds) each seed's log rows
  auto merged_log = [&] {
    io::TrainLog all = log;
    for (const auto& rows : seed_rows) all.rows.insert(all.rows.end(), rows.begin(), rows.end());
    return all;
  };
  std::vector<SeedResult> results(seeds);
  std::vector<std::exception_ptr> errors(seeds);
  auto train = [&](int k) {
    const uint64_t seed = options.seed + k;
    TrainContext ctx;
    ctx.design = &design;
    ctx.info = &info;
    ctx.task_env = task_env;
    ctx.budget = budget;
    ctx.cost_structure = cost;
    ctx.oracle = options.oracle;
    ctx.monitor_input = monitors;
    ctx.J_target = target;
    ctx.seed_index = k;
    ctx.num_seeds = seeds;
    ctx.progress = &progress;
    ctx.done_batches = &done_batches;
    ctx.start = start;
    ctx.cpu_start_s = cpu_start;
    ctx.log = &seed_rows[k];
    ctx.shared = side_by_side > 1 ? &shared : nullptr;
    ctx.cancel = &cancel;
    ctx.on_best = [&, seed](const MscPolicy& p, int stage, int iter, const Score& score) {
      publish(p, stage, iter, score, static_cast<int64_t>(seed));
    };
    ctx.on_eval = [&] { io::WriteTrainLog(train_path, merged_log()); };
    try {
      results[k] = TrainSeed(ctx, seed);
    } catch (const SeedCancelled&) {
      // stopped because another seed failed: that seed's error is the one to report.
    } catch (...) {
      errors[k] = std::current_exception();
      cancel = true;
    }
  };
  for (int first = 0; first < seeds; first += side_by_side) {
    const int last = std::min(seeds, first + side_by_side);
    if (last - first == 1) {
      train(first);
    } else {
      std::vector<std::thread> workers;
      for (int k = first; k < last; ++k) {
        const int share = std::max(1, threads / (last - first));
        workers.emplace_back([&, k, share] {
          tbb::task_arena arena(share);
          arena.execute([&] { train(k); });
        });
      }
      for (auto& w : workers) w.join();
    }
    if (cancel) break;
  }
  // a failure keeps the record of what happened; the first seed that failed is the error.
  for (int k = 0; k < seeds; ++k) {
    if (!errors[k]) continue;
    io::WriteTrainLog(train_path, merged_log());
    std::rethrow_exception(errors[k]);
  }

  std::unique_ptr<MscPolicy> best;
  SynthesisResult result;
  result.out = out_dir;
  Score best_score;
  for (int k = 0; k < seeds; ++k) {
    const uint64_t seed = options.seed + k;
    SeedResult& r = results[k];
    SeedSummary s;
    s.metrics.seed = static_cast<int64_t>(seed);
    s.metrics.J_mean = r.best_score.J;
    s.metrics.J_std = r.best_stats.J_std();
    s.metrics.R_per_step_mean = r.best_stats.R_per_step_mean();
    s.metrics.best_iter = r.best_iter;
    s.best_stage = r.best_stage;
    meta.per_seed.push_back(s);
    if (!best || Better(r.best_score, best_score, target)) {
      best_score = r.best_score;
      best = std::move(r.best);
      result.best_seed = static_cast<int>(seed);
      result.best_J = r.best_score.J;
      meta.seed = static_cast<int64_t>(seed);
      meta.stage = r.best_stage;
      meta.iteration = r.best_iter;
      meta.J_eval = r.best_score.J;
    }
  }
  log = merged_log();

  // the returned controller with the whole per-seed table.
  io::WriteCheckpoint(ckpt_path, ToCheckpoint(*best, design, meta));
  io::WriteTrainLog(train_path, log);
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

std::shared_ptr<const SynthesizerOptions> MscSynthesizer::ParseOptions(
    const YAML::Node& block, const YAML::Node& root, const std::string& file,
    const TaskHandle& task) const {
  return ParseMscOptions(block, root, file, task);
}

void MscSynthesizer::Reuse(const TaskHandle& task, const Design& design, const fs::path& from,
                           const fs::path& out_dir) const {
  // the same weights and log, under this design's identity.
  const std::string fingerprint = DesignFingerprint(design, *task.info);
  io::TrainLog log = io::ReadTrainLog(from / "train.h5");
  log.design_fingerprint = fingerprint;
  io::WriteTrainLog(out_dir / "train.h5", log);  // and train.csv, train_eval.csv
  io::Checkpoint checkpoint = io::ReadCheckpoint(from / "checkpoint.h5");
  checkpoint.strings[ckpt::kDesignYaml] = SaveDesign(design, task.info);
  checkpoint.strings[ckpt::kDesignFingerprint] = fingerprint;
  io::WriteCheckpoint(out_dir / "checkpoint.h5", checkpoint);
}

std::optional<Design> MscSynthesizer::OracleDesign(const TaskInfo& task) const {
  return rl::OracleDesign(task);
}

LoadedController MscSynthesizer::Load(const TaskHandle& task, const Design& design,
                                      const fs::path& dir,
                                      const SynthesizerOptions* expected) const {
  const TaskInfo& info = *task.info;
  const fs::path ckpt_path = dir / "checkpoint.h5";
  if (!fs::exists(ckpt_path)) throw Error(ckpt_path.string() + ": no such checkpoint");
  const io::Checkpoint ckpt = io::ReadCheckpoint(ckpt_path);
  const std::string trained_for = ckpt.String("/task");
  if (trained_for != info.name()) {
    throw Error((dir / "design.yaml").string() + ": design is for task '" + design.task +
                "', but " + ckpt_path.string() + " was trained for task '" + trained_for + "'");
  }
  RequireDesign(ckpt, DesignFingerprint(design, info));
  LoadedMsc msc = FromCheckpoint(ckpt, info);
  const int num_modes = static_cast<int>(msc.design.modes.size());
  if (msc.meta.stage == 1 && num_modes > 1) {
    throw Error(ckpt_path.string() +
                ": holds stage-I weights only (training stopped before stage III), so its "
                "monitors are untrained");
  }

  LoadedController out;
  out.design = design;
  out.cost_structure = msc.meta.cost_structure;
  out.full_state_obs = msc.meta.oracle;
  // the evaluation's run asks for monitors of one input (a controller without learned
  // monitors passes).
  if (expected != nullptr && msc.policy.has_monitors()) {
    const auto* want = dynamic_cast<const MscOptions*>(expected);
    if (want == nullptr) throw Error("msc-ppo: the evaluation's options are another kind's");
    if (want->monitors != msc.policy.shape().monitor_input) {
      throw Error(ckpt_path.string() + ": its monitors were trained on the " +
                  MonitorInputName(msc.policy.shape().monitor_input) +
                  " input, but this evaluation asks for " + MonitorInputName(want->monitors) +
                  " monitors");
    }
  }
  for (const SeedSummary& s : msc.meta.per_seed) out.per_seed.push_back(s.metrics);
  out.controller = std::make_unique<MscController>(
      std::make_unique<MscPolicy>(std::move(msc.policy)), /*monitors=*/true);
  return out;
}

Design OracleDesign(const TaskInfo& task) {
  return ParseDesign(OracleDesignYaml(task.name()), "<oracle>");
}

}  // namespace lemca::rl
