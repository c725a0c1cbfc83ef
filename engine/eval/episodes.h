// Evaluation episodes: every environment of a BatchEnv runs exactly one episode from reset
// under a Controller (engine/sim/controller.h): an MSC policy with deterministic actions and
// its learned monitors or the privileged δ, a planner per mode, ... J is the mean task return
// (never the training shaping); R is the per-step resource cost of the visited modes; the
// task's own episode metrics (TaskEnv::episode_metric_names) are kept per episode.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/io/artifacts.h"
#include "engine/sim/batch_env.h"
#include "engine/sim/controller.h"

namespace lemca::eval {

// Per-episode totals of one or more evaluation batches.
struct EpisodeStats {
  std::vector<double> returns;     // (episodes) task return
  std::vector<double> costs;       // (episodes) summed per-step cost
  std::vector<double> lengths;     // (episodes) steps
  std::vector<double> mode_steps;  // (num_modes) steps spent in each mode, all episodes
  std::vector<double> metrics;     // (episodes, M) the task's episode metrics

  int episodes() const { return static_cast<int>(returns.size()); }
  double J_mean() const;
  double J_std() const;            // population std over episodes
  double R_per_step_mean() const;  // mean over episodes of cost / steps
  double R_per_step_std() const;
  double R_per_episode_mean() const;
  std::vector<double> occupancy() const;  // (num_modes) fraction of all steps
  void Append(const EpisodeStats& other);
};

// What to keep of each episode for rollouts.h5; null = statistics only. An env built with
// BatchConfig::final_observation also fills each episode's final observation, mode and state.
struct EpisodeRecording {
  int keep_observations = 0;                // episodes (by env index) whose observations are kept
  int64_t first_index = 0;                  // /episode_<first_index + env>
  int64_t seed = 0;                         // recorded in each episode
  std::vector<io::EpisodeRecord> episodes;  // filled, one per env (variables, δ modes too)
  bool learned_switching = false;           // filled: the controller chose the modes
};

// Resets `env` and `controller` and runs one episode per environment. Throws lemca::Error
// "NaN in <where> (...)" on a non-finite observation or action.
EpisodeStats RunEpisodes(BatchEnv* env, Controller* controller, const char* where,
                         EpisodeRecording* recording = nullptr);

}  // namespace lemca::eval
