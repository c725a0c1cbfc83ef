#include "jobs/minari_export.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/design/limits.h"
#include "engine/io/artifacts.h"
#include "engine/io/h5.h"
#include "engine/io/metrics.h"
#include "jobs/synthesis.h"

namespace lemca::jobs {
namespace {

namespace fs = std::filesystem;

// the storage layout version written (Minari's supported_dataset_versions holds it).
constexpr const char* kMinariVersion = "0.5.3";
const io::h5::Format kMinariFormat{"lemca-minari", 1};

// a gymnasium Box as minari.serialization.serialize_space writes it (python's json spells
// the infinite bounds -Infinity / Infinity, which its json.loads reads back).
std::string BoxSpace(int64_t width, const std::string& low, const std::string& high) {
  std::ostringstream s;
  s << R"({"type": "Box", "dtype": "float32", "shape": [)" << width << R"(], "low": [)";
  for (int64_t k = 0; k < width; ++k) s << (k ? ", " : "") << low;
  s << R"(], "high": [)";
  for (int64_t k = 0; k < width; ++k) s << (k ? ", " : "") << high;
  s << "]}";
  return s.str();
}

// the gymnasium EnvSpec of the task (EnvSpec.from_json reads it); no entry point: the task
// runs in lemca, not in gymnasium.
std::string EnvSpec(const std::string& task, const std::string& design_id,
                    const std::string& cost_structure, int horizon) {
  nlohmann::ordered_json spec;
  spec["id"] = "lemca/" + task + "-v0";
  spec["entry_point"] = nullptr;
  spec["reward_threshold"] = nullptr;
  spec["nondeterministic"] = false;
  spec["max_episode_steps"] = horizon;
  spec["order_enforce"] = true;
  spec["disable_env_checker"] = false;
  spec["kwargs"] = {{"task", task}, {"design", design_id}, {"cost_structure", cost_structure}};
  spec["additional_wrappers"] = nlohmann::ordered_json::array();
  spec["vector_entry_point"] = nullptr;
  return spec.dump();
}

std::string Sanitize(const std::string& name) {
  std::string s = name;
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  }
  return s;
}

// the bytes of the episodes' datasets (the refusal above kMaxRolloutBytes).
int64_t DatasetBytes(const io::RolloutsInfo& info, const std::vector<io::EpisodeRecord>& eps) {
  int64_t bytes = 0;
  for (const io::EpisodeRecord& e : eps) {
    const int64_t t = e.steps();
    bytes +=
        4 * ((t + 1) * (info.obs_width + info.privileged_dim + 2) + t * (info.action_dim + 1)) +
        2 * t;
  }
  return bytes;
}

void WriteEpisode(io::h5::Group& root, int64_t id, const io::RolloutsInfo& info,
                  const std::vector<double>& mode_costs, const io::EpisodeRecord& e) {
  const int64_t t = e.steps(), w = info.obs_width, p = info.privileged_dim;
  LEMCA_CHECK(static_cast<int64_t>(e.observations.size()) == t * w &&
                  static_cast<int64_t>(e.final_observation.size()) == w &&
                  static_cast<int64_t>(e.final_privileged.size()) == p && e.final_mode >= 0,
              "export: an episode was recorded without its observations or final state");
  // o_0 .. o_T, σ_0 .. σ_T, s_0 .. s_T.
  std::vector<float> obs = e.observations;
  obs.insert(obs.end(), e.final_observation.begin(), e.final_observation.end());
  std::vector<float> priv = e.privileged;
  priv.insert(priv.end(), e.final_privileged.begin(), e.final_privileged.end());
  std::vector<int32_t> modes = e.modes;
  modes.push_back(e.final_mode);
  std::vector<float> costs;
  for (int32_t m : modes) costs.push_back(static_cast<float>(mode_costs[m]));
  // the actions the engine applied (clamped into the action box).
  std::vector<float> actions = e.actions;
  for (float& a : actions) a = std::clamp(a, -1.0f, 1.0f);
  std::vector<bool> terminations(static_cast<size_t>(t), false);
  std::vector<bool> truncations(static_cast<size_t>(t), false);
  terminations.back() = e.terminated;
  truncations.back() = e.truncated;

  io::h5::Group g = root.CreateGroup("episode_" + std::to_string(id));
  g.SetInt("id", id);
  g.SetUint("seed", e.reset_key);
  g.SetInt("total_steps", t);
  g.SetDouble("return", e.episode_return);
  g.SetDouble("total_cost", e.total_cost);
  g.Write("observations", obs, {t + 1, w});
  g.Write("actions", actions, {t, info.action_dim});
  g.Write("rewards", e.rewards, {t});
  g.WriteBools("terminations", terminations);
  g.WriteBools("truncations", truncations);
  io::h5::Group infos = g.CreateGroup("infos");
  infos.Write("mode", modes, {t + 1});
  infos.Write("cost", costs, {t + 1});
  infos.Write("privileged", priv, {t + 1, p});
}

}  // namespace

