// MSC-PPO benchmarks (SPEC §11): where a training batch spends its time (batch-engine steps,
// sensors, policy inference, the phasic update) on 1 and 2 threads, for point-to-disk and the
// three RF-DMC tasks, and the wall time to synthesize one point-to-disk design at the cpu
// budget. Filter with `lemca_bench rl_breakdown` (point-to-disk), `rl_rf_dmc_breakdown` or
// `rl_synthesize` (the last two run for minutes).
#include <tbb/global_control.h>

#include <chrono>
#include <filesystem>
#include <memory>

#include "engine/design/validate.h"
#include "engine/rl/budget.h"
#include "engine/rl/learner.h"
#include "engine/rl/policy.h"
#include "engine/rl/rollout.h"
#include "engine/sim/batch_env.h"
#include "jobs/synthesis.h"
#include "tasks/task_registry.h"
#include "tests/bench/bench.h"

namespace lemca::bench {
namespace {

namespace fs = std::filesystem;

fs::path SeedDesign(const std::string& task, const std::string& name) {
  return fs::path(LEMCA_SOURCE_DIR) / "tasks" / task / "seeds" / name;
}

double Seconds(const std::function<void()>& fn) {
  const auto t0 = std::chrono::steady_clock::now();
  fn();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One cpu-budget training batch (E x S rows) split into its parts, per env step. The sensors'
// share is the design's batch-engine steps minus those of the same task observed through its
// privileged state (the oracle's engine: no sensors, no mode machine).
Result Breakdown(const std::string& task_name, const std::string& design_name, int threads,
                 const std::string& budget_name = "cpu") {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const TaskInfo* info = nullptr;
  const Design design = LoadAndValidate(
      SeedDesign(task_name, design_name),
      [](std::string_view n) -> const TaskInfo& { return GetTaskInfo(n); }, &info);
  const rl::Budget budget = rl::LoadBudget(lemca::TaskDir(task_name), budget_name);
  const auto task = MakeTaskEnv(task_name);
  BatchConfig config;
  config.num_envs = budget.envs;
  config.seed = 1;
  BatchEnv env(*task, *info, design, config);
  BatchConfig state_config = config;
  state_config.full_state_obs = true;
  BatchEnv state_env(*task, *info, design, state_config);
  rl::MscPolicy policy({env.num_modes(), env.obs_dim(), env.act_dim(), env.priv_dim()}, budget, 1);
  rl::Learner learner(&policy, budget);
  rl::RolloutCollector collector(*task, *info, design, config, 2);
  rl::Rollout batch;
  rl::RolloutOptions options;
  options.shaping_k = budget.shaping_k;
  const int reps = 3;
  learner.BeginStage(static_cast<int64_t>(budget.envs) * budget.rollout_steps, 1, reps + 1);
  Rng rng(3);

  // warm-up (allocations, first-touch), then best of a few batches.
  collector.Collect(policy, budget.rollout_steps, options, "bench", &batch);
  learner.UpdatePpo(batch, &rng);
  double collect = 1e300, update = 1e300, sim = 1e300, sim_state = 1e300;
  std::vector<float> actions(static_cast<size_t>(env.num_envs()) * env.act_dim(), 0.3f);
  for (int r = 0; r < reps; ++r) {
    collect = std::min(collect, Seconds([&] {
                         collector.Collect(policy, budget.rollout_steps, options, "bench", &batch);
                       }));
    update = std::min(update, Seconds([&] { learner.UpdatePpo(batch, &rng); }));
    sim = std::min(sim, Seconds([&] {
                     for (int t = 0; t < budget.rollout_steps; ++t)
                       env.Step(actions.data(), nullptr);
                   }));
    sim_state = std::min(sim_state, Seconds([&] {
                           for (int t = 0; t < budget.rollout_steps; ++t)
                             state_env.Step(actions.data(), nullptr);
                         }));
  }
  const double steps = static_cast<double>(budget.envs) * budget.rollout_steps;
  Result res;
  res.metrics["threads"] = threads;
  res.metrics["env_steps_per_batch"] = steps;
  res.metrics["obs_dim"] = env.obs_dim();
  res.metrics["sim_us_per_step"] = 1e6 * sim / steps;
  res.metrics["dynamics_us_per_step"] = 1e6 * sim_state / steps;
  res.metrics["sensors_us_per_step"] = 1e6 * (sim - sim_state) / steps;
  res.metrics["inference_us_per_step"] = 1e6 * (collect - sim) / steps;
  res.metrics["update_us_per_step"] = 1e6 * update / steps;
  res.metrics["train_samples_per_s"] = steps / (collect + update);
  res.metrics["sim_fraction"] = sim / (collect + update);
  res.metrics["sensors_fraction"] = (sim - sim_state) / (collect + update);
  res.metrics["update_fraction"] = update / (collect + update);
  res.notes["task"] = task_name;
  res.notes["design"] = design_name;
  res.notes["budget"] = budget_name;
  res.notes["what"] =
      "one cpu-budget batch: batch-engine steps alone (sim = dynamics + sensors, dynamics = "
      "the same engine on the privileged state), rollout minus sim (actor + critic inference, "
      "normalisation, buffers), the phasic update (the budget's epochs)";
  return res;
}

// each design on 1 then 2 threads; the second line carries the 1 -> 2 scaling.
std::vector<Result> BreakdownPairs(const std::vector<std::pair<std::string, std::string>>& cases) {
  std::vector<Result> out;
  for (const auto& [task, design] : cases) {
    const Result one = Breakdown(task, design, 1);
    Result two = Breakdown(task, design, 2);
    two.metrics["scaling_1_to_2"] =
        two.metrics.at("train_samples_per_s") / one.metrics.at("train_samples_per_s");
    out.push_back(one);
    out.push_back(two);
  }
  return out;
}

std::vector<Result> BreakdownBench() {
  return BreakdownPairs({{"point-to-disk", "gps_1e-6.yaml"}, {"point-to-disk", "sector7.yaml"}});
}

// the RF-DMC seeds: the narrow scan and the widest (360 rays x 16 readings) of each task, and
// cartpole's two under cpu-v1 (the budget before) against cpu's one-thread batch of this run.
std::vector<Result> BreakdownRfDmcBench() {
  std::vector<Result> out = BreakdownPairs({{"cartpole-swingup", "C_h4_n10.yaml"},
                                            {"cup-catch", "C_h4_n10.yaml"},
                                            {"finger-spin", "C_h4_n10.yaml"},
                                            {"cartpole-swingup", "A_h16_n360.yaml"},
                                            {"cup-catch", "A_h16_n360.yaml"},
                                            {"finger-spin", "A_h16_n360.yaml"}});
  const size_t pairs = out.size();
  for (size_t k = 0; k < pairs; ++k) {
    if (out[k].notes.at("task") != "cartpole-swingup" || out[k].metrics.at("threads") != 1) {
      continue;
    }
    const double now_samples_per_s = out[k].metrics.at("train_samples_per_s");
    Result before = Breakdown("cartpole-swingup", out[k].notes.at("design"), 1, "cpu-v1");
    before.metrics["cpu_over_cpu_v1_us_per_sample"] =
        before.metrics.at("train_samples_per_s") / now_samples_per_s;
    out.push_back(before);
  }
  return out;
}

// the whole synthesis (stages I-III, evaluations, checkpoints) of one seed design.
std::vector<Result> SynthesizeBench() {
  const fs::path out = fs::temp_directory_path() / "lemca_bench_rl_synthesize";
  fs::remove_all(out);
  SynthesisOptions options;
  options.quiet = true;
  const rl::Budget budget = rl::LoadBudget(lemca::TaskDir("point-to-disk"), "cpu");
  const SynthesisResult r =
      jobs::SynthesizeDesign(SeedDesign("point-to-disk", "gps_1e-6.yaml"), options, out);
  const double per_seed_steps =
      static_cast<double>(budget.envs) *
      (static_cast<double>(budget.rollout_steps) * (budget.stage1_batches + budget.stage3_batches));
  Result res;
  res.metrics["wall_s"] = r.wall_s;
  res.metrics["seeds"] = budget.seeds;
  res.metrics["train_env_steps"] = per_seed_steps * budget.seeds;
  res.metrics["train_samples_per_s"] = per_seed_steps * budget.seeds / r.wall_s;
  res.metrics["best_J"] = r.best_J;
  res.notes["design"] = "gps_1e-6 (single mode: no stage II)";
  fs::remove_all(out);
  return {res};
}

const BenchRegistrar kBreakdown("rl_breakdown", BreakdownBench);
const BenchRegistrar kBreakdownRfDmc("rl_rf_dmc_breakdown", BreakdownRfDmcBench);
const BenchRegistrar kSynthesize("rl_synthesize_cpu", SynthesizeBench);

}  // namespace
}  // namespace lemca::bench
