// The units and descriptions a lemca file carries beside its values (field_docs.h).
#include "engine/io/field_docs.h"

#include <hdf5.h>

#include <regex>

#include "engine/io/h5_error.h"

namespace lemca::io {
namespace {

// (generated from artifacts/README.md's tables once; tests/jobs/artifact_docs_test.cc keeps
// the two equal.)
// metrics.h5
const FieldDoc kMetricsDocs[] = {
    {"/summary@J_mean", "J", "mean performance J over the evaluation episodes"},
    {"/summary@J_std", "J", "its standard deviation"},
    {"/summary@R_per_step_mean", "R/step",
     "resource cost R(D) per step: the mean per-step cost of the visited modes"},
    {"/summary@R_per_step_std", "R/step", "its standard deviation over episodes"},
    {"/summary@R_per_episode_mean", "R/episode",
     "R(D) per episode: the mean over episodes of the summed per-step cost"},
    {"/summary@episodes", "count", "number of evaluation episodes"},
    {"/summary@J_oracle_ratio", "ratio", "J / J of the task's oracle"},
    {"/summary@success_rate", "fraction",
     "clutter-nav only: fraction of episodes that reach the goal"},
    {"/summary@inv_cpt90", "1/step", "clutter-nav only: 1 / 90th-percentile completion time"},
    {"/summary/mode_occupancy", "fraction", "fraction of steps spent in each mode"},
    {"/per_seed.seed", "", "training seed"},
    {"/per_seed.J_mean", "J",
     "J of that seed's kept checkpoint, from training's evaluation (eval_episodes episodes), not "
     "the /summary evaluation"},
    {"/per_seed.J_std", "J", "its standard deviation over those episodes"},
    {"/per_seed.R_per_step_mean", "R/step", "its mean per-step cost"},
    {"/per_seed.best_iter", "iterations",
     "training iteration of the kept checkpoint (-1 if unknown)"},
    {"/sequential@confidence", "fraction",
     "confidence of the whole decision (all looks and tests)"},
    {"/sequential@look", "episodes", "episodes between looks"},
    {"/sequential@max_episodes", "episodes",
     "episodes the evaluation would have run (/summary@episodes is those it ran)"},
    {"/sequential@alpha", "fraction", "level of each interval: (1 - confidence) / (looks x tests)"},
    {"/sequential@verdict", "",
     "feasible or infeasible (settled by the bounds), undecided (every episode run; the estimates "
     "decide)"},
    {"/sequential@test_names", "",
     "the task's feasibility proportions (clutter-nav: success, collision_rate_within_target)"},
    {"/sequential@test_hits", "count", "episodes counted by each test"},
    {"/sequential@test_n", "count", "episodes each test saw"},
    {"/sequential@test_bar", "fraction", "the proportion feasibility needs"},
    {"/sequential@test_lo", "fraction",
     "Clopper-Pearson lower bound at the last look (level 1 - alpha)"},
    {"/sequential@test_hi", "fraction", "its upper bound"},
    {"/feedback@learned_switching", "",
     "1: the controller chose the modes (learned monitors); 0: δ did"},
    {"/feedback/episodes@count", "count", "episodes the statistics cover"},
    {"/feedback/episodes@steps_to_first_reward_mean", "steps",
     "steps until the first reward > 0 (that step included), mean over the episodes that got any; "
     "NaN when none did"},
    {"/feedback/episodes@never_rewarded_fraction", "fraction",
     "fraction of episodes without any reward > 0 (point-to-disk: never reaching the disk)"},
    {"/feedback/modes/<mode>@index", "", "mode index"},
    {"/feedback/modes/<mode>@steps", "steps", "steps spent in the mode (all episodes)"},
    {"/feedback/modes/<mode>@occupancy", "fraction",
     "fraction of all steps (as /summary/mode_occupancy)"},
    {"/feedback/modes/<mode>@dwell_mean", "steps",
     "mean length of a stay (consecutive steps in the mode), steps; NaN when never entered"},
    {"/feedback/modes/<mode>@switches_per_episode", "1/episode",
     "transitions out of the mode per episode"},
    {"/feedback/modes/<mode>@reward_rate", "reward/step",
     "mean reward per step in the mode; NaN when never entered"},
    {"/feedback/modes/<mode>@cost_share", "fraction",
     "the mode's share of the summed cost (0 when the design costs nothing)"},
    {"/feedback/modes/<mode>@reward_lost", "steps",
     "steps in the mode whose reward is <= 0 right after a step with reward > 0"},
    {"/feedback/modes/<mode>@delta_disagreement", "fraction",
     "fraction of the mode's steps that have a next step where the next mode differs from δ on the "
     "same step; NaN for one-mode designs or rollouts without delta_modes (0 when δ switches)"},
    {"/feedback/modes/<mode>/variable_quantiles", "task units",
     "rows: the 10/50/90 % quantiles (numpy's linear rule) of each variable over the mode's steps; "
     "NaN when never entered"},
    {"/feedback/modes/<mode>/variable_quantiles@quantiles", "fraction", "[0.1, 0.5, 0.9]"},
    {"/feedback/modes/<mode>/rewarded_range", "task units",
     "rows: the least and the largest value of each variable over the mode's states that a step "
     "with reward > 0 reached (step t in the mode with reward at t − 1 > 0: where reward is "
     "earned; point-to-disk: r < 0.01); NaN when none"},
};

// rollouts.h5
const FieldDoc kRolloutsDocs[] = {
    {"/@episodes", "count", "number of /episode_<i> groups"},
    {"/@total_steps", "steps", "sum of the episodes' steps"},
    {"/@action_dim", "", "A"},
    {"/@privileged_dim", "", "P, the width of the critic's privileged state"},
    {"/@obs_width", "", "O, the design's zero-padded observation width (the widest mode)"},
    {"/@learned_switching", "",
     "1: the controller chose the next modes (learned monitors); 0: δ did (absent in older files)"},
};

// train.h5
const FieldDoc kTrainDocs[] = {
    {"/iterations.seed", "", "training seed"},
    {"/iterations.stage", "", "MSC-PPO stage: 1, 2 or 3 (I, II, III)"},
    {"/iterations.iter", "iterations",
     "iteration within the stage; 0 is the evaluation of the stage's starting weights"},
    {"/iterations.env_steps", "steps", "environment steps this seed has taken so far (all stages)"},
    {"/iterations.wall_s", "s", "seconds since the design's training began"},
    {"/iterations.cpu_s", "s",
     "cpu seconds (user + system, every thread) of the training process since training began; "
     "NaN in files written before it existed"},
    {"/iterations.J_eval", "J",
     "J of the iteration's evaluation (budget's eval_episodes episodes); NaN when the iteration "
     "was not evaluated"},
    {"/iterations.R_per_step", "R/step", "mean per-step cost of the iteration's training batch"},
    {"/iterations.policy_loss", "",
     "PPO clipped surrogate loss (stages I and III; NaN in stage II and on iteration 0)"},
    {"/iterations.value_loss", "", "critic loss (as policy_loss)"},
    {"/iterations.monitor_loss", "", "monitor distillation loss (stage II only; NaN elsewhere)"},
    {"/iterations.entropy", "nats", "mean policy entropy, nats (as policy_loss)"},
    {"/iterations.approx_kl", "nats", "approximate KL divergence of the update (as policy_loss)"},
    {"/iterations.clip_frac", "fraction",
     "fraction of samples the PPO ratio clip hit (as policy_loss)"},
    {"/iterations.monitor_acc", "fraction",
     "stage II: the monitors' accuracy against δ's labels on the fresh batch; NaN elsewhere"},
    {"/iterations.monitor_recall", "fraction",
     "stage II, on the fresh batch before its update: the worst recall over the transitions σ -> τ "
     "(σ != τ) the batch's δ labels contain; NaN elsewhere"},
    {"/iterations.monitor_precision", "fraction", "the same, the worst precision"},
    {"/iterations.R_eval", "R/step", "the evaluation's resource cost per step, with J_eval"},
    {"/iterations.occ_drift", "fraction",
     "stage III evaluations: total-variation distance of the evaluation's mode occupancy from the "
     "stage-I best evaluation's (under δ); 0 = the learned switching keeps δ's split"},
    {"/iterations.occ_<mode>", "fraction",
     "one column per mode: the fraction of the iteration's training steps spent in the mode"},
    {"/evaluations.seed", "", "training seed"},
    {"/evaluations.stage", "", "MSC-PPO stage: 1, 2 or 3 (I, II, III)"},
    {"/evaluations.iter", "iterations",
     "iteration within the stage; 0 is the evaluation of the stage's starting weights"},
    {"/evaluations.env_steps", "steps",
     "environment steps this seed has taken so far (all stages)"},
    {"/evaluations.wall_s", "s", "seconds since the design's training began"},
    {"/evaluations.cpu_s", "s",
     "cpu seconds of the training process since training began: J_eval against cpu_s is the "
     "learning curve per cpu-second"},
    {"/evaluations.J_eval", "J", "J of the evaluation, never NaN"},
    {"/evaluations.R_eval", "R/step", "its resource cost per step"},
    {"/evaluations.occ_drift", "fraction",
     "stage III evaluations: total-variation distance of the evaluation's mode occupancy from the "
     "stage-I best evaluation's (under δ); 0 = the learned switching keeps δ's split (NaN outside "
     "stage III)"},
};

// archive.h5
const FieldDoc kArchiveDocs[] = {
    {"/@rows", "count", "number of rows"},
    {"/designs.generation", "", "generation the design was evaluated in (0 = seeds)"},
    {"/designs.parent_generation", "", "generation of the parent (-1 for seeds)"},
    {"/designs.J_mean", "J", "J, as /summary@J_mean of the design's metrics.h5"},
    {"/designs.J_std", "J", "its standard deviation"},
    {"/designs.R_per_step", "R/step", "R per step, as /summary@R_per_step_mean"},
    {"/designs.R_per_episode", "R/episode", "R per episode, as /summary@R_per_episode_mean"},
    {"/designs.feasible", "", "J meets the target ε"},
    {"/designs.valid", "", "the design passed validation"},
    {"/designs.wall_s", "s", "seconds spent synthesizing and evaluating it"},
    {"/designs.R_per_step_std", "R/step",
     "R per step's standard deviation over episodes; NaN where the design has no metrics"},
    {"/designs.J_oracle_ratio", "ratio", "as in metrics.h5"},
    {"/designs.success_rate", "fraction", "clutter-nav only, as in metrics.h5"},
    {"/designs.inv_cpt90", "1/step", "clutter-nav only, as in metrics.h5"},
};

template <size_t N>
std::vector<FieldDoc> Of(const FieldDoc (&docs)[N]) {
  return std::vector<FieldDoc>(docs, docs + N);
}

// a README path pattern as a regex: <mode>, <i>, <net> stand for any name.
std::regex PatternOf(std::string_view path) {
  static const std::regex placeholder("<(mode|i|net)>");
  static const std::regex special("[.^$|()\\[\\]{}*+?\\\\]");
  std::string text(path), out;
  std::sregex_token_iterator it(text.begin(), text.end(), placeholder, {-1, 0}), end;
  for (; it != end; ++it) {
    const std::string piece = *it;
    out += std::regex_match(piece, placeholder) ? "[^/@]+"
                                                : std::regex_replace(piece, special, "\\$&");
  }
  return std::regex(out);
}

class Describer {
 public:
  explicit Describer(const std::vector<FieldDoc>& docs) {
    for (const FieldDoc& d : docs) patterns_.emplace_back(PatternOf(d.path), &d);
  }