std::string DefaultDatasetId(const std::string& task, const std::string& design_id) {
  return "lemca/" + Sanitize(task) + "/" + Sanitize(design_id) + "-v0";
}

void CheckDatasetId(const std::string& id) {
  // minari.dataset.minari_dataset.DATASET_ID_RE, with the version its parser requires.
  static const std::regex kId(
      R"(^(?:[-_A-Za-z0-9][-_A-Za-z0-9/]*[-_A-Za-z0-9]+/)?[-_A-Za-z0-9]+?-v[0-9]+$)");
  if (!std::regex_match(id, kId)) {
    throw Error("export: dataset id '" + id +
                "' is not of the form (namespace/)name-v<version>, e.g. lemca/point-to-disk/"
                "sector3-v0");
  }
}

MinariExportResult ExportMinari(const fs::path& design_dir, const fs::path& out,
                                const MinariExportOptions& options) {
  // everything that can be refused is, before an episode runs.
  const fs::path rollouts = design_dir / "rollouts.h5";
  if (!fs::exists(design_dir / "design.yaml")) {
    throw Error(design_dir.string() +
                ": no design.yaml (not a folder written by lemca synthesize or lemca oracle)");
  }
  if (!fs::exists(rollouts)) {
    throw Error(design_dir.string() + ": no rollouts.h5 (evaluate it first: lemca evaluate " +
                design_dir.string() + ")");
  }
  const io::RolloutsReader reader(rollouts);
  const int64_t count = reader.count();
  if (count == 0 || reader.indices().front() != 0 || reader.indices().back() != count - 1) {
    throw Error(rollouts.string() + ": its episodes are not numbered 0.." +
                std::to_string(count - 1) + " (not an evaluation written by lemca evaluate)");
  }
  const int episodes = options.episodes == 0 ? static_cast<int>(count) : options.episodes;
  if (episodes < 1 || episodes > count) {
    throw Error("export: --episodes " + std::to_string(options.episodes) + " is not in [1, " +
                std::to_string(count) + "]: " + rollouts.string() + " holds " +
                std::to_string(count) + " episodes");
  }
  // an evaluation that stopped early ran in batches of its look, which the rerun does not.
  if (fs::exists(design_dir / "metrics.h5") &&
      io::ReadMetrics(design_dir / "metrics.h5").sequential) {
    throw Error((design_dir / "metrics.h5").string() +
                ": the evaluation stopped early (evaluation.stop_early); export an evaluation "
                "of every episode (lemca evaluate " +
                design_dir.string() + ")");
  }
  const io::RolloutsInfo& evaluated = reader.info();
  const std::string dataset_id = options.dataset_id.empty()
                                     ? DefaultDatasetId(evaluated.task, evaluated.design_id)
                                     : options.dataset_id;
  CheckDatasetId(dataset_id);
  const fs::path dest = out / dataset_id;
  if (fs::exists(dest)) {
    throw Error(dest.string() + ": a dataset '" + dataset_id +
                "' exists there (choose another --dataset-id, or remove it)");
  }

  // the whole evaluation again, in its own batches (a policy's batched actions can differ in
  // their last bits with the batch's size), keeping the first N episodes' observations and
  // final observations.
  eval::EvaluationOptions eo;
  eo.episodes = static_cast<int>(count);
  eo.seed = static_cast<uint64_t>(reader.Read(0).seed);
  eo.cost_structure = evaluated.cost_structure;
  eo.keep_observations = episodes;
  eo.final_observation = true;
  LoadedDesign loaded = LoadDesign(design_dir, eo);
  eval::RecordedEvaluation rec = eval::RecordEvaluation(loaded.handle(), &loaded.controller, eo);
  rec.episodes.resize(episodes);
  if (rec.info.obs_width == 0) {
    throw Error(design_dir.string() + ": every mode of the design is blind (no observation to " +
                "export)");
  }
  for (int k = 0; k < episodes; ++k) {
    const io::EpisodeRecord then = reader.Read(k);
    const io::EpisodeRecord& now = rec.episodes[k];
    if (then.steps() != now.steps() || then.episode_return != now.episode_return) {
      throw Error(rollouts.string() + ": episode " + std::to_string(k) + " ran " +
                  std::to_string(then.steps()) + " steps for a return of " +
                  std::to_string(then.episode_return) + ", the export's run " +
                  std::to_string(now.steps()) + " for " + std::to_string(now.episode_return) +
                  ": the controller is not the one evaluated (evaluate it again)");
    }
  }
  const int64_t bytes = DatasetBytes(rec.info, rec.episodes);
  if (bytes > kMaxRolloutBytes) {
    throw Error("export: " + std::to_string(episodes) + " episodes take " + std::to_string(bytes) +
                " bytes, more than the limit of " + std::to_string(kMaxRolloutBytes) +
                " (export fewer with --episodes)");
  }

  // built in a hidden folder beside its place, then renamed there.
  MinariExportResult result;
  result.dataset_id = dataset_id;
  result.data_dir = dest / "data";
  result.episodes = episodes;
  for (const io::EpisodeRecord& e : rec.episodes) result.total_steps += e.steps();
  fs::create_directories(dest.parent_path());
  const fs::path tmp = dest.parent_path() / ("." + dest.filename().string() + ".tmp");
  fs::remove_all(tmp);
  try {
    fs::create_directories(tmp / "data");
    io::h5::File::Publish(tmp / "data" / "main_data.hdf5", kMinariFormat, [&](io::h5::Group& root) {
      root.SetInt("total_episodes", episodes);
      root.SetInt("total_steps", result.total_steps);
      root.SetString("dataset_id", dataset_id);
      root.SetString("minari_version", kMinariVersion);
      for (int k = 0; k < episodes; ++k) {
        WriteEpisode(root, k, rec.info, rec.mode_costs, rec.episodes[k]);
      }
    });
    const std::string task = evaluated.task;
    const TaskInfo& info = *loaded.entry->info;
    nlohmann::ordered_json m;
    m["dataset_id"] = dataset_id;
    m["total_episodes"] = episodes;
    m["total_steps"] = result.total_steps;
    m["data_format"] = "hdf5";
    m["jpeg_encoding"] = false;
    m["observation_space"] = BoxSpace(rec.info.obs_width, "-Infinity", "Infinity");
    m["action_space"] = BoxSpace(rec.info.action_dim, "-1.0", "1.0");
    m["env_spec"] = EnvSpec(task, evaluated.design_id, evaluated.cost_structure, info.horizon());
    m["minari_version"] = kMinariVersion;
    m["algorithm_name"] = std::string(loaded.entry->synthesizer);
    m["code_permalink"] = std::string("lemca ") + CodeVersion();
    m["description"] = "lemca evaluation of design " + evaluated.design_id + " on " + task +
                       " (cost structure " + evaluated.cost_structure +
                       "): " + std::to_string(episodes) + " episodes, evaluation seed " +
                       std::to_string(eo.seed);
    m["dataset_size"] =
        std::round(fs::file_size(tmp / "data" / "main_data.hdf5") / 1e5) / 10.0;  // MB
    nlohmann::ordered_json lemca;
    lemca["task"] = task;
    lemca["design_id"] = evaluated.design_id;
    lemca["cost_structure"] = evaluated.cost_structure;
    lemca["evaluation_seed"] = eo.seed;
    lemca["mode_names"] = rec.info.mode_names;
    lemca["mode_costs"] = rec.mode_costs;
    lemca["mode_obs_widths"] = rec.mode_obs_widths;
    lemca["privileged_dim"] = rec.info.privileged_dim;
    lemca["learned_switching"] = rec.info.learned_switching;
    lemca["design_yaml"] = ReadFile(design_dir / "design.yaml");
    m["lemca"] = lemca;
    WriteFileAtomic(tmp / "data" / "metadata.json", m.dump(2) + "\n");
    fs::rename(tmp, dest);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  return result;
}

}  // namespace lemca::jobs
