#include "engine/rl/budget.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <sstream>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/core/yaml_io.h"

namespace lemca::rl {
namespace {

constexpr size_t kMaxBudgetBytes = 64 * 1024;

// one mapping of the budget: every key required, values read with domain checks.
class Section {
 public:
  Section(const std::string& file, const YAML::Node& node, const std::string& what,
          const std::vector<std::string>& keys, const std::vector<std::string>& optional = {})
      : file_(file), node_(node), what_(what) {
    CheckKeys(node_, file_, keys, optional, what_);
  }
  bool Has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  Section Child(const std::string& key, const std::vector<std::string>& keys,
                const std::vector<std::string>& optional = {}) const {
    return Section(file_, node_[key], Name(key), keys, optional);
  }
  double Real(const std::string& key, double lo, double hi) const {
    return ReadDouble(node_[key], file_, Name(key), lo, hi);
  }
  int Int(const std::string& key, int lo, int hi) const {
    return static_cast<int>(ReadInt(node_[key], file_, Name(key), lo, hi));
  }
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const {
    FailAt(file_, node_[key], Name(key) + ": " + message);
  }

 private:
  std::string Name(const std::string& key) const { return what_.empty() ? key : what_ + "." + key; }
  std::string file_;
  YAML::Node node_;
  std::string what_;
};

NetShape ReadNet(const Section& parent, const std::string& key) {
  const Section r = parent.Child(key, {"depth", "width"});
  return {r.Int("depth", 1, 8), r.Int("width", 4, 2048)};
}

}  // namespace

Budget ParseBudget(std::string_view text, const std::string& path, const std::string& name) {
  YamlLimits limits;
  limits.max_bytes = kMaxBudgetBytes;
  const YAML::Node root = ParseYaml(text, path, limits);
  if (!root.IsDefined() || root.IsNull()) throw Error(path + ": empty budget file");
  const Section top(path, root, "",
                    {"rollout", "epochs", "batches", "networks", "ppo", "optimizer", "schedule",
                     "evaluation", "seeds", "shaping_k"},
                    {"plateau", "obs_norm", "aux"});
  Budget b;
  b.name = name;
  b.path = path;

  // rollout sizes.
  const Section rollout = top.Child("rollout", {"envs", "steps", "distill_steps", "minibatch"});
  b.envs = rollout.Int("envs", 1, 1 << 20);
  b.rollout_steps = rollout.Int("steps", 1, 4096);
  b.distill_steps = rollout.Int("distill_steps", 1, 4096);
  b.minibatch = rollout.Int("minibatch", 1, 1 << 24);

  const Section epochs = top.Child("epochs", {"critic", "actor", "monitor"});
  // a stage or a net that never trains is a mistake, not a budget: every count is >= 1.
  b.critic_epochs = epochs.Int("critic", 1, 100);
  b.actor_epochs = epochs.Int("actor", 1, 100);
  b.monitor_epochs = epochs.Int("monitor", 1, 100);

  const Section batches = top.Child("batches", {"stage1", "stage2", "stage3"});
  b.stage1_batches = batches.Int("stage1", 1, 1000000);
  b.stage2_batches = batches.Int("stage2", 1, 1000000);
  b.stage3_batches = batches.Int("stage3", 1, 1000000);

  // networks.
  const Section nets =
      top.Child("networks", {"actor", "critic", "monitor", "value_bins", "value_support"});
  b.actor = ReadNet(nets, "actor");
  b.critic = ReadNet(nets, "critic");
  b.monitor = ReadNet(nets, "monitor");
  b.value_bins = nets.Int("value_bins", 3, 4096);
  b.value_support = nets.Real("value_support", 1.0, 100.0);

  const Section ppo = top.Child("ppo", {"gamma", "gae_lambda", "clip", "entropy"}, {"target_kl"});
  b.gamma = ppo.Real("gamma", 0.0, 1.0);
  b.gae_lambda = ppo.Real("gae_lambda", 0.0, 1.0);
  b.clip = ppo.Real("clip", 1e-6, 10.0);
  b.entropy = ppo.Real("entropy", 0.0, 10.0);
  // optional: the actor's epochs stop once a minibatch's KL to the rollout policy passes it.
  if (ppo.Has("target_kl")) b.target_kl = ppo.Real("target_kl", 1e-6, 10.0);

  const Section opt = top.Child("optimizer", {"lr", "beta1", "beta2", "weight_decay", "grad_clip"});
  b.lr = opt.Real("lr", 1e-9, 1.0);
  b.beta1 = opt.Real("beta1", 0.0, 0.999999);
  b.beta2 = opt.Real("beta2", 0.0, 0.999999999);
  b.weight_decay = opt.Real("weight_decay", 0.0, 1.0);
  b.grad_clip = opt.Real("grad_clip", 1e-6, 1e9);

  const Section sched =
      top.Child("schedule", {"actor_warmup", "actor_cooldown", "critic_warmup", "monitor_warmup"});
  b.actor_warmup = sched.Int("actor_warmup", 0, 100000000);
  b.actor_cooldown = sched.Int("actor_cooldown", 0, 100000000);
  b.critic_warmup = sched.Int("critic_warmup", 0, 100000000);
  b.monitor_warmup = sched.Int("monitor_warmup", 0, 100000000);

  const Section eval = top.Child("evaluation", {"every", "episodes"});
  b.eval_every = eval.Int("every", 1, 1000000);
  b.eval_episodes = eval.Int("episodes", 1, 1 << 20);

  // optional: stage I runs on past its batches while it still improves.
  if (top.Has("plateau")) {
    const Section plateau = top.Child("plateau", {"segment", "min_gain", "max_stage1"});
    b.plateau_segment = plateau.Int("segment", 1, 1000000);
    b.plateau_min_gain = plateau.Real("min_gain", 0.0, 1e12);
    b.plateau_max_stage1 = plateau.Int("max_stage1", 1, 1000000);
    if (b.plateau_max_stage1 < b.stage1_batches) {
      plateau.Fail("max_stage1", std::to_string(b.plateau_max_stage1) +
                                     " is below batches.stage1 (" +
                                     std::to_string(b.stage1_batches) + ")");
    }
  }

  // optional: the observation statistics ignore readings beyond winsor standard deviations.
  if (top.Has("obs_norm")) {
    b.obs_winsor = top.Child("obs_norm", {"winsor"}).Real("winsor", 0.5, 100.0);
  }

  // optional: each actor also regresses the normalised privileged state from its observation.
  if (top.Has("aux")) b.aux_state = top.Child("aux", {"state"}).Real("state", 1e-6, 100.0);

  b.seeds = top.Int("seeds", 1, 100);
  b.shaping_k = top.Real("shaping_k", 0.0, 1000.0);

  // a minibatch larger than a batch would never fill; say so at load time.
  if (b.minibatch > b.envs * b.rollout_steps) {
    rollout.Fail("minibatch", std::to_string(b.minibatch) + " exceeds envs*steps (" +
                                  std::to_string(b.envs * b.rollout_steps) + ")");
  }
  return b;
}

std::vector<std::string> BudgetNames(const std::filesystem::path& task_dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(task_dir / "budgets", ec)) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

Budget LoadBudget(const std::filesystem::path& task_dir, std::string_view name) {
  const std::filesystem::path file = task_dir / "budgets" / (std::string(name) + ".yaml");
  if (!std::filesystem::exists(file)) {
    std::string known;
    for (const auto& n : BudgetNames(task_dir)) known += (known.empty() ? "" : ", ") + n;
    throw Error("unknown budget '" + std::string(name) + "' for task '" +
                task_dir.filename().string() + "'; known: " + (known.empty() ? "(none)" : known) +
                " (in " + file.parent_path().string() + ")");
  }
  return ParseBudget(ReadFile(file), file.string(), std::string(name));
}

std::string Budget::ToYaml() const {
  std::ostringstream y;
  y << "rollout: {envs: " << envs << ", steps: " << rollout_steps
    << ", distill_steps: " << distill_steps << ", minibatch: " << minibatch << "}\n"
    << "epochs: {critic: " << critic_epochs << ", actor: " << actor_epochs
    << ", monitor: " << monitor_epochs << "}\n"
    << "batches: {stage1: " << stage1_batches << ", stage2: " << stage2_batches
    << ", stage3: " << stage3_batches << "}\n"
    << "networks:\n"
    << "  actor: {depth: " << actor.depth << ", width: " << actor.width << "}\n"
    << "  critic: {depth: " << critic.depth << ", width: " << critic.width << "}\n"
    << "  monitor: {depth: " << monitor.depth << ", width: " << monitor.width << "}\n"
    << "  value_bins: " << value_bins << "\n"
    << "  value_support: " << FormatNumber(value_support) << "\n"
    << "ppo: {gamma: " << FormatNumber(gamma) << ", gae_lambda: " << FormatNumber(gae_lambda)
    << ", clip: " << FormatNumber(clip) << ", entropy: " << FormatNumber(entropy)
    << (target_kl > 0.0 ? ", target_kl: " + FormatNumber(target_kl) : std::string()) << "}\n"
    << "optimizer: {lr: " << FormatNumber(lr) << ", beta1: " << FormatNumber(beta1)
    << ", beta2: " << FormatNumber(beta2) << ", weight_decay: " << FormatNumber(weight_decay)
    << ", grad_clip: " << FormatNumber(grad_clip) << "}\n"
    << "schedule: {actor_warmup: " << actor_warmup << ", actor_cooldown: " << actor_cooldown
    << ", critic_warmup: " << critic_warmup << ", monitor_warmup: " << monitor_warmup << "}\n"
    << "evaluation: {every: " << eval_every << ", episodes: " << eval_episodes << "}\n"
    << (plateau_max_stage1 > 0 ? "plateau: {segment: " + std::to_string(plateau_segment) +
                                     ", min_gain: " + FormatNumber(plateau_min_gain) +
                                     ", max_stage1: " + std::to_string(plateau_max_stage1) + "}\n"
                               : std::string())
    << (obs_winsor > 0.0 ? "obs_norm: {winsor: " + FormatNumber(obs_winsor) + "}\n" : std::string())
    << (aux_state > 0.0 ? "aux: {state: " + FormatNumber(aux_state) + "}\n" : std::string())
    << "seeds: " << seeds << "\n"
    << "shaping_k: " << FormatNumber(shaping_k) << "\n";
  return y.str();
}

}  // namespace lemca::rl
