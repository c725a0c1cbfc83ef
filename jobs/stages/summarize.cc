// summarize: the generation's archive rows and the designer's compacted design log.
#include <algorithm>
#include <cmath>

#include "engine/core/check.h"
#include "engine/core/environment_error.h"
#include "engine/core/yaml_io.h"
#include "engine/io/artifacts.h"
#include "jobs/stages/stages.h"

namespace lemca::jobs {
namespace {

using stage_util::DesignFiles;

std::vector<fs::path> DesignRecords(const StageContext& c, const char* stage) {
  std::vector<fs::path> records;
  for (const PlanEntry& e : LoadPlan(*c.fs, c.tree, c.generation).designs) {
    records.push_back(RunTree::Record(c.tree.design(c.generation, e.id), stage));
  }
  return records;
}

io::ArchiveRow RowOf(const DesignResult& r, double target) {
  io::ArchiveRow row;
  row.generation = r.generation;
  row.design_id = r.id;
  row.parent_id = r.parent;
  row.parent_generation = r.parent_generation;
  row.valid = r.status != "invalid";
  row.status = r.status == "ok" ? "ok" : r.status + ": " + r.reason;
  row.wall_s = r.wall_s;
  if (r.metrics) {
    row.J_mean = r.metrics->J_mean;
    row.J_std = r.metrics->J_std;
    row.R_per_step = r.metrics->R_per_step_mean;
    row.R_per_episode = r.metrics->R_per_episode_mean;
    row.feasible = Feasible(ToCandidate(r), target);
    row.extra["R_per_step_std"] = r.metrics->R_per_step_std;
    if (r.metrics->J_oracle_ratio) row.extra["J_oracle_ratio"] = *r.metrics->J_oracle_ratio;
    for (const auto& [name, value] : r.metrics->task_metrics) row.extra[name] = value;
  }
  return row;
}

// the columns of a row that come from the design's results (its wall time aside: a
// re-evaluation with the same numbers does not change the archive).
bool SameResults(const io::ArchiveRow& a, const io::ArchiveRow& b) {
  const auto same = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  if (a.extra.size() != b.extra.size()) return false;
  for (const auto& [name, value] : a.extra) {
    const auto it = b.extra.find(name);
    if (it == b.extra.end() || !same(value, it->second)) return false;
  }
  return a.generation == b.generation && a.design_id == b.design_id && a.parent_id == b.parent_id &&
         a.parent_generation == b.parent_generation && same(a.J_mean, b.J_mean) &&
         same(a.J_std, b.J_std) && same(a.R_per_step, b.R_per_step) &&
         same(a.R_per_episode, b.R_per_episode) && a.feasible == b.feasible && a.valid == b.valid &&
         a.status == b.status;
}

class SummarizeStep : public Stage {
 public:
  std::string_view name() const override { return "summarize"; }
  bool per_design() const override { return false; }

  JobSpec Spec(const StageContext& c) const override {
    JobSpec s = stage_util::GenerationJob(c, "summarize");
    s.needs_ok_upstream = false;  // invalid and failed designs are summarized too
    s.upstream = DesignRecords(c, "evaluate");
    for (const auto& f : DesignFiles(c, "design.yaml")) s.inputs.push_back(f);
    for (const auto& f : DesignFiles(c, "validation.txt")) s.inputs.push_back(f);
    for (const auto& f : DesignFiles(c, "metrics.h5"))
      s.digested.push_back(stage_util::MetricsInput(f));
    if (c.generation > 0) {
      s.upstream.push_back(RunTree::Record(c.tree.gen(c.generation - 1), "summarize"));
      s.inputs.push_back(c.tree.design_log(c.generation - 1));
    }
    // archive.h5 is derived from every summarized generation (RebuildArchive): the driver
    // remakes it when it is missing or damaged, without redoing a compaction.
    s.outputs = {c.tree.design_log(c.generation)};
    s.config = {{"designer", c.designer ? std::string(c.designer->kind()) : "?"},
                {"designer.fingerprint", c.designer ? c.designer->Fingerprint() : "?"},
                {"target", FormatNumber(c.config->target)},
                {"cost_structure", c.config->cost_structure}};
    return s;
  }

  BodyResult Run(const StageContext& c) const override {
    LEMCA_CHECK(c.designer != nullptr, "stage summarize needs a designer");
    SummaryContext sc;
    sc.task = c.task;
    sc.config = c.config;
    sc.generation = c.generation;
    if (c.generation > 0) sc.previous_log = c.fs->Read(c.tree.design_log(c.generation - 1));
    sc.archive = LoadResults(*c.fs, c.tree, c.generation);
    for (const DesignResult& r : sc.archive) {
      if (r.generation == c.generation) sc.new_designs.push_back(r);
    }
    sc.save_dir = c.tree.gen(c.generation) / "summary";
    if (c.progress != nullptr) {
      sc.progress = [progress = c.progress,
                     label = stage_util::GenerationJob(c, "summarize").Label()](
                        const std::string& line) { progress->Update(label, line); };
    }
    // the archive first (this generation's rows with every summarized one's), then the log.
    RebuildArchive(*c.fs, c.tree, c.config->target, c.generation);
    c.fs->Write(c.tree.design_log(c.generation), c.designer->Summarize(sc));
    return {};
  }
};

}  // namespace

std::string RebuildArchive(const FileSystem& fs, const RunTree& tree, double target,
                           int including) {
  std::vector<io::ArchiveRow> rows;
  for (int g = 0; fs.IsFile(tree.plan(g)); ++g) {
    const std::optional<JobRecord> summarized =
        ReadRecord(fs, RunTree::Record(tree.gen(g), "summarize"));
    if (g != including && !(summarized && summarized->outcome == Outcome::kOk)) continue;
    for (const PlanEntry& e : LoadPlan(fs, tree, g).designs) {
      rows.push_back(RowOf(LoadDesignResult(fs, tree, e, g), target));
    }
  }
  // the archive on disk, compared row by row; one that cannot be read is remade.
  const fs::path file = tree.archive();
  std::string why;
  if (!fs.IsFile(file)) {
    why = "missing";
  } else {
    try {
      const std::vector<io::ArchiveRow> old = io::ReadArchive(file);
      const bool same = old.size() == rows.size() &&
                        std::equal(old.begin(), old.end(), rows.begin(), SameResults);
      if (same) return "";
      why = "its rows differ from the run's results";
    } catch (const EnvironmentError&) {
      throw;
    } catch (const Error& e) {
      why = std::string("unreadable: ") + e.what();
    }
  }
  if (rows.empty()) return "";
  io::WriteArchive(file, rows);
  return file.string() + " rebuilt from " + std::to_string(rows.size()) +
         " rows of the summarized generations (" + why + ")";
}

const Stage& SummarizeStage() {
  static const SummarizeStep stage;
  return stage;
}

}  // namespace lemca::jobs
