// metrics.h5 /feedback: per-mode groups of scalar attributes plus a (3, V) quantile and a
// (2, V) rewarded-range dataset, and /feedback/episodes scalars (artifacts/README.md).
#include "engine/io/feedback.h"

#include "engine/core/check.h"
#include "engine/io/artifacts.h"
#include "engine/io/record_field.h"

namespace lemca::io {
namespace {

constexpr int kQuantileRows = 3;
constexpr int kRangeRows = 2;

// /feedback/episodes and /feedback/modes/<mode>: the scalars, in the digest's order (the
// keys existing fingerprints hash; nullptr: not digested). A new value is one row.
constexpr NumericField<Feedback> kEpisodeFields[] = {
    {"count", nullptr, nullptr, &Feedback::episodes},
    {"steps_to_first_reward_mean", "steps_to_first_reward", &Feedback::steps_to_first_reward_mean},
    {"never_rewarded_fraction", "never_rewarded", &Feedback::never_rewarded_fraction},
};
constexpr NumericField<ModeFeedback> kModeFields[] = {
    {"steps", nullptr, nullptr, &ModeFeedback::steps},
    {"occupancy", nullptr, &ModeFeedback::occupancy},
    {"dwell_mean", "dwell_mean", &ModeFeedback::dwell_mean},
    {"switches_per_episode", "switches_per_episode", &ModeFeedback::switches_per_episode},
    {"reward_rate", "reward_rate", &ModeFeedback::reward_rate},
    {"cost_share", "cost_share", &ModeFeedback::cost_share},
    {"reward_lost", "reward_lost", nullptr, &ModeFeedback::reward_lost},
    {"delta_disagreement", "delta_disagreement", &ModeFeedback::delta_disagreement},
};

}  // namespace

double ModeFeedback::Quantile(int q, int v) const {
  const size_t width = quantiles.size() / kQuantileRows;
  return quantiles.at(static_cast<size_t>(q) * width + static_cast<size_t>(v));
}

double ModeFeedback::Rewarded(int row, int v) const {
  const size_t width = rewarded_range.size() / kRangeRows;
  return rewarded_range.at(static_cast<size_t>(row) * width + static_cast<size_t>(v));
}

const ModeFeedback* Feedback::Mode(const std::string& name) const {
  for (const ModeFeedback& m : modes) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

int Feedback::VariableIndex(const std::string& name) const {
  for (size_t v = 0; v < variable_names.size(); ++v) {
    if (variable_names[v] == name) return static_cast<int>(v);
  }
  return -1;
}

void WriteFeedbackGroup(h5::Group& root, const Feedback& f) {
  const int64_t num_vars = static_cast<int64_t>(f.variable_names.size());
  h5::Group g = root.CreateGroup("/feedback");
  std::vector<std::string> names;
  for (const ModeFeedback& m : f.modes) names.push_back(m.name);
  g.SetStrings("mode_names", names);
  g.SetStrings("variable_names", f.variable_names);
  g.SetInt("learned_switching", f.learned_switching ? 1 : 0);

  h5::Group episodes = g.CreateGroup("episodes");
  SetFields<Feedback>(episodes, f, kEpisodeFields);

  for (size_t i = 0; i < f.modes.size(); ++i) {
    const ModeFeedback& m = f.modes[i];
    h5::Group mode = g.CreateGroup("modes/" + m.name);
    mode.SetInt("index", static_cast<int64_t>(i));
    SetFields<ModeFeedback>(mode, m, kModeFields);
    if (!m.has_quantiles()) continue;
    if (static_cast<int64_t>(m.quantiles.size()) != kQuantileRows * num_vars) {
      throw Error(root.file() + ": feedback of mode '" + m.name + "' has " +
                  std::to_string(m.quantiles.size()) + " quantiles, expected 3 x " +
                  std::to_string(num_vars));
    }
    h5::Dataset q = mode.Write("variable_quantiles", m.quantiles, {kQuantileRows, num_vars});
    q.SetDoubles("quantiles", {std::begin(kFeedbackQuantiles), std::end(kFeedbackQuantiles)});
    if (!m.has_rewarded_range()) continue;
    if (static_cast<int64_t>(m.rewarded_range.size()) != kRangeRows * num_vars) {
      throw Error(root.file() + ": feedback of mode '" + m.name + "' has a rewarded range of " +
                  std::to_string(m.rewarded_range.size()) + " values, expected 2 x " +
                  std::to_string(num_vars));
    }
    mode.Write("rewarded_range", m.rewarded_range, {kRangeRows, num_vars});
  }
}

std::optional<Feedback> ReadFeedbackGroup(const h5::File& file) {
  if (!file.Has("/feedback")) return std::nullopt;
  const h5::Group g = file.OpenGroup("/feedback");
  Feedback f;
  f.variable_names = g.GetStrings("variable_names");
  f.learned_switching = g.GetInt("learned_switching") != 0;
  const h5::Group episodes = g.OpenGroup("episodes");
  GetFields<Feedback>(episodes, &f, kEpisodeFields);

  // modes in the order of the mode_names attribute (HDF5 lists children by name).
  const int64_t num_vars = static_cast<int64_t>(f.variable_names.size());
  for (const std::string& name : g.GetStrings("mode_names")) {
    const h5::Group mode = g.OpenGroup("modes/" + name);
    ModeFeedback m;
    m.name = name;
    GetFields<ModeFeedback>(mode, &m, kModeFields);
    if (mode.Has("variable_quantiles")) {
      m.quantiles = mode.Read<double>("variable_quantiles", {kQuantileRows, num_vars});
    }
    if (mode.Has("rewarded_range")) {
      m.rewarded_range = mode.Read<double>("rewarded_range", {kRangeRows, num_vars});
    }
    f.modes.push_back(std::move(m));
  }
  return f;
}

std::optional<Feedback> ReadFeedback(const std::filesystem::path& path) {
  return ReadFeedbackGroup(h5::File::Open(path, kMetricsFormat));
}

std::string FeedbackDigest(const Feedback& f) {
  std::string d;
  DigestFields<Feedback>(f, "feedback:", kEpisodeFields, &d);
  for (const ModeFeedback& mode : f.modes) {
    const std::string k = "feedback:" + mode.name + ":";
    DigestFields<ModeFeedback>(mode, k, kModeFields, &d);
    for (size_t i = 0; i < mode.quantiles.size(); ++i) {
      DigestLine(k + "quantile:" + std::to_string(i), mode.quantiles[i], &d);
    }
    for (size_t i = 0; i < mode.rewarded_range.size(); ++i) {
      DigestLine(k + "rewarded:" + std::to_string(i), mode.rewarded_range[i], &d);
    }
  }
  return d;
}

}  // namespace lemca::io
