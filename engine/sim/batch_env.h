// The batch engine (SPEC §4): E environments of one task under one design, stepped in
// parallel with tbb::parallel_for over fixed chunks, with structure-of-arrays buffers.
//
// One step of env i (the paper's Algorithm 1, Rollout):
//   cost_i = C(Γ(σ_t))                    the mode active during the step
//   s_{t+1}, r_t = task.Step(s_t, a_t)    dynamics and reward
//   σ_{t+1} = δ(σ_t, s_{t+1})             privileged transitions (or next_modes[i] if given)
//   o_{t+1} = Γ(σ_{t+1})(s_{t+1})         the (new) mode's sensors, zero-padded to obs_dim
// A task whose variables read the sensors (VariableSource::kReadings) is observed through
// σ_t first, its variables come from those readings, and the new mode's sensors are read
// only when σ_{t+1} != σ_t; at reset the first mode's readings give the variables of ν(s_0).
// At the horizon the episode is truncated (terminated stays the task's), final_priv keeps
// the privileged state of s_{t+1} (final_metrics the task's episode metrics), and the env
// auto-resets in the same Step: new s_0, new initial mode ν(s_0), fresh observation.
// With BatchConfig::final_observation the ended episode's o_{t+1} and σ_{t+1} are built
// first, as if it went on, into final_obs / final_modes (an offline dataset's T+1-th
// observation); they are read on copies of the env's sensor and history streams, and the
// reset rewrites what else they touched, so the option changes no stream and no other result.
//
// History across mode switches (the paper's fixed-length FIFO buffer): a mode that keeps more
// than its newest reading (history h > 1) has its FIFO kept current while another mode is
// active, one reading per step of each of its sensors, so a mode entered mid-episode sees its
// last h readings (rates included) from its first step. Those readings are not charged (the
// cost is the active mode's); they only exist in simulation, as in the paper's fixed-shape
// buffers. A mode whose sensors all have h = 1 needs no FIFO: its entry reads the current
// reading, as before, and a single-mode design never switches.
//
// Reproducibility: env i draws from four lemca::Rng streams, all keyed by (seed, i):
// dynamics (seed, i, 0), sensor noise (seed, i, 1), resets (seed, i, 2) and the readings of
// inactive modes' FIFOs (seed, i, 3). Results are
// bit-identical for any thread count, and two designs run with the same seed see the same
// initial states and the same actuation noise for the same actions.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/core/rng.h"
#include "engine/design/design.h"
#include "engine/design/task_info.h"
#include "engine/sim/task_env.h"

namespace lemca {

class ModeMachine;
class ModeObservation;

struct BatchConfig {
  int num_envs = 1024;  // E
  uint64_t seed = 0;
  bool training = true;            // passed to TaskEnv::Reset
  std::string cost_structure;      // "" = the task's default (first listed)
  int chunk_size = 64;             // envs per tbb task; fixed, so per-chunk state is deterministic
  bool full_state_obs = false;     // oracle: obs = privileged state, one mode of cost 0, no design
  bool final_observation = false;  // keep o_{t+1}, σ_{t+1} of ended episodes (final_obs)
};

class BatchEnv {
 public:
  // `design` has its defaults applied and is validated for `info` (full_state_obs ignores it).
  // Only the task must outlive the BatchEnv (info and design are read here and copied).
  // Throws lemca::Error on a sensor the task cannot build, a width mismatch, or a bad config.
  BatchEnv(const TaskEnv& task, const TaskInfo& info, const Design& design,
           const BatchConfig& config);
  ~BatchEnv();
  BatchEnv(const BatchEnv&) = delete;
  BatchEnv& operator=(const BatchEnv&) = delete;

  // Resets every env: s_0, σ_0 = ν(s_0), o_0. Clears rewards, costs and flags. Streams are
  // not rewound: a second Reset draws new start states.
  void Reset();

  // One step of every env. `actions` (E, act_dim) in [-1, 1]; `next_modes` (E) or nullptr
  // (privileged δ). Throws lemca::Error on a non-finite action or an out-of-range mode.
  void Step(const float* actions, const int32_t* next_modes = nullptr);

  const TaskEnv& task() const { return task_; }
  int num_envs() const { return num_envs_; }
  int obs_dim() const { return obs_dim_; }  // W: the widest mode (0 when every mode is blind)
  int act_dim() const { return act_dim_; }
  int priv_dim() const { return priv_dim_; }
  int num_vars() const { return num_vars_; }
  int num_modes() const { return static_cast<int>(mode_costs_.size()); }
  int horizon() const { return horizon_; }
  // the key of env i's reset stream, Rng(seed, i, 2): its start states are the task's Reset
  // on Rng(reset_key(i)), one draw per episode.
  uint64_t reset_key(int i) const;
  const std::string& cost_structure() const { return cost_structure_; }
  const std::vector<double>& mode_costs() const { return mode_costs_; }   // (num_modes)
  const std::vector<int>& mode_obs_dims() const { return mode_widths_; }  // (num_modes)
  const std::vector<std::string>& mode_names() const { return mode_names_; }
  const std::vector<std::string>& episode_metric_names() const { return metric_names_; }

