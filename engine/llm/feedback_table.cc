#include "engine/llm/feedback_table.h"

#include <cmath>
#include <cstdio>

namespace lemca::llm {
namespace {

std::string Num(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

std::string Percent(double v) { return std::isfinite(v) ? Num(100.0 * v) + " %" : "-"; }

}  // namespace

std::string FormatFeedback(const std::optional<io::Feedback>& feedback) {
  if (!feedback) return kFeedbackNotRecorded;
  const io::Feedback& f = *feedback;
  std::string out = "Feedback from " + std::to_string(f.episodes) + " evaluation episodes (modes " +
                    (f.learned_switching ? "switched by the learned monitors" : "switched by δ") +
                    "):\n";
  out += "- steps to the first reward: " + Num(f.steps_to_first_reward_mean) +
         " (mean over the episodes that got any)\n";
  out += "- episodes that never got a reward: " + Percent(f.never_rewarded_fraction) + "\n\n";

  // one row per mode; a column of 10/50/90 % quantiles per predicate variable, then the
  // variable's range over the mode's states where reward was earned.
  out +=
      "| mode | occupancy | dwell (steps) | switches out / episode | reward / step | "
      "cost share | reward lost here / episode | differs from δ |";
  for (const std::string& v : f.variable_names) {
    out += " " + v + " q10 / q50 / q90 (range where rewarded) |";
  }
  out += "\n|---|---|---|---|---|---|---|---|";
  for (size_t v = 0; v < f.variable_names.size(); ++v) out += "---|";
  out += "\n";
  const double episodes = f.episodes > 0 ? static_cast<double>(f.episodes) : 1.0;
  for (const io::ModeFeedback& m : f.modes) {
    out += "| " + m.name + " | " + Percent(m.occupancy) + " | " + Num(m.dwell_mean) + " | " +
           Num(m.switches_per_episode) + " | " + Num(m.reward_rate) + " | " +
           Percent(m.cost_share) + " | " + Num(double(m.reward_lost) / episodes) + " | " +
           Percent(m.delta_disagreement) + " |";
    for (size_t v = 0; v < f.variable_names.size(); ++v) {
      if (!m.has_quantiles()) {
        out += " - |";
        continue;
      }
      const int i = static_cast<int>(v);
      out += " " + Num(m.Quantile(0, i)) + " / " + Num(m.Quantile(1, i)) + " / " +
             Num(m.Quantile(2, i));
      if (m.has_rewarded_range() && !std::isnan(m.Rewarded(0, i))) {
        out += " (" + Num(m.Rewarded(0, i)) + " .. " + Num(m.Rewarded(1, i)) + ")";
      } else if (m.has_rewarded_range()) {
        out += " (never rewarded)";
      }
      out += " |";
    }
    out += "\n";
  }
  return out;
}

}  // namespace lemca::llm
