// A trained mode-switching controller as checkpoint.h5 (engine/io/checkpoint.h): per-mode
// actor and monitor parameters, the critic, every running normaliser, and what a reader
// needs to trust it (task, design yaml and fingerprint, budget, seeds, stage).
//
// Keys (ckpt:: below names the shared ones):
//   /modes/<mode>/actor/params, /modes/<mode>/monitor/params (+ layer_sizes)
//   /critic/params (+ layer_sizes), /critic/norm_mean, /critic/norm_var, /critic/norm_count
//   /normalizer/<mode>/{mean,var,count}, /optim/<net>/{m,v,step}
//   root attributes: config_yaml, design_yaml, design_fingerprint, seed, stage, iteration,
//   task, budget, cost_structure, oracle, obs_dim, act_dim, priv_dim,
//   num_modes, rl_format_version, J_eval, base_seed, seeds, monitor_input ("observation" |
//   "privileged"; absent = observation); /monitor_norm/{mean,var,count} for privileged ones
//   /per_seed/{seed,J_mean,J_std,R_per_step_mean,best_iter,best_stage} (double buffers)
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/design/design.h"
#include "engine/design/task_info.h"
#include "engine/io/artifacts.h"
#include "engine/io/checkpoint.h"
#include "engine/rl/budget.h"
#include "engine/rl/policy.h"

namespace lemca::rl {

inline constexpr int64_t kRlFormatVersion = 1;

// The checkpoint's key names. Modes and nets are single path components (no '/').
namespace ckpt {
inline constexpr const char* kCriticParams = "/critic/params";
inline constexpr const char* kConfigYaml = "/config_yaml";
inline constexpr const char* kDesignYaml = "/design_yaml";
inline constexpr const char* kDesignFingerprint = "/design_fingerprint";
inline constexpr const char* kSeed = "/seed";
inline constexpr const char* kStage = "/stage";
inline constexpr const char* kIteration = "/iteration";
std::string ActorParams(std::string_view mode);    // /modes/<mode>/actor/params
std::string MonitorParams(std::string_view mode);  // /modes/<mode>/monitor/params
// layer sizes of a net as an int list beside its params: <net group>/layer_sizes.
std::string LayerSizes(std::string_view params_key);
std::string OptimM(std::string_view net);            // /optim/<net>/m
std::string OptimV(std::string_view net);            // /optim/<net>/v
std::string OptimStep(std::string_view net);         // /optim/<net>/step (integer)
std::string NormalizerMean(std::string_view mode);   // /normalizer/<mode>/mean (double buffer)
std::string NormalizerVar(std::string_view mode);    // /normalizer/<mode>/var (double buffer)
std::string NormalizerCount(std::string_view mode);  // /normalizer/<mode>/count (number)
}  // namespace ckpt

// The design a checkpoint was trained for (ckpt::kDesignFingerprint), or "" when absent.
std::string DesignFingerprintOf(const io::Checkpoint& checkpoint);
// Throws "SOURCE: checkpoint was trained for design <have>, not <want> (...)" on a mismatch.
void RequireDesign(const io::Checkpoint& checkpoint, std::string_view fingerprint);

// a training seed: the row metrics.h5 carries (best_iter within its stage) and the stage of
// the kept checkpoint, which only the checkpoint keeps.
struct SeedSummary {
  io::SeedMetrics metrics;
  int64_t best_stage = 0;  // 1 or 3
};

struct MscMeta {
  std::string task;
  std::string design_yaml;  // canonical (SaveDesign)
  std::string fingerprint;  // DesignFingerprint
  Budget budget;
  std::string cost_structure;  // the one training ran with
  bool oracle = false;         // full-state observations (BatchConfig::full_state_obs)
  int64_t seed = 0;            // the run that produced these weights
  int64_t base_seed = 0;       // S of the seeds S, S+1, ...
  int64_t stage = 0;           // 1: stage-I weights (monitors untrained), 3: final
  int64_t iteration = 0;
  double J_eval = 0.0;  // evaluation return that made it the best
  std::vector<SeedSummary> per_seed;
};

// Hex fingerprint of a design: a 64-bit FNV-1a hash of its task and canonical YAML.
std::string DesignFingerprint(const Design& design, const TaskInfo& task);

io::Checkpoint ToCheckpoint(const MscPolicy& policy, const Design& design, const MscMeta& meta);

struct LoadedMsc {
  MscMeta meta;
  Design design;
  MscPolicy policy;
};

// Rebuilds the controller; throws lemca::Error naming the file on a layout it does not know
// (rl_format_version), missing or mis-sized buffers, or a design yaml that does not match its
// fingerprint.
LoadedMsc FromCheckpoint(const io::Checkpoint& checkpoint, const TaskInfo& task);

}  // namespace lemca::rl