  // buffers after the last Reset/Step (state after any auto-reset unless noted).
  std::span<const float> obs() const { return obs_; }        // (E, W)
  std::span<const int32_t> modes() const { return modes_; }  // (E) σ_{t+1}
  // (E) δ(σ_t, s_{t+1}): the design's rule, also when next_modes chose σ_{t+1}; -1 where the
  // episode ended (and after Reset).
  std::span<const int32_t> delta_modes() const { return delta_modes_; }
  std::span<const float> priv() const { return priv_; }              // (E, P)
  std::span<const float> final_priv() const { return final_priv_; }  // (E, P) s_{t+1} pre-reset
  // with BatchConfig::final_observation, where the episode ended in the last Step: the
  // observation of s_{t+1} pre-reset and its mode σ_{t+1}; elsewhere obs and modes (empty
  // without the option).
  bool keeps_final_observation() const { return final_observation_; }
  std::span<const float> final_obs() const { return final_obs_; }             // (E, W)
  std::span<const int32_t> final_modes() const { return final_modes_; }       // (E)
  std::span<const float> rewards() const { return rewards_; }                 // (E) r_t
  std::span<const float> costs() const { return costs_; }                     // (E) C(Γ(σ_t))
  std::span<const uint8_t> terminated() const { return terminated_; }         // (E)
  std::span<const uint8_t> truncated() const { return truncated_; }           // (E)
  std::span<const double> vars() const { return vars_; }                      // (E, V)
  std::span<const int32_t> episode_step() const { return episode_step_; }     // (E) steps so far
  std::span<const double> episode_return() const { return episode_return_; }  // (E) running
  std::span<const double> episode_cost() const { return episode_cost_; }      // (E) running
  // the state of env i after the last Reset/Step, read-only (a task's own recorders, e.g.
  // clutter-nav's obstacle tracks).
  const EnvInstance& instance(int i) const { return *envs_[i]; }
  // totals of the episode that ended in the last Step (valid where terminated|truncated).
  std::span<const double> final_return() const { return final_return_; }    // (E)
  std::span<const double> final_cost() const { return final_cost_; }        // (E)
  std::span<const double> final_metrics() const { return final_metrics_; }  // (E, M) task's

 private:
  void ResetEnv(int i, ModeMachine* machine);
  void StepChunk(int chunk, const float* actions, const int32_t* next_modes);
  // after a step of env i that did not end its episode: σ_{t+1} and o_{t+1} from s_{t+1}.
  void Transition(int i, int mode, ModeMachine* machine, const int32_t* next_modes);
  // the same for an episode that ended, into final_obs / final_modes, on copies of env i's
  // sensor and history streams (called before its reset).
  void FinalObservation(int i, int mode, ModeMachine* machine, const int32_t* next_modes);
  // keeps final_obs / final_modes equal to obs / modes where no episode ended.
  void CopyFinal(int i);
  void Observe(int i, int mode, bool entered);
  // after a step of env i from mode σ_t to σ_{t+1}: observes σ_{t+1} (resuming its FIFO when
  // it was entered) and keeps every inactive mode's FIFO current.
  void ObserveStep(int i, int mode, int next);
  // at an episode's start: every inactive mode's FIFO holds its first reading.
  void FillHistories(int i, int active);
  float* History(int i, int mode) {  // (W_mode) env i's FIFO of an inactive mode
    return hist_[mode].data() + size_t(i) * mode_widths_[mode];
  }
  void ReadingVariables(int i, int mode);

  const TaskEnv& task_;
  int num_envs_, chunk_size_, num_chunks_;
  int obs_dim_ = 0, act_dim_, priv_dim_, num_vars_, horizon_, num_metrics_;
  uint64_t seed_;
  bool training_, full_state_, final_observation_;
  bool reading_vars_;             // the task's variables read the current mode's sensors
  std::vector<Mode> modes_spec_;  // (num_modes) the design's modes, for ReadingVariables
  std::string cost_structure_;
  std::vector<double> mode_costs_;
  std::vector<int> mode_widths_;
  std::vector<std::string> mode_names_, metric_names_;
  std::vector<std::unique_ptr<ModeObservation>> mode_obs_;  // (num_modes); empty if full state
  std::vector<std::unique_ptr<ModeMachine>> machines_;      // (num_chunks); empty if full state

  std::vector<std::unique_ptr<EnvInstance>> envs_;                   // (E)
  std::vector<Rng> dyn_rng_, sensor_rng_, reset_rng_, history_rng_;  // (E) each
  // (num_modes) of (E, W_mode): the FIFOs of modes with history > 1 in a multi-mode design;
  // empty for every other mode (and for the oracle's one mode). The active mode's FIFO is its
  // observation row.
  std::vector<std::vector<float>> hist_;

  std::vector<float> action_scratch_;  // (num_chunks, A) clamped actions
  std::vector<float> obs_, priv_, final_priv_, rewards_, costs_;
  std::vector<int32_t> modes_, delta_modes_, episode_step_;
  std::vector<uint8_t> terminated_, truncated_;
  std::vector<double> vars_, episode_return_, episode_cost_, final_return_, final_cost_;
  std::vector<double> final_metrics_;
  std::vector<float> final_obs_;      // (E, W) with final_observation_, else empty
  std::vector<int32_t> final_modes_;  // (E) with final_observation_, else empty
};

}  // namespace lemca