  const FieldDoc* Find(const std::string& path) const {
    for (const auto& [regex, doc] : patterns_) {
      if (std::regex_match(path, regex)) return doc;
    }
    return nullptr;
  }

  // every documented value under `group` (its attributes, datasets, table columns).
  void Walk(h5::Group& group, const std::string& path, bool deep) const {
    Attributes(group, path == "/" ? "" : path);
    if (!deep) return;
    for (const std::string& name : group.Children()) {
      const std::string child = (path == "/" ? "" : path) + "/" + name;
      if (group.IsGroup(name)) {
        h5::Group g = group.OpenGroup(name);
        Walk(g, child, deep);
        continue;
      }
      h5::Dataset ds = group.OpenDataset(name);
      Attributes(ds, child);
      if (ds.dtype() == "compound") {
        std::vector<std::string> units, descriptions;
        bool any = false;
        for (const std::string& field : FieldNames(ds)) {
          const FieldDoc* doc = Find(child + "." + field);
          units.push_back(doc ? doc->units : "");
          descriptions.push_back(doc ? doc->description : "");
          any = any || doc;
        }
        if (any) {
          ds.SetStrings(kUnitsAttr, units);
          ds.SetStrings(kDescriptionAttr, descriptions);
        }
      } else if (const FieldDoc* doc = Find(child)) {
        ds.SetString(kUnitsAttr, doc->units);
        ds.SetString(kDescriptionAttr, doc->description);
      }
    }
  }

