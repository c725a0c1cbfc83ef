#include "jobs/tree.h"

#include <cstdio>

#include "engine/core/yaml_io.h"
#include "engine/io/artifacts.h"

namespace lemca::jobs {

std::string RunTree::GenName(int g) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "gen_%03d", g);
  return buf;
}

DesignMetrics ReadDesignMetrics(const fs::path& metrics_h5) {
  const io::MetricsSummary s = io::ReadMetrics(metrics_h5);
  DesignMetrics m;
  m.J_mean = s.J_mean;
  m.J_std = s.J_std;
  m.R_per_step = s.R_per_step_mean;
  m.R_per_step_std = s.R_per_step_std;
  m.R_per_episode = s.R_per_episode_mean;
  m.episodes = static_cast<int>(s.episodes);
  m.cost_structure = s.cost_structure;
  m.mode_names = s.mode_names;
  m.mode_occupancy = s.mode_occupancy;
  m.J_oracle_ratio = s.J_oracle_ratio;
  m.task_metrics = s.task_metrics;
  m.feedback = s.feedback;
  return m;
}

std::string MetricsDigest(const fs::path& metrics_h5) {
  const DesignMetrics m = ReadDesignMetrics(metrics_h5);
  std::string d;
  auto add = [&d](const std::string& key, double v) { d += key + "=" + FormatNumber(v) + "\n"; };
  add("J_mean", m.J_mean);
  add("J_std", m.J_std);
  add("R_per_step", m.R_per_step);
  add("R_per_step_std", m.R_per_step_std);
  add("R_per_episode", m.R_per_episode);
  add("episodes", m.episodes);
  d += "cost_structure=" + m.cost_structure + "\n";
  for (size_t i = 0; i < m.mode_names.size(); ++i) {
    add("occupancy:" + m.mode_names[i], i < m.mode_occupancy.size() ? m.mode_occupancy[i] : -1.0);
  }
  if (m.J_oracle_ratio) add("J_oracle_ratio", *m.J_oracle_ratio);
  for (const auto& [name, value] : m.task_metrics) add(name, value);
  // the feedback the designers read (an older file without it digests as before).
  if (m.feedback) {
    const io::Feedback& f = *m.feedback;
    add("feedback:steps_to_first_reward", f.steps_to_first_reward_mean);
    add("feedback:never_rewarded", f.never_rewarded_fraction);
    for (const io::ModeFeedback& mode : f.modes) {
      const std::string k = "feedback:" + mode.name + ":";
      add(k + "dwell_mean", mode.dwell_mean);
      add(k + "switches_per_episode", mode.switches_per_episode);
      add(k + "reward_rate", mode.reward_rate);
      add(k + "cost_share", mode.cost_share);
      add(k + "reward_lost", static_cast<double>(mode.reward_lost));
      add(k + "delta_disagreement", mode.delta_disagreement);
      for (size_t i = 0; i < mode.quantiles.size(); ++i) {
        add(k + "quantile:" + std::to_string(i), mode.quantiles[i]);
      }
      for (size_t i = 0; i < mode.rewarded_range.size(); ++i) {
        add(k + "rewarded:" + std::to_string(i), mode.rewarded_range[i]);
      }
    }
  }
  return d;
}

}  // namespace lemca::jobs
