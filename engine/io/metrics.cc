// metrics.h5: /summary attributes and /summary/mode_occupancy (SPEC §7), /per_seed table,
// /feedback (feedback.cc) when computed; the record's digest.
#include "engine/io/metrics.h"

#include "engine/core/check.h"
#include "engine/io/artifacts.h"
#include "engine/io/field_docs.h"
#include "engine/io/record_field.h"
#include "engine/io/table.h"

namespace lemca::io {
namespace {

using Field = NumericField<MetricsSummary>;

// the numeric /summary attributes every metrics.h5 has, in the digest's order (its keys are
// the names existing fingerprints hash). A new value is one row.
constexpr Field kSummaryFields[] = {
    {"J_mean", "J_mean", &MetricsSummary::J_mean},
    {"J_std", "J_std", &MetricsSummary::J_std},
    {"R_per_step_mean", "R_per_step", &MetricsSummary::R_per_step_mean},
    {"R_per_step_std", "R_per_step_std", &MetricsSummary::R_per_step_std},
    {"R_per_episode_mean", "R_per_episode", &MetricsSummary::R_per_episode_mean},
    {"episodes", "episodes", nullptr, &MetricsSummary::episodes},
};

// the attributes of /summary every metrics.h5 has (SPEC §7), besides the task's metrics.
bool IsSummaryKey(const std::string& name) {
  if (name == "task" || name == "cost_structure" || name == "J_oracle_ratio") return true;
  for (const Field& f : kSummaryFields) {
    if (name == f.attribute) return true;
  }
  return false;
}

// /sequential: attributes of the rule and the verdict, one entry per test in each list.
void WriteSequentialGroup(h5::Group& root, const SequentialRecord& q) {
  h5::Group g = root.CreateGroup("/sequential");
  g.SetDouble("confidence", q.confidence);
  g.SetInt("look", q.look);
  g.SetInt("max_episodes", q.max_episodes);
  g.SetDouble("alpha", q.alpha);
  g.SetString("verdict", q.verdict);
  std::vector<std::string> names;
  std::vector<int64_t> hits, n;
  std::vector<double> bar, lo, hi;
  for (const ProportionBound& t : q.tests) {
    names.push_back(t.name);
    hits.push_back(t.hits);
    n.push_back(t.n);
    bar.push_back(t.bar);
    lo.push_back(t.lo);
    hi.push_back(t.hi);
  }
  g.SetStrings("test_names", names);
  g.SetInts("test_hits", hits);
  g.SetInts("test_n", n);
  g.SetDoubles("test_bar", bar);
  g.SetDoubles("test_lo", lo);
  g.SetDoubles("test_hi", hi);
}

std::optional<SequentialRecord> ReadSequentialGroup(const h5::File& file) {
  if (!file.Has("/sequential")) return std::nullopt;
  const h5::Group g = file.OpenGroup("/sequential");
  SequentialRecord q;
  q.confidence = g.GetDouble("confidence");
  q.look = g.GetInt("look");
  q.max_episodes = g.GetInt("max_episodes");
  q.alpha = g.GetDouble("alpha");
  q.verdict = g.GetString("verdict");
  const auto names = g.GetStrings("test_names");
  const auto hits = g.GetInts("test_hits"), n = g.GetInts("test_n");
  const auto bar = g.GetDoubles("test_bar"), lo = g.GetDoubles("test_lo"),
             hi = g.GetDoubles("test_hi");
  for (size_t i = 0; i < names.size(); ++i) {
    if (i >= hits.size() || i >= n.size() || i >= bar.size() || i >= lo.size() || i >= hi.size()) {
      throw Error("metrics.h5: /sequential lists " + std::to_string(names.size()) +
                  " tests but fewer values");
    }
    q.tests.push_back({names[i], hits[i], n[i], bar[i], lo[i], hi[i]});
  }
  return q;
}

}  // namespace

void WriteMetrics(const std::filesystem::path& path, const MetricsSummary& m) {
  if (m.mode_names.size() != m.mode_occupancy.size()) {
    throw Error(path.string() + ": metrics have " + std::to_string(m.mode_names.size()) +
                " mode names but " + std::to_string(m.mode_occupancy.size()) + " occupancy values");
  }
  h5::File::Publish(path, kMetricsFormat, [&](h5::Group& root) {
    h5::Group summary = root.CreateGroup("/summary");
    summary.SetString("task", m.task);
    summary.SetString("cost_structure", m.cost_structure);
    SetFields<MetricsSummary>(summary, m, kSummaryFields);
    if (m.J_oracle_ratio) summary.SetDouble("J_oracle_ratio", *m.J_oracle_ratio);
    for (const auto& [name, value] : m.task_metrics) {
      if (IsSummaryKey(name)) {
        throw Error(path.string() + ": task metric '" + name + "' would overwrite /summary/" +
                    name);
      }
      summary.SetDouble(name, value);
    }
    h5::Dataset occupancy = summary.Write("mode_occupancy", m.mode_occupancy);
    occupancy.SetStrings("mode_names", m.mode_names);

    // one row per training seed.
    h5::Table table;
    std::vector<int64_t> seed, best_iter;
    std::vector<double> j_mean, j_std, r_mean;
    for (const SeedMetrics& s : m.per_seed) {
      seed.push_back(s.seed);
      j_mean.push_back(s.J_mean);
      j_std.push_back(s.J_std);
      r_mean.push_back(s.R_per_step_mean);
      best_iter.push_back(s.best_iter);
    }
    table.AddInts("seed", seed)
        .AddDoubles("J_mean", j_mean)
        .AddDoubles("J_std", j_std)
        .AddDoubles("R_per_step_mean", r_mean)
        .AddInts("best_iter", best_iter);
    h5::WriteTable(root, "/per_seed", table, {.title = "per-seed metrics"});
    if (m.feedback) WriteFeedbackGroup(root, *m.feedback);
    if (m.sequential) WriteSequentialGroup(root, *m.sequential);
    DescribeValues(root, "metrics.h5");
  });
}

MetricsSummary ReadMetrics(const std::filesystem::path& path) {
  const h5::File file = h5::File::Open(path, kMetricsFormat);
  const h5::Group summary = file.OpenGroup("/summary");
  MetricsSummary m;
  m.task = summary.GetString("task");
  m.cost_structure = summary.GetString("cost_structure");
  GetFields<MetricsSummary>(summary, &m, kSummaryFields);
  if (summary.HasAttr("J_oracle_ratio")) m.J_oracle_ratio = summary.GetDouble("J_oracle_ratio");
  // every other numeric attribute is a task metric (clutter-nav: success_rate, inv_cpt90).
  for (const std::string& name : summary.AttrNames()) {
    const h5::AttrType type = summary.TypeOfAttr(name);
    if (IsSummaryKey(name) || (type != h5::AttrType::kDouble && type != h5::AttrType::kInt))
      continue;
    m.task_metrics[name] = summary.GetDouble(name);
  }
  m.mode_occupancy = summary.Read<double>("mode_occupancy", h5::Dims{h5::kAnyDim});
  m.mode_names = summary.OpenDataset("mode_occupancy").GetStrings("mode_names");
  if (m.mode_names.size() != m.mode_occupancy.size()) {
    throw Error(path.string() + ": /summary/mode_occupancy has " +
                std::to_string(m.mode_occupancy.size()) + " values but " +
                std::to_string(m.mode_names.size()) + " mode names");
  }

  const h5::Table table = h5::ReadTable(file, "/per_seed");
  for (size_t r = 0; r < table.rows(); ++r) {
    m.per_seed.push_back({table.Ints("seed")[r], table.Doubles("J_mean")[r],
                          table.Doubles("J_std")[r], table.Doubles("R_per_step_mean")[r],
                          table.Ints("best_iter")[r]});
  }
  m.feedback = ReadFeedbackGroup(file);
  m.sequential = ReadSequentialGroup(file);
  return m;
}

std::string MetricsDigest(const MetricsSummary& m) {
  std::string d;
  DigestFields<MetricsSummary>(m, "", kSummaryFields, &d);
  d += "cost_structure=" + m.cost_structure + "\n";
  for (size_t i = 0; i < m.mode_names.size(); ++i) {
    DigestLine("occupancy:" + m.mode_names[i],
               i < m.mode_occupancy.size() ? m.mode_occupancy[i] : -1.0, &d);
  }
  if (m.J_oracle_ratio) DigestLine("J_oracle_ratio", *m.J_oracle_ratio, &d);
  for (const auto& [name, value] : m.task_metrics) DigestLine(name, value, &d);
  // the feedback the designers read (an older file without it digests as before).
  if (m.feedback) d += FeedbackDigest(*m.feedback);
  // the early-stopping decision (a record without one digests as before).
  if (const auto& q = m.sequential) {
    DigestLine("sequential.confidence", q->confidence, &d);
    DigestLine("sequential.look", double(q->look), &d);
    DigestLine("sequential.max_episodes", double(q->max_episodes), &d);
    DigestLine("sequential.alpha", q->alpha, &d);
    d += "sequential.verdict=" + q->verdict + "\n";
    for (const ProportionBound& t : q->tests) {
      const std::string k = "sequential." + t.name + ".";
      DigestLine(k + "hits", double(t.hits), &d);
      DigestLine(k + "n", double(t.n), &d);
      DigestLine(k + "bar", t.bar, &d);
      DigestLine(k + "lo", t.lo, &d);
      DigestLine(k + "hi", t.hi, &d);
    }
  }
  return d;
}

}  // namespace lemca::io
