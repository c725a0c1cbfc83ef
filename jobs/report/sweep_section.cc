#include "jobs/report/sweep_section.h"

#include "engine/core/check.h"
#include "engine/io/artifacts.h"
#include "jobs/report/report_util.h"
#include "tasks/clutter-nav/clutter_nav_eval.h"
#include "tasks/clutter-nav/clutter_nav_sweep.h"

namespace lemca::jobs {
namespace {

using report_util::Escape;
using report_util::Num;

double Extra(const io::ArchiveRow& row, const char* key, const fs::path& file) {
  const auto it = row.extra.find(key);
  if (it == row.extra.end()) {
    throw Error(file.string() + ": row " + row.design_id + " has no column " + key +
                " (not a sweep table)");
  }
  return it->second;
}

}  // namespace

std::optional<fs::path> FindSweep(const fs::path& run_dir, const fs::path& sweep_dir) {
  if (!sweep_dir.empty()) return sweep_dir;
  if (fs::is_regular_file(run_dir / "sweep" / "sweep.h5")) return run_dir / "sweep";
  return std::nullopt;
}

SweepSection MakeSweepSection(const fs::path& sweep_dir, const std::vector<DesignResult>& designs,
                              double target) {
  const fs::path file = sweep_dir / "sweep.h5";
  const std::vector<io::ArchiveRow> archive = io::ReadArchive(file);
  // the rows as the sweep wrote them (frontier by the sweep's own rule).
  std::vector<nav::SweepRow> rows;
  for (const io::ArchiveRow& a : archive) {
    nav::SweepRow r;
    r.cost = a.R_per_step;
    r.success_rate = Extra(a, "success_rate", file);
    r.inv_cpt90 = Extra(a, "inv_cpt90", file);
    r.episodes = static_cast<int>(Extra(a, "episodes", file));
    rows.push_back(r);
  }
  const std::vector<int> frontier = nav::ParetoFrontier(rows);

  SweepSection s;
  nlohmann::ordered_json& d = s.data;
  d["dir"] = sweep_dir.string();
  d["target"] = target;
  d["success_bar"] = nav::kSuccessBar;
  d["rows"] = nlohmann::json::array();
  for (size_t i = 0; i < rows.size(); ++i) {
    d["rows"].push_back({{"id", archive[i].design_id},
                         {"R", rows[i].cost},
                         {"inv_cpt90", rows[i].inv_cpt90},
                         {"success_rate", rows[i].success_rate},
                         {"episodes", rows[i].episodes}});
  }
  d["frontier"] = nlohmann::json::array();
  for (int i : frontier) d["frontier"].push_back(archive[i].design_id);
  // the run's designs over the sweep: those whose metrics report 1/cpt90.
  d["designs"] = nlohmann::json::array();
  for (const DesignResult& r : designs) {
    if (r.status != "ok" || !r.metrics) continue;
    const auto inv = r.metrics->task_metrics.find("inv_cpt90");
    const auto success = r.metrics->task_metrics.find("success_rate");
    if (inv == r.metrics->task_metrics.end() || success == r.metrics->task_metrics.end()) continue;
    d["designs"].push_back({{"id", r.id},
                            {"generation", r.generation},
                            {"R", r.metrics->R_per_step_mean},
                            {"inv_cpt90", inv->second},
                            {"success_rate", success->second}});
  }

  // the page: what was swept, the frontier rows, the cheapest row at the run's target.
  const nav::SweepRow* cheapest = nullptr;
  std::string cheapest_id;
  for (size_t i = 0; i < rows.size(); ++i) {
    const nav::SweepRow& r = rows[i];
    if (r.success_rate >= nav::kSuccessBar && r.inv_cpt90 >= target &&
        (!cheapest || r.cost < cheapest->cost)) {
      cheapest = &r;
      cheapest_id = archive[i].design_id;
    }
  }
  std::string& h = s.html;
  h = "<h2>Dense monolith sweep</h2>\n<p>" + std::to_string(rows.size()) + " configurations of " +
      Escape(sweep_dir.string()) + " (" +
      (rows.empty() ? "0" : std::to_string(rows.front().episodes)) + " episodes each), " +
      std::to_string(frontier.size()) + " on the Pareto frontier (success &ge; " +
      Num(nav::kSuccessBar) + "); " + std::to_string(d["designs"].size()) +
      " designs of this run drawn over it. ";
  h += cheapest ? "The cheapest row with 1/cpt90 &ge; " + Num(target) + " is <b>" + cheapest_id +
                      "</b> (R " + Num(cheapest->cost) + " per step, 1/cpt90 " +
                      Num(cheapest->inv_cpt90) + ").</p>\n"
                : "No row reaches 1/cpt90 &ge; " + Num(target) + ".</p>\n";
  h += "<p><img src=\"sweep.png\" alt=\"sweep.png\"></p>\n";
  h += "<table><tr><th>frontier row</th><th>R/step</th><th>1/cpt90</th><th>success</th></tr>\n";
  for (int i : frontier) {
    h += "<tr><td>" + archive[i].design_id + "</td><td>" + Num(rows[i].cost) + "</td><td>" +
         Num(rows[i].inv_cpt90) + "</td><td>" + Num(rows[i].success_rate) + "</td></tr>\n";
  }
  h += "</table>\n";
  return s;
}

}  // namespace lemca::jobs