 private:
  // the companions of each documented attribute: <name>.units, <name>.description.
  void Attributes(h5::Object& object, const std::string& path) const {
    for (const std::string& name : object.AttrNames()) {
      const FieldDoc* doc = Find((path.empty() ? "/" : path) + "@" + name);
      if (!doc) continue;
      object.SetString(name + kUnitsSuffix, doc->units);
      object.SetString(name + kDescriptionSuffix, doc->description);
    }
  }

  static std::vector<std::string> FieldNames(const h5::Dataset& ds) {
    h5::internal::Quiet();
    h5::Handle type(H5Dget_type(ds.id()));
    std::vector<std::string> names;
    const int n = H5Tget_nmembers(type.get());
    for (int i = 0; i < n; ++i) {
      char* name = H5Tget_member_name(type.get(), static_cast<unsigned>(i));
      names.emplace_back(name);
      H5free_memory(name);
    }
    return names;
  }

  std::vector<std::pair<std::regex, const FieldDoc*>> patterns_;
};

}  // namespace

const std::vector<FieldDoc>& FieldDocs(std::string_view file_kind) {
  static const std::vector<FieldDoc> metrics = Of(kMetricsDocs), rollouts = Of(kRolloutsDocs),
                                     train = Of(kTrainDocs), archive = Of(kArchiveDocs), none;
  return file_kind == "metrics.h5"    ? metrics
         : file_kind == "rollouts.h5" ? rollouts
         : file_kind == "train.h5"    ? train
         : file_kind == "archive.h5"  ? archive
                                      : none;
}

void DescribeValues(h5::Group& root, std::string_view file_kind, bool deep) {
  const Describer describer(FieldDocs(file_kind));
  describer.Walk(root, "/", deep);
}

}  // namespace lemca::io
