// Budgets: the shipped files load, `paper` is the paper's table, loading is strict.
#include "engine/rl/budget.h"

#include <catch2/catch.hpp>
#include <string>

#include "engine/core/check.h"
#include "tasks/task_registry.h"

using lemca::rl::Budget;
using lemca::rl::LoadBudget;
using lemca::rl::ParseBudget;

namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseBudget(text, "b.yaml", "b");
  } catch (const lemca::Error& e) {
    return e.what();
  }
  return "";
}

// the smoke budget's text with one line replaced.
std::string SmokeWith(const std::string& from, const std::string& to) {
  const Budget smoke = LoadBudget(lemca::TaskDir("point-to-disk"), "smoke");
  std::string text = smoke.ToYaml();
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  return text;
}

}  // namespace

TEST_CASE("the paper budget is the paper's hyperparameter table", "[rl][budget]") {
  const Budget b = LoadBudget(lemca::TaskDir("point-to-disk"), "paper");
  CHECK(b.envs == 32768);
  CHECK(b.rollout_steps == 16);
  CHECK(b.distill_steps == 32);
  CHECK(b.minibatch == 4096);
  CHECK(b.critic_epochs == 3);
  CHECK(b.actor_epochs == 1);
  CHECK(b.monitor_epochs == 1);
  CHECK(b.stage1_batches == 100);
  CHECK(b.stage2_batches == 100);
  CHECK(b.stage3_batches == 100);
  CHECK(b.actor.depth == 3);
  CHECK(b.actor.width == 64);
  CHECK(b.critic.width == 256);
  CHECK(b.monitor.width == 64);
  CHECK(b.value_bins == 255);
  CHECK(b.value_support == 20.0);
  CHECK(b.gamma == 0.99);
  CHECK(b.gae_lambda == 0.95);
  CHECK(b.clip == 0.2);
  CHECK(b.entropy == 1e-3);
  CHECK(b.lr == 5e-4);
  CHECK(b.beta1 == 0.9);
  CHECK(b.beta2 == 0.999);
  CHECK(b.weight_decay == 1e-4);
  CHECK(b.grad_clip == 10.0);
  CHECK(b.actor_warmup == 1000);
  CHECK(b.actor_cooldown == 1000);
  CHECK(b.critic_warmup == 1000);
  CHECK(b.monitor_warmup == 100);
  CHECK(b.seeds == 3);
  CHECK(b.shaping_k == 0.0);
}

TEST_CASE("every shipped budget loads and round-trips through its yaml", "[rl][budget]") {
  CHECK(lemca::rl::BudgetNames(lemca::TaskDir("point-to-disk")) ==
        std::vector<std::string>{"cpu", "paper", "smoke"});
  // the rf-dmc tasks keep each earlier 2-core scaling (cpu-v1, cpu-v2), so their numbers stay
  // reproducible; only their `cpu` has the auxiliary state loss.
  for (const char* task : {"cartpole-swingup", "cup-catch", "finger-spin"}) {
    CHECK(lemca::rl::BudgetNames(lemca::TaskDir(task)) ==
          std::vector<std::string>{"cpu", "cpu-v1", "cpu-v2", "paper", "smoke"});
    CHECK(LoadBudget(lemca::TaskDir(task), "cpu").aux_state == 2.0);
    CHECK(LoadBudget(lemca::TaskDir(task), "cpu-v2").aux_state == 0.0);
  }
  CHECK(LoadBudget(lemca::TaskDir("point-to-disk"), "cpu").aux_state == 0.0);
  for (const char* task : {"point-to-disk", "cartpole-swingup", "cup-catch", "finger-spin"}) {
    for (const auto& name : lemca::rl::BudgetNames(lemca::TaskDir(task))) {
      INFO(task << " " << name);
      const Budget b = LoadBudget(lemca::TaskDir(task), name);
      const Budget c = ParseBudget(b.ToYaml(), "copy", name);
      CHECK(c.ToYaml() == b.ToYaml());
    }
  }
}

TEST_CASE("budget loading is strict and names file:line:col", "[rl][budget]") {
  CHECK(ErrorOf(SmokeWith("seeds: 1", "seedz: 1")) ==
        "b.yaml:14:1: unknown key 'seedz' (did you mean 'seeds'?); known: rollout, epochs, "
        "batches, networks, ppo, optimizer, schedule, evaluation, seeds, shaping_k, plateau, "
        "obs_norm, aux");
  CHECK(ErrorOf(SmokeWith("gamma: 0.99", "gamma: 1.5")) ==
        "b.yaml:10:14: ppo.gamma: 1.5 is outside [0, 1]");
  CHECK(ErrorOf(SmokeWith("envs: 256", "envs: 6.5")) ==
        "b.yaml:1:17: rollout.envs: expected an integer, got 6.5");
  CHECK(ErrorOf(SmokeWith("ppo: {", "ppo: {gama: 0.9, ")) ==
        "b.yaml:10:7: ppo: unknown key 'gama' (did you mean 'gamma'?); known: gamma, "
        "gae_lambda, clip, entropy, target_kl");
  CHECK(ErrorOf(SmokeWith("seeds: 1\n", "")) == "b.yaml:1:1: missing required key 'seeds'");
  CHECK(ErrorOf(SmokeWith("minibatch: 2048", "minibatch: 99999")) ==
        "b.yaml:1:63: rollout.minibatch: 99999 exceeds envs*steps (8192)");
  CHECK(ErrorOf(SmokeWith("stage1: 30", "stage1: 0")) ==
        "b.yaml:3:19: batches.stage1: 0 is outside [1, 1000000]");
  CHECK(ErrorOf(SmokeWith("actor: 2,", "actor: 0,")) ==
        "b.yaml:2:28: epochs.actor: 0 is outside [1, 100]");
  CHECK(ErrorOf(SmokeWith("actor: {depth: 2, width: 32}", "actor: {depth: 2, width: 0}")) ==
        "b.yaml:5:28: networks.actor.width: 0 is outside [4, 2048]");
  CHECK(ErrorOf("") == "b.yaml: empty budget file");
  CHECK_THAT(ErrorOf("rollout: [1, 2"), Catch::StartsWith("b.yaml:"));
  CHECK_THROWS_WITH(
      LoadBudget(lemca::TaskDir("point-to-disk"), "gpu"),
      Catch::Contains("unknown budget 'gpu'") && Catch::Contains("cpu, paper, smoke"));
}

