// One MSC-PPO run (one seed) of a design, the paper's Algorithm 1:
//   stage I    N_I batches of PPO under the privileged transitions δ; periodic deterministic
//              evaluation on held-out episodes; the best-return weights are loaded at the end
//   stage II   N_II batches of S_d steps with the actors frozen; the monitors learn the
//              label-smoothed δ next mode σ_{t+1} (skipped for a single-mode design). The first
//              quarter of the batches is switched by δ, the rest by the monitors themselves
//              (labelled by δ on the states they visit), aggregated into one dataset
//              (monitor_data.h)
//   stage III  N_III batches of PPO with σ_{t+1} = argmax λ_σt, monitors frozen; evaluated
//              under the monitors from iteration 0 on; the best checkpoint (selection.h: by
//              the design objective when the run's target is known, else by J) is the
//              run's result
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/check.h"
#include "engine/design/design.h"
#include "engine/design/task_info.h"
#include "engine/eval/episodes.h"
#include "engine/io/artifacts.h"
#include "engine/rl/budget.h"
#include "engine/rl/policy.h"
#include "engine/rl/progress.h"
#include "engine/rl/selection.h"
#include "engine/sim/task_env.h"

namespace lemca::rl {

struct TrainContext {
  const Design* design = nullptr;  // defaults applied, validated
  const TaskInfo* info = nullptr;
  const TaskEnv* task_env = nullptr;
  Budget budget;
  std::string cost_structure;                               // resolved name
  bool oracle = false;                                      // full-state observations
  MonitorInput monitor_input = MonitorInput::kObservation;  // what the monitors read
  std::optional<double> J_target;  // the run's target: stage III selects by the objective
  int seed_index = 0, num_seeds = 1;
  Progress* progress = nullptr;
  int64_t* done_batches = nullptr;  // across seeds, for the ETA
  std::chrono::steady_clock::time_point start;
  double cpu_start_s = 0.0;                  // ProcessCpuSeconds() when training began
  std::vector<io::TrainRow>* log = nullptr;  // rows are appended
  // seeds trained side by side: `shared` guards progress, done_batches, log and the callbacks
  // (nullptr when alone); a set `cancel` stops this seed at its next batch (another failed).
  std::mutex* shared = nullptr;
  const std::atomic<bool>* cancel = nullptr;
  // called on each new best evaluation: (weights, stage 1 or 3, iteration, its score).
  std::function<void(const MscPolicy&, int, int, const Score&)> on_best;
  // called after each evaluation (e.g. to publish train.h5).
  std::function<void()> on_eval;
};

// thrown by a seed that stopped because `TrainContext::cancel` was set.
struct SeedCancelled : Error {
  using Error::Error;
};

struct SeedResult {
  uint64_t seed = 0;
  std::unique_ptr<MscPolicy> best;  // the deployable controller (stage III best)
  Score best_score;                 // its evaluation return J and cost R
  eval::EpisodeStats best_stats;
  int best_stage = 3;
  int best_iter = 0;
  double monitor_acc = 0.0;  // last stage-II batch, before its update (-1: no monitors)
  int64_t env_steps = 0;
};

// Runs stages I-III for `seed`. Throws lemca::Error "NaN in stage <S> at iteration <k>
// (<what>)" when a loss, parameter, observation or value becomes non-finite.
SeedResult TrainSeed(const TrainContext& context, uint64_t seed);

}  // namespace lemca::rl
