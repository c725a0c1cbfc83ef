// rollouts.h5: Minari-shaped /episode_<i> groups with extra modes, costs and privileged state.
#include <sys/statvfs.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <set>

#include "engine/core/check.h"
#include "engine/core/environment_error.h"
#include "engine/design/limits.h"
#include "engine/io/artifacts.h"
#include "engine/io/field_docs.h"

namespace lemca::io {
namespace {

constexpr std::string_view kEpisodePrefix = "episode_";

std::string EpisodeName(int64_t index) {
  return std::string(kEpisodePrefix) + std::to_string(index);
}

// checks that a flat buffer holds `rows` x `width` values.
void CheckSize(const std::string& where, const char* name, size_t size, int64_t rows,
               int64_t width) {
  if (static_cast<int64_t>(size) != rows * width) {
    throw Error(where + ": " + name + " holds " + std::to_string(size) + " values, expected " +
                std::to_string(rows) + " x " + std::to_string(width));
  }
}

void WriteEpisode(h5::Group& root, const RolloutsInfo& info, const EpisodeRecord& e) {
  const std::string name = EpisodeName(e.index);
  const std::string where = root.file() + ": episode " + std::to_string(e.index);
  const int64_t t = e.steps();
  if (t == 0) throw Error(where + ": has no steps");
  CheckSize(where, "actions", e.actions.size(), t, info.action_dim);
  CheckSize(where, "modes", e.modes.size(), t, 1);
  CheckSize(where, "costs", e.costs.size(), t, 1);
  CheckSize(where, "privileged", e.privileged.size(), t, info.privileged_dim);
  if (!e.observations.empty())
    CheckSize(where, "observations", e.observations.size(), t, info.obs_width);
  const int64_t num_vars = static_cast<int64_t>(info.variable_names.size());
  if (!e.variables.empty()) CheckSize(where, "variables", e.variables.size(), t, num_vars);
  if (!e.delta_modes.empty()) CheckSize(where, "delta_modes", e.delta_modes.size(), t, 1);
  const int64_t num_modes = static_cast<int64_t>(info.mode_names.size());
  for (int32_t m : e.modes) {
    if (m < 0 || m >= num_modes) {
      throw Error(where + ": mode index " + std::to_string(m) + " outside [0, " +
                  std::to_string(num_modes) + ")");
    }
  }
  for (int32_t m : e.delta_modes) {
    if (m < -1 || m >= num_modes) {
      throw Error(where + ": delta mode " + std::to_string(m) + " outside [-1, " +
                  std::to_string(num_modes) + ")");
    }
  }

  h5::Group g = root.CreateGroup(name);
  g.SetInt("id", e.index);
  g.SetInt("seed", e.seed);
  g.SetInt("total_steps", t);
  g.SetDouble("return", e.episode_return);
  g.SetDouble("total_cost", e.total_cost);
  g.Write("actions", e.actions, {t, info.action_dim});
  g.Write("rewards", e.rewards, {t});
  g.Write("modes", e.modes, {t});
  g.Write("costs", e.costs, {t});
  g.Write("privileged", e.privileged, {t, info.privileged_dim});
  if (!e.observations.empty()) g.Write("observations", e.observations, {t, info.obs_width});
  if (!e.variables.empty()) g.Write("variables", e.variables, {t, num_vars});
  if (!e.delta_modes.empty()) g.Write("delta_modes", e.delta_modes, {t});
  // minari's per-step flags: only the last step can end the episode.
  std::vector<bool> terminations(static_cast<size_t>(t), false);
  std::vector<bool> truncations(static_cast<size_t>(t), false);
  terminations.back() = e.terminated;
  truncations.back() = e.truncated;
  g.WriteBools("terminations", terminations);
  g.WriteBools("truncations", truncations);
}

// the bytes the episodes' datasets take (attributes and headers are small beside them).
int64_t RolloutsBytes(const RolloutsInfo& info, const std::vector<EpisodeRecord>& episodes) {
  int64_t bytes = 0;
  for (const EpisodeRecord& e : episodes) {
    const int64_t floats = info.action_dim + 1 + 1 + info.privileged_dim;  // actions rewards
    bytes += e.steps() * (4 * floats + 4 + 2);  // + costs privileged, modes, two flags
    bytes +=
        4 * static_cast<int64_t>(e.observations.size() + e.variables.size() + e.delta_modes.size());
  }
  return bytes;
}

// sizes the file before it is built: over kMaxRolloutBytes is refused, and more than the
// free space of its filesystem is a full disk now rather than after the image is built.
void CheckRolloutsFit(const std::filesystem::path& path, const RolloutsInfo& info,
                      const std::vector<EpisodeRecord>& episodes) {
  const int64_t bytes = RolloutsBytes(info, episodes);
  if (bytes > kMaxRolloutBytes) {
    throw Error(path.string() + ": " + std::to_string(episodes.size()) + " episodes take " +
                std::to_string(bytes) + " bytes, more than the limit of " +
                std::to_string(kMaxRolloutBytes) + " for one rollouts file");
  }
  const std::filesystem::path parent = path.has_parent_path() ? path.parent_path() : ".";
  struct statvfs fs;
  if (::statvfs(parent.c_str(), &fs) == 0 &&
      static_cast<int64_t>(fs.f_bavail) * static_cast<int64_t>(fs.f_frsize) < bytes) {
    throw EnvironmentError(path.string(), ENOSPC,
                           "cannot write " + std::to_string(bytes) + " bytes of rollouts");
  }
}

}  // namespace

void WriteRollouts(const std::filesystem::path& path, const RolloutsInfo& info,
                   const std::vector<EpisodeRecord>& episodes) {
  if (info.action_dim < 0 || info.privileged_dim < 0 || info.obs_width < 0) {
    throw Error(path.string() + ": negative widths in the rollouts info");
  }
  std::set<int64_t> seen;
  for (const EpisodeRecord& e : episodes) {
    if (e.index < 0 || !seen.insert(e.index).second) {
      throw Error(path.string() + ": episode index " + std::to_string(e.index) +
                  " is negative or repeated");
    }
  }
  CheckRolloutsFit(path, info, episodes);
  h5::File::Publish(path, kRolloutsFormat, [&](h5::Group& root) {
    int64_t total_steps = 0;
    for (const EpisodeRecord& e : episodes) total_steps += e.steps();
    root.SetString("task", info.task);
    root.SetString("design_id", info.design_id);
    root.SetString("cost_structure", info.cost_structure);
    root.SetStrings("mode_names", info.mode_names);
    root.SetInt("episodes", static_cast<int64_t>(episodes.size()));
    root.SetInt("total_steps", total_steps);
    root.SetInt("action_dim", info.action_dim);
    root.SetInt("privileged_dim", info.privileged_dim);
    root.SetInt("obs_width", info.obs_width);
    if (!info.variable_names.empty()) root.SetStrings("variable_names", info.variable_names);
    root.SetInt("learned_switching", info.learned_switching ? 1 : 0);
    DescribeValues(root, "rollouts.h5", /*deep=*/false);
    for (const EpisodeRecord& e : episodes) WriteEpisode(root, info, e);
  });
}

RolloutsReader::RolloutsReader(const std::filesystem::path& path)
    : file_(h5::File::Open(path, kRolloutsFormat)) {
  info_.task = file_.GetString("task");
  info_.design_id = file_.GetString("design_id");
  info_.cost_structure = file_.GetString("cost_structure");
  info_.mode_names = file_.GetStrings("mode_names");
  info_.action_dim = file_.GetInt("action_dim");
  info_.privileged_dim = file_.GetInt("privileged_dim");
  info_.obs_width = file_.GetInt("obs_width");
  // files written before the per-step variables were recorded lack these two.
  if (file_.HasAttr("variable_names")) info_.variable_names = file_.GetStrings("variable_names");
  if (file_.HasAttr("learned_switching"))
    info_.learned_switching = file_.GetInt("learned_switching") != 0;

  // the episode groups, by index; their number must match the root attribute.
  for (const std::string& child : file_.Children()) {
    if (!child.starts_with(kEpisodePrefix)) continue;
    int64_t index = -1;
    const char* first = child.data() + kEpisodePrefix.size();
    const char* last = child.data() + child.size();
    const auto [end, ec] = std::from_chars(first, last, index);
    if (ec == std::errc() && end == last) indices_.push_back(index);
  }
  std::sort(indices_.begin(), indices_.end());
  const int64_t expected = file_.GetInt("episodes");
  if (expected != count()) {
    throw Error(path.string() + ": root attribute episodes = " + std::to_string(expected) +
                " but the file holds " + std::to_string(count()) + " episode groups");
  }
}

EpisodeRecord RolloutsReader::Read(int64_t index) const {
  const std::string name = EpisodeName(index);
  if (!std::binary_search(indices_.begin(), indices_.end(), index)) {
    throw Error(file_.file() + ": no episode " + std::to_string(index) + " (the file holds " +
                std::to_string(count()) + ")");
  }
  const h5::Group g = file_.OpenGroup(name);
  EpisodeRecord e;
  e.index = index;
  e.seed = g.GetInt("seed");
  e.episode_return = g.GetDouble("return");
  e.total_cost = g.GetDouble("total_cost");
  h5::Dims shape;
  e.rewards = g.Read<float>("rewards", h5::Dims{h5::kAnyDim}, &shape);
  const int64_t t = shape[0];
  e.actions = g.Read<float>("actions", {t, info_.action_dim});
  e.modes = g.Read<int32_t>("modes", {t});
  e.costs = g.Read<float>("costs", {t});
  e.privileged = g.Read<float>("privileged", {t, info_.privileged_dim});
  if (g.Has("observations")) e.observations = g.Read<float>("observations", {t, info_.obs_width});
  const int64_t num_vars = static_cast<int64_t>(info_.variable_names.size());
  if (g.Has("variables")) e.variables = g.Read<float>("variables", {t, num_vars});
  if (g.Has("delta_modes")) e.delta_modes = g.Read<int32_t>("delta_modes", {t});
  const std::vector<bool> terminations = g.ReadBools("terminations", {t});
  const std::vector<bool> truncations = g.ReadBools("truncations", {t});
  e.terminated = t > 0 && terminations.back();
  e.truncated = t > 0 && truncations.back();
  return e;
}

}  // namespace lemca::io
