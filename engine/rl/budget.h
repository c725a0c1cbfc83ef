// MSC-PPO budgets: every hyperparameter of one synthesis run, loaded from a named YAML file
// under tasks/<task>/budgets/<name>.yaml (SPEC §4). `paper` is the paper's table verbatim,
// `cpu` (the default) is scaled for a 2-core machine, `smoke` runs in seconds for tests.
// Loading is strict: every key is required, unknown keys and out-of-domain values are errors
// naming file:line:col.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace lemca::rl {

// hidden layers of one mlp (Linear -> SiLU -> LayerNorm, then an output Linear).
struct NetShape {
  int depth = 3;   // hidden layers
  int width = 64;  // units per hidden layer
};

struct Budget {
  std::string name;  // "cpu", "paper", ...
  std::string path;  // the file it came from

  // rollouts and minibatches.
  int envs = 0;           // E, parallel environments
  int rollout_steps = 0;  // S, steps per batch (stages I and III)
  int distill_steps = 0;  // S_d, steps per batch (stage II)
  int minibatch = 0;      // M, rows per gradient step

  // epochs per batch and batches per stage.
  int critic_epochs = 0;   // N_V
  int actor_epochs = 0;    // N_pi
  int monitor_epochs = 0;  // N_lambda
  int stage1_batches = 0;  // N_I
  int stage2_batches = 0;  // N_II
  int stage3_batches = 0;  // N_III

  // networks.
  NetShape actor, critic, monitor;
  int value_bins = 255;        // two-hot bins of the critic
  double value_support = 20.;  // bins span [-support, support] in symlog space

  // ppo.
  double gamma = 0.99;
  double gae_lambda = 0.95;
  double clip = 0.2;        // ratio clip epsilon
  double entropy = 1e-3;    // entropy bonus coefficient
  double target_kl = 0.0;   // actor epochs stop past this minibatch KL; 0 = all epochs run
  double obs_winsor = 0.0;  // observation statistics clamp at ± this many std; 0 = plain
  double aux_state = 0.0;   // weight of the actors' auxiliary privileged-state loss; 0 = none

  // optimizer (AdamW/Nesterov on weight matrices, Adam elsewhere) and schedules, counted in
  // optimizer steps of the net they belong to and restarted every stage.
  double lr = 5e-4;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double weight_decay = 1e-4;
  double grad_clip = 10.0;  // global norm
  int actor_warmup = 0;     // linear warm-up
  int actor_cooldown = 0;   // cosine cool-off over the last steps of the stage
  int critic_warmup = 0;
  int monitor_warmup = 0;

  // evaluation during stages I and III: every `eval_every` batches (and after the last one)
  // on `eval_episodes` held-out episodes with deterministic actions.
  int eval_every = 0;
  int eval_episodes = 0;

  // optional `plateau: {segment, min_gain, max_stage1}`: after batches.stage1, stage I goes on
  // in segments of `segment` batches (each with its own warm-up and cool-off) while the best
  // evaluation return of the last segment beats the best before it by >= min_gain, up to
  // max_stage1 batches in all. 0 = a fixed stage I.
  int plateau_segment = 0;
  double plateau_min_gain = 0.0;
  int plateau_max_stage1 = 0;

  int seeds = 1;  // K independent runs; the best checkpoint across them is returned
  double shaping_k =
      0.0;  // training-only shaping F = gamma*Phi(s') - Phi(s), Phi = k*task Potential

  // the budget as canonical yaml (stored in checkpoints).
  std::string ToYaml() const;
};

// Parses budget text; `path` names the source in error messages.
Budget ParseBudget(std::string_view text, const std::string& path, const std::string& name);

// Loads <task_dir>/budgets/<name>.yaml (task_dir = tasks/<task>); an unknown name lists the
// budgets that exist.
Budget LoadBudget(const std::filesystem::path& task_dir, std::string_view name);

// Names of the budget files of a task folder, sorted.
std::vector<std::string> BudgetNames(const std::filesystem::path& task_dir);

}  // namespace lemca::rl
