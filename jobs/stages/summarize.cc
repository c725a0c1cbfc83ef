// summarize: the generation's archive rows and the designer's compacted design log.
#include <cmath>

#include "engine/core/check.h"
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
    row.R_per_step = r.metrics->R_per_step;
    row.R_per_episode = r.metrics->R_per_episode;
    row.feasible = Feasible(ToCandidate(r), target);
    row.extra["R_per_step_std"] = r.metrics->R_per_step_std;
    if (r.metrics->J_oracle_ratio) row.extra["J_oracle_ratio"] = *r.metrics->J_oracle_ratio;
    for (const auto& [name, value] : r.metrics->task_metrics) row.extra[name] = value;
  }
  return row;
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
    s.outputs = {c.tree.design_log(c.generation)};
    s.shared_outputs = {c.tree.archive()};  // rows of this generation replaced in place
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
    std::vector<io::ArchiveRow> rows;
    for (const DesignResult& r : sc.archive) {
      if (r.generation != c.generation) continue;
      sc.new_designs.push_back(r);
      rows.push_back(RowOf(r, c.config->target));
    }
    sc.save_dir = c.tree.gen(c.generation) / "summary";
    // the archive first (rows of this generation replaced), then the log.
    io::AppendArchive(c.tree.archive(), rows);
    c.fs->Write(c.tree.design_log(c.generation), c.designer->Summarize(sc));
    return {};
  }
};

}  // namespace

const Stage& SummarizeStage() {
  static const SummarizeStep stage;
  return stage;
}

}  // namespace lemca::jobs
