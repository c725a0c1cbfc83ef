#include "engine/eval/feedback.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "engine/core/check.h"

namespace lemca::eval {
namespace {

// running sums of one mode over all episodes.
struct ModeTally {
  int64_t steps = 0, stays = 0, exits = 0, lost = 0;
  int64_t transitions = 0, disagreements = 0;  // steps with a next step and a δ mode
  double reward = 0.0, cost = 0.0;
  std::vector<std::vector<float>> values;        // (V) the variable's values over the mode's steps
  std::vector<double> rewarded_lo, rewarded_hi;  // (V) its range where reward was earned
};

}  // namespace

double Quantile(std::vector<float>* values, double q) {
  if (values->empty()) return std::nan("");
  const double h = q * static_cast<double>(values->size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(h));
  // the order statistics lo and lo + 1 (the smallest of those above lo), in linear time.
  std::nth_element(values->begin(), values->begin() + lo, values->end());
  const double a = (*values)[lo];
  const double b =
      lo + 1 < values->size() ? *std::min_element(values->begin() + lo + 1, values->end()) : a;
  return a + (h - static_cast<double>(lo)) * (b - a);
}

io::Feedback ComputeFeedback(const io::RolloutsInfo& info,
                             const std::vector<io::EpisodeRecord>& episodes) {
  const int num_modes = static_cast<int>(info.mode_names.size());
  const size_t num_vars = info.variable_names.size();
  std::vector<ModeTally> tally(num_modes);
  for (ModeTally& m : tally) {
    m.values.resize(num_vars);
    m.rewarded_lo.assign(num_vars, std::numeric_limits<double>::infinity());
    m.rewarded_hi.assign(num_vars, -std::numeric_limits<double>::infinity());
  }
  bool have_vars = !episodes.empty(), have_delta = !episodes.empty();
  int64_t rewarded = 0, first_reward_steps = 0, total_steps = 0;
  double total_cost = 0.0;

  for (const io::EpisodeRecord& e : episodes) {
    const int64_t T = e.steps();
    const bool vars = !e.variables.empty() && num_vars > 0;
    const bool delta = !e.delta_modes.empty();
    have_vars = have_vars && vars;
    have_delta = have_delta && delta;
    int64_t first_reward = -1;
    for (int64_t t = 0; t < T; ++t) {
      const int m = e.modes[t];
      if (m < 0 || m >= num_modes) {
        throw Error("feedback: episode " + std::to_string(e.index) + " step " + std::to_string(t) +
                    ": mode index " + std::to_string(m) + " outside [0, " +
                    std::to_string(num_modes) + ")");
      }
      ModeTally& k = tally[m];
      ++k.steps;
      k.reward += e.rewards[t];
      k.cost += e.costs[t];
      total_cost += e.costs[t];
      if (t == 0 || e.modes[t - 1] != m) ++k.stays;
      if (t + 1 < T && e.modes[t + 1] != m) ++k.exits;
      if (t > 0 && e.rewards[t] <= 0.0f && e.rewards[t - 1] > 0.0f) ++k.lost;
      if (first_reward < 0 && e.rewards[t] > 0.0f) first_reward = t + 1;
      if (delta && t + 1 < T && e.delta_modes[t] >= 0) {
        ++k.transitions;
        if (e.modes[t + 1] != e.delta_modes[t]) ++k.disagreements;
      }
      if (vars) {
        // the state a rewarded step reached: where that reward was earned.
        const bool earned = t > 0 && e.rewards[t - 1] > 0.0f;
        for (size_t v = 0; v < num_vars; ++v) {
          const float value = e.variables[t * num_vars + v];
          k.values[v].push_back(value);
          if (earned) {
            k.rewarded_lo[v] = std::min(k.rewarded_lo[v], double(value));
            k.rewarded_hi[v] = std::max(k.rewarded_hi[v], double(value));
          }
        }
      }
    }
    total_steps += T;
    if (first_reward > 0) {
      ++rewarded;
      first_reward_steps += first_reward;
    }
  }

  io::Feedback f;
  f.variable_names = info.variable_names;
  f.learned_switching = info.learned_switching;
  f.episodes = static_cast<int64_t>(episodes.size());
  if (rewarded > 0) f.steps_to_first_reward_mean = double(first_reward_steps) / double(rewarded);
  if (f.episodes > 0)
    f.never_rewarded_fraction = double(f.episodes - rewarded) / double(f.episodes);
  for (int m = 0; m < num_modes; ++m) {
    ModeTally& k = tally[m];
    io::ModeFeedback mf;
    mf.name = info.mode_names[m];
    mf.steps = k.steps;
    mf.occupancy = total_steps > 0 ? double(k.steps) / double(total_steps) : 0.0;
    if (k.stays > 0) mf.dwell_mean = double(k.steps) / double(k.stays);
    if (f.episodes > 0) mf.switches_per_episode = double(k.exits) / double(f.episodes);
    if (k.steps > 0) mf.reward_rate = k.reward / double(k.steps);
    mf.cost_share = total_cost > 0.0 ? k.cost / total_cost : 0.0;
    mf.reward_lost = k.lost;
    if (num_modes > 1 && have_delta && k.transitions > 0) {
      mf.delta_disagreement = double(k.disagreements) / double(k.transitions);
    }
    // rows q10 q50 q90, one column per variable.
    if (have_vars) {
      mf.quantiles.assign(3 * num_vars, 0.0);
      for (size_t v = 0; v < num_vars; ++v) {
        for (int q = 0; q < 3; ++q) {
          mf.quantiles[q * num_vars + v] = Quantile(&k.values[v], io::kFeedbackQuantiles[q]);
        }
      }
      // rows min, max where reward was earned; NaN when no rewarded step reached the mode.
      mf.rewarded_range.assign(2 * num_vars, std::nan(""));
      for (size_t v = 0; v < num_vars; ++v) {
        if (k.rewarded_lo[v] > k.rewarded_hi[v]) continue;
        mf.rewarded_range[v] = k.rewarded_lo[v];
        mf.rewarded_range[num_vars + v] = k.rewarded_hi[v];
      }
    }
    f.modes.push_back(std::move(mf));
  }
  return f;
}

io::Feedback FeedbackFromRollouts(const std::filesystem::path& rollouts_h5) {
  const io::RolloutsReader reader(rollouts_h5);
  std::vector<io::EpisodeRecord> episodes;
  episodes.reserve(static_cast<size_t>(reader.count()));
  for (int64_t index : reader.indices()) episodes.push_back(reader.Read(index));
  return ComputeFeedback(reader.info(), episodes);
}

}  // namespace lemca::eval
