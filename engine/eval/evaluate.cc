#include "engine/eval/evaluate.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "engine/core/check.h"
#include "engine/core/yaml_io.h"
#include "engine/design/limits.h"
#include "engine/eval/episodes.h"
#include "engine/eval/feedback.h"
#include "engine/io/artifacts.h"
#include "engine/sim/batch_env.h"

namespace lemca::eval {
namespace {

namespace fs = std::filesystem;

// environments per evaluation batch (episodes beyond it run in further batches).
constexpr int kEvalBatch = 1024;

}  // namespace

void CheckEpisodes(int episodes) {
  if (episodes < 1 || episodes > kMaxEpisodes) {
    throw Error("evaluate: episodes must be in [1, " + std::to_string(kMaxEpisodes) + "], got " +
                std::to_string(episodes));
  }
}

std::optional<OracleReference> LoadOracleReference(const fs::path& path) {
  if (!fs::exists(path)) return std::nullopt;
  const std::string file = path.string();
  const YAML::Node root = LoadYamlFile(path);
  CheckKeys(root, file, {"J_oracle_mean", "J_oracle_std", "budget", "episodes"},
            {"date", "code_version", "wall_s", "note"});
  OracleReference ref;
  ref.J_mean = ReadDouble(root["J_oracle_mean"], file, "J_oracle_mean", 1e-9);
  ref.J_std = ReadDouble(root["J_oracle_std"], file, "J_oracle_std", 0.0);
  ref.budget = ReadString(root["budget"], file, "budget");
  ref.episodes = static_cast<int>(ReadInt(root["episodes"], file, "episodes", 1));
  if (root["date"]) ref.date = ReadString(root["date"], file, "date");
  if (root["code_version"])
    ref.code_version = ReadString(root["code_version"], file, "code_version");
  return ref;
}

RecordedEvaluation RecordEvaluation(const TaskHandle& task, LoadedController* loaded,
                                    const EvaluationOptions& options) {
  CheckEpisodes(options.episodes);
  const TaskInfo& info = *task.info;
  CheckEvaluationSize(options.episodes, info.horizon());  // engine/design/limits.h
  const std::string cost = ResolveCostStructure(
      info, options.cost_structure.empty() ? loaded->cost_structure : options.cost_structure);

  // fresh episodes in batches; batch b's environments draw from (seed, b). Stopping early,
  // a batch is one look and the task's feasibility tests are decided after each.
  if (options.stop) CheckStopRule(*options.stop, options.episodes, "evaluate");
  const int batch = options.stop ? options.stop->look : kEvalBatch;
  RecordedEvaluation out;
  out.episodes.reserve(options.episodes);
  io::RolloutsInfo& rinfo = out.info;
  const EpisodeStats& stats = out.stats;
  for (int first = 0, b = 0; first < options.episodes; first += batch, ++b) {
    BatchConfig cfg;
    cfg.num_envs = std::min(batch, options.episodes - first);
    cfg.seed = StreamKey(options.seed, static_cast<uint64_t>(b));
    cfg.training = false;
    cfg.cost_structure = cost;
    cfg.full_state_obs = loaded->full_state_obs;
    cfg.final_observation = options.final_observation;
    BatchEnv env(*task.env, info, loaded->design, cfg);
    EpisodeRecording rec;
    rec.keep_observations = std::max(0, options.keep_observations - first);
    rec.first_index = first;
    rec.seed = static_cast<int64_t>(options.seed);
    out.stats.Append(RunEpisodes(&env, loaded->controller.get(), "evaluation", &rec));
    for (auto& ep : rec.episodes) out.episodes.push_back(std::move(ep));
    rinfo.action_dim = env.act_dim();
    rinfo.privileged_dim = env.priv_dim();
    rinfo.obs_width = env.obs_dim();
    rinfo.mode_names = env.mode_names();
    rinfo.learned_switching = rec.learned_switching;
    out.mode_costs = env.mode_costs();
    out.mode_obs_widths = env.mode_obs_dims();
    if (!options.stop) continue;
    const std::vector<ProportionTest> tests =
        task.env->FeasibilityTests(stats.metrics, stats.lengths, options.target);
    if (tests.empty()) continue;  // the task has no feasibility tests: every episode runs
    const int looks = NumLooks(options.episodes, options.stop->look);
    const double alpha = (1 - options.stop->confidence) / (looks * double(tests.size()));
    const LookDecision d = DecideLook(tests, alpha);
    out.sequential = io::SequentialRecord{options.stop->confidence, options.stop->look,
                                          options.episodes,         alpha,
                                          VerdictName(d.verdict),   {}};
    for (size_t t = 0; t < tests.size(); ++t) {
      out.sequential->tests.push_back({tests[t].name, tests[t].hits, tests[t].n, tests[t].bar,
                                       d.intervals[t].lo, d.intervals[t].hi});
    }
    if (d.verdict != Verdict::kUndecided) break;
  }
  for (const VariableSpec& v : info.variables()) rinfo.variable_names.push_back(v.name);
  rinfo.cost_structure = cost;
  return out;
}

io::MetricsSummary Evaluate(const TaskHandle& task, LoadedController* loaded, const fs::path& dir,
                            const EvaluationOptions& options,
                            const std::optional<OracleReference>& oracle) {
  RecordedEvaluation recorded = RecordEvaluation(task, loaded, options);
  const TaskInfo& info = *task.info;
  const EpisodeStats& stats = recorded.stats;
  const std::vector<io::EpisodeRecord>& episodes = recorded.episodes;
  io::RolloutsInfo& rinfo = recorded.info;
  const std::string cost = rinfo.cost_structure;

  // rollouts.h5 and metrics.h5.
  const std::string task_name(info.name());
  rinfo.task = task_name;
  rinfo.design_id = dir.filename().string();
  io::WriteRollouts(dir / "rollouts.h5", rinfo, episodes);

  io::MetricsSummary m;
  m.task = task_name;
  m.cost_structure = cost;
  m.J_mean = stats.J_mean();
  m.J_std = stats.J_std();
  m.R_per_step_mean = stats.R_per_step_mean();
  m.R_per_step_std = stats.R_per_step_std();
  m.R_per_episode_mean = stats.R_per_episode_mean();
  m.episodes = stats.episodes();
  m.mode_names = rinfo.mode_names;
  m.mode_occupancy = stats.occupancy();
  if (oracle) m.J_oracle_ratio = m.J_mean / oracle->J_mean;
  for (const auto& [name, value] : task.env->SummarizeEpisodes(stats.metrics, stats.lengths)) {
    m.task_metrics[name] = value;
  }
  m.per_seed = loaded->per_seed;
  m.feedback = ComputeFeedback(rinfo, episodes);
  m.sequential = recorded.sequential;
  io::WriteMetrics(dir / "metrics.h5", m);
  return m;
}

}  // namespace lemca::eval