TEST_CASE("an optional plateau rule loads, round-trips and is checked", "[rl][budget]") {
  const std::string text =
      SmokeWith("seeds: ", "plateau: {segment: 10, min_gain: 2.5, max_stage1: 60}\nseeds: ");
  const Budget b = ParseBudget(text, "b.yaml", "b");
  CHECK(b.plateau_segment == 10);
  CHECK(b.plateau_min_gain == 2.5);
  CHECK(b.plateau_max_stage1 == 60);
  CHECK(ParseBudget(b.ToYaml(), "again.yaml", "b").ToYaml() == b.ToYaml());
  // without it stage I is fixed.
  CHECK(LoadBudget(lemca::TaskDir("point-to-disk"), "smoke").plateau_max_stage1 == 0);
  CHECK_THAT(ErrorOf(SmokeWith("seeds: ",
                               "plateau: {segment: 10, min_gain: 1, max_stage1: 5}\n"
                               "seeds: ")),
             Catch::Contains("plateau.max_stage1: 5 is below batches.stage1 (30)"));
  CHECK_THAT(ErrorOf(SmokeWith("seeds: ", "plateau: {segment: 10, min_gain: 1}\nseeds: ")),
             Catch::Contains("max_stage1"));
}

TEST_CASE("an optional KL target loads, round-trips and is checked", "[rl][budget]") {
  const std::string text = SmokeWith("entropy: 0.001}", "entropy: 0.001, target_kl: 0.02}");
  const Budget b = ParseBudget(text, "b.yaml", "b");
  CHECK(b.target_kl == 0.02);
  CHECK(ParseBudget(b.ToYaml(), "again.yaml", "b").ToYaml() == b.ToYaml());
  // without it every actor epoch runs, and the canonical text does not mention it.
  const Budget smoke = LoadBudget(lemca::TaskDir("point-to-disk"), "smoke");
  CHECK(smoke.target_kl == 0.0);
  CHECK(smoke.ToYaml().find("target_kl") == std::string::npos);
  CHECK_THAT(ErrorOf(SmokeWith("entropy: 0.001}", "entropy: 0.001, target_kl: 0}")),
             Catch::Contains("b.yaml:") && Catch::Contains("ppo.target_kl"));
}

TEST_CASE("an optional winsorized observation normaliser loads, round-trips and is checked",
          "[rl][budget]") {
  const Budget b =
      ParseBudget(SmokeWith("seeds: ", "obs_norm: {winsor: 3}\nseeds: "), "b.yaml", "b");
  CHECK(b.obs_winsor == 3.0);
  CHECK(ParseBudget(b.ToYaml(), "again.yaml", "b").ToYaml() == b.ToYaml());
  const Budget smoke = LoadBudget(lemca::TaskDir("point-to-disk"), "smoke");
  CHECK(smoke.obs_winsor == 0.0);
  CHECK(smoke.ToYaml().find("obs_norm") == std::string::npos);
  CHECK_THAT(ErrorOf(SmokeWith("seeds: ", "obs_norm: {winsor: 0.1}\nseeds: ")),
             Catch::Contains("b.yaml:") && Catch::Contains("obs_norm.winsor"));
  CHECK_THAT(ErrorOf(SmokeWith("seeds: ", "obs_norm: {clip: 3}\nseeds: ")),
             Catch::Contains("unknown key 'clip'"));
}

TEST_CASE("an optional auxiliary state loss loads, round-trips and is checked", "[rl][budget]") {
  const Budget b = ParseBudget(SmokeWith("seeds: ", "aux: {state: 0.5}\nseeds: "), "b.yaml", "b");
  CHECK(b.aux_state == 0.5);
  CHECK(ParseBudget(b.ToYaml(), "again.yaml", "b").ToYaml() == b.ToYaml());
  CHECK(LoadBudget(lemca::TaskDir("point-to-disk"), "smoke").ToYaml().find("aux") ==
        std::string::npos);
  CHECK_THAT(ErrorOf(SmokeWith("seeds: ", "aux: {state: -1}\nseeds: ")),
             Catch::Contains("b.yaml:") && Catch::Contains("aux.state"));
}
