// The phasic, decoupled MSC-PPO update of one batch (paper, MSC-PPO Training): the critic for
// N_V epochs, then the active actors for N_π epochs, each epoch over a fresh permutation of
// the batch rows cut into minibatches of M rows. Inside an actor minibatch the rows are
// grouped by their mode and each group's loss goes to that mode's actor (a mode without rows
// takes no step). Stage II trains the monitors the same way on label-smoothed targets.
//
// Losses are minibatch means (norm 1/M over every row of the minibatch, whatever its mode),
// i.e. the masked mixture-of-experts loss; advantages are normalised per minibatch over all
// its rows. Gradients come from fixed row chunks summed in order (engine/nn/parallel.h), so
// updates are bit-identical for any thread count.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/core/rng.h"
#include "engine/nn/mlp.h"
#include "engine/rl/budget.h"
#include "engine/rl/monitor_data.h"
#include "engine/rl/policy.h"
#include "engine/rl/rollout.h"
#include "engine/rl/schedule.h"

namespace lemca::rl {

struct UpdateStats {
  double value_loss = 0.0;   // two-hot cross-entropy, mean over minibatches
  double policy_loss = 0.0;  // clipped surrogate
  double entropy = 0.0;
  double approx_kl = 0.0;
  double clip_frac = 0.0;
  double monitor_loss = 0.0;  // soft-target cross-entropy
  bool finite = true;         // false when a loss or gradient norm was not finite
  const char* bad = "";       // which one
};

class Learner {
 public:
  // Binds optimizers to the policy's networks; `policy` must outlive the learner and keep its
  // networks in place (no reallocation).
  Learner(MscPolicy* policy, const Budget& budget);

  // Restarts the schedules for a stage that will update on batches of `rows` rows
  // (`monitor_rows` for stage II), `batches` times.
  void BeginStage(int64_t rows, int64_t monitor_rows, int batches);

  // Stages I and III: critic, then actors.
  UpdateStats UpdatePpo(const Rollout& batch, Rng* rng);
  // Stage II: monitors on the `sample` rows of `data` (indices, repeats allowed) -> their
  // smoothed targets, N_λ epochs over the sample.
  UpdateStats UpdateMonitors(const MonitorData& data, const std::vector<int32_t>& sample, Rng* rng);

 private:
  void UpdateCritic(const Rollout& b, Rng* rng, UpdateStats* stats);
  void UpdateActors(const Rollout& b, Rng* rng, UpdateStats* stats);

  MscPolicy* policy_;
  Budget budget_;
  std::vector<StagedOptimizer> actor_opt_;    // (num_modes)
  std::vector<StagedOptimizer> monitor_opt_;  // (num_modes) when the design has monitors
  StagedOptimizer critic_opt_;
  int64_t critic_tick_ = 0, actor_tick_ = 0, monitor_tick_ = 0;  // stage clocks

  // per-chunk scratch, sized on first use.
  std::vector<nn::MlpCache<float>> caches_;
  std::vector<std::vector<float>> out_, dout_;
};

}  // namespace lemca::rl
