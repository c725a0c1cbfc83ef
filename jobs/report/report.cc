#include "jobs/report/report.h"

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "engine/core/check.h"
#include "engine/core/diff.h"
#include "engine/core/hash.h"
#include "engine/core/yaml_io.h"
#include "engine/llm/feedback_table.h"
#include "jobs/bo/bo_run.h"
#include "jobs/generation.h"
#include "jobs/report/report_util.h"
#include "jobs/report/sweep_section.h"
#include "jobs/scheduler/command_runner.h"
#include "jobs/scheduler/job.h"
#include "jobs/search/selection.h"
#include "jobs/stages/stage.h"

namespace lemca::jobs {
namespace {

using report_util::Escape;
using report_util::kPageHead;
using report_util::kPageTail;
using report_util::kStyle;
using report_util::LastGeneration;
using report_util::Num;
using report_util::ScriptsDir;

// a diff with its added and removed lines coloured.
std::string DiffHtml(const std::string& diff) {
  std::string html;
  size_t start = 0;
  while (start < diff.size()) {
    size_t end = diff.find('\n', start);
    if (end == std::string::npos) end = diff.size();
    const std::string line = diff.substr(start, end - start);
    const char* cls = line.rfind("+++", 0) == 0 || line.rfind("---", 0) == 0 ? "h"
                      : !line.empty() && line[0] == '+'                      ? "a"
                      : !line.empty() && line[0] == '-'                      ? "d"
                      : !line.empty() && line[0] == '@'                      ? "h"
                                                                             : "";
    html += std::string("<span class=\"") + cls + "\">" + Escape(line) + "</span>\n";
    start = end + 1;
  }
  return html;
}

// whether the design in `dir` passed validation (its validate job ran and was ok).
bool Validated(const FileSystem& fs, const fs::path& dir) {
  const std::optional<JobRecord> record = ReadRecord(fs, RunTree::Record(dir, "validate"));
  return record && record->outcome == Outcome::kOk;
}

}  // namespace

fs::path WriteReport(const fs::path& run_dir, const fs::path& sweep_dir) {
  RealFileSystem fs;
  const RunTree tree(run_dir);
  const RunConfig config = LoadFrozenConfig(fs, tree);
  const int last = LastGeneration(fs, tree);
  if (last < 0)
    throw Error(run_dir.string() + ": nothing to report yet (no generation has started)");
  const std::vector<DesignResult> results = LoadResults(fs, tree, last);
  const fs::path out = tree.report_dir();
  fs.MakeDirs(out);
  const double target = config.target;

  // data.json: what the plots are drawn from (also handy for people's own plots).
  nlohmann::ordered_json data;
  data["task"] = config.task;
  data["cost_structure"] = config.cost_structure;
  data["target"] = target;
  // a BO-MSC run: round 0 is the optimiser's first candidates, not seed monoliths.
  data["bo"] = bo::IsBoRun(fs, tree);
  data["designs"] = nlohmann::json::array();
  std::map<std::pair<int, std::string>, const DesignResult*> by_key;
  for (const DesignResult& r : results) {
    by_key[{r.generation, r.id}] = &r;
    nlohmann::ordered_json d;
    d["id"] = r.id;
    d["generation"] = r.generation;
    d["parent"] = r.parent;
    d["parent_generation"] = r.parent_generation;
    d["status"] = r.status;
    d["reason"] = r.reason;
    d["name"] = r.name;
    const bool ok = r.status == "ok" && r.metrics;
    d["J"] = ok ? r.metrics->J_mean : 0.0;
    d["J_std"] = ok ? r.metrics->J_std : 0.0;
    d["R"] = ok ? r.metrics->R_per_step : 0.0;
    d["R_per_episode"] = ok ? r.metrics->R_per_episode : 0.0;
    d["feasible"] = ok && Feasible(ToCandidate(r), target);
    d["mode_names"] = ok ? r.metrics->mode_names : std::vector<std::string>{};
    d["occupancy"] = ok ? r.metrics->mode_occupancy : std::vector<double>{};
    data["designs"].push_back(d);
  }
  // the best design (feasible first) among everything evaluated up to each generation.
  std::vector<const DesignResult*> best(last + 1, nullptr);
  data["best_per_generation"] = nlohmann::json::array();
  for (int g = 0; g <= last; ++g) {
    for (const DesignResult& r : results) {
      if (r.generation > g || r.status != "ok" || !r.metrics) continue;
      if (!best[g] || RanksBefore(ToCandidate(r), ToCandidate(*best[g]), target)) best[g] = &r;
    }
    nlohmann::ordered_json row;
    row["generation"] = g;
    if (best[g]) {
      row["id"] = best[g]->id;
      row["J"] = best[g]->metrics->J_mean;
      row["R"] = best[g]->metrics->R_per_step;
      row["feasible"] = Feasible(ToCandidate(*best[g]), target);
    }
    data["best_per_generation"].push_back(row);
  }
  // the question a run answers: does any offspring meet the target more cheaply than the
  // cheapest seed monolith that meets it?
  const DesignResult* cheapest_seed = nullptr;
  const DesignResult* cheapest_offspring = nullptr;
  for (const DesignResult& r : results) {
    if (r.status != "ok" || !r.metrics || !Feasible(ToCandidate(r), target)) continue;
    const DesignResult*& slot = r.generation == 0 ? cheapest_seed : cheapest_offspring;
    if (!slot || RanksBefore(ToCandidate(r), ToCandidate(*slot), target)) slot = &r;
  }
  std::string verdict;
  const bool bo_run = bo::IsBoRun(fs, tree);
  if (bo_run) {
    // a BO-MSC run has no seeds: its rounds are the optimiser's (jobs/bo/bo_run.h).
    const bo::BoSettings b =
        bo::ParseSettings(fs.Read(bo::SettingsFile(tree)), bo::SettingsFile(tree).string());
    verdict = "BO-MSC run of template <b>" + Escape(b.template_name) + "</b> (" +
              std::to_string(b.per_round) + " candidates per round; generation g is round g). ";
    int evaluation = 0, found = 0;
    const DesignResult* best_bo = nullptr;
    for (const DesignResult& r : results) {
      if (r.status == "pending") continue;
      ++evaluation;
      if (r.status != "ok" || !r.metrics || !Feasible(ToCandidate(r), target)) continue;
      if (!best_bo || RanksBefore(ToCandidate(r), ToCandidate(*best_bo), target)) {
        best_bo = &r;
        found = evaluation;
      }
    }
    verdict +=
        best_bo
            ? "The cheapest feasible candidate is <b>" + Escape(best_bo->id) + "</b> (J " +
                  Num(best_bo->metrics->J_mean) + ", R " + Num(best_bo->metrics->R_per_step) +
                  " per step), found at evaluation " + std::to_string(found) + " of " +
                  std::to_string(evaluation) + "."
            : "No candidate meets the target yet (" + std::to_string(evaluation) + " evaluations).";
  } else if (!cheapest_seed) {
    verdict = "No seed monolith meets J &ge; " + Num(target) +
              ", so there is no frontier point "
              "at the target to beat.";
  } else {
    const double seed_r = cheapest_seed->metrics->R_per_step;
    verdict = "The cheapest seed monolith that meets J &ge; " + Num(target) + " is <b>" +
              Escape(cheapest_seed->id) + "</b> (J " + Num(cheapest_seed->metrics->J_mean) +
              ", R " + Num(seed_r) + " per step). ";
    if (!cheapest_offspring) {
      verdict += "No offspring meets the target.";
    } else {
      const double r = cheapest_offspring->metrics->R_per_step;
      const std::string who = "<b>" + Escape(cheapest_offspring->id) + "</b> (generation " +
                              std::to_string(cheapest_offspring->generation) + ", J " +
                              Num(cheapest_offspring->metrics->J_mean) + ", R " + Num(r) + ")";
      verdict += r < seed_r
                     ? "<span class=ok>Beaten</span>: " + who + " costs " +
                           Num(100.0 * (1.0 - r / seed_r), "%.1f") + " % less (" +
                           Num(seed_r / r, "%.2f") + "&times; cheaper)."
                     : "<span class=bad>Not beaten</span>: the cheapest feasible offspring " + who +
                           " costs as much or more.";
    }
    data["frontier"] = {
        {"cheapest_feasible_seed", cheapest_seed->id},
        {"seed_R", seed_r},
        {"cheapest_feasible_offspring",
         cheapest_offspring ? cheapest_offspring->id : std::string()},
        {"offspring_R", cheapest_offspring ? cheapest_offspring->metrics->R_per_step
                                           : std::numeric_limits<double>::quiet_NaN()},
        {"beaten", cheapest_offspring && cheapest_offspring->metrics->R_per_step < seed_r}};
  }
  const std::optional<fs::path> sweep = FindSweep(run_dir, sweep_dir);
  const std::optional<SweepSection> sweep_section =
      sweep ? std::optional(MakeSweepSection(*sweep, results, target)) : std::nullopt;
  if (sweep_section) data["sweep"] = sweep_section->data;
  // a report of the same run state is not redrawn (a rerun of a finished run does nothing):
  // data.json carries a hash of everything the page shows.
  std::string shown = fs.Read(tree.run_yaml());
  for (const DesignResult& r : results) {
    const fs::path yaml = tree.design(r.generation, r.id) / "design.yaml";
    if (fs.IsFile(yaml)) shown += fs.Read(yaml);
  }
  if (fs.IsFile(tree.design_log(last))) shown += fs.Read(tree.design_log(last));
  data["content_hash"] = HashHex(shown + data.dump() + CodeVersion());
  const std::string data_text = data.dump(1) + "\n";
  bool current = fs.IsFile(out / "data.json") && fs.Read(out / "data.json") == data_text &&
                 fs.IsFile(out / "index.html");
  for (const char* png : {"plane.png", "best.png", "occupancy.png", "genealogy.png"}) {
    current = current && fs.IsFile(out / png);
  }
  current = current && (!sweep_section || fs.IsFile(out / "sweep.png"));
  if (current) return out;
  fs.Write(out / "data.json", data_text);

  // plots: the script draws them from data.json.
  std::string plot_note;
  const fs::path script = ScriptsDir() / "plot_report.py";
  const Captured plot = RunAndCapture(
      {"/usr/bin/python3", script.string(), (out / "data.json").string(), out.string()});
  if (!plot.result.ok()) {
    plot_note = "plots could not be drawn (" + plot.result.Describe() + "): " + plot.output;
  }

  // the page.
  std::string h = "<!doctype html><html><head><meta charset=\"utf-8\"><title>lemca run " +
                  Escape(tree.run().filename().string()) + "</title><style>" + kStyle + "</style>" +
                  kPageHead + "</head><body>\n";
  h += "<h1>lemca run " + Escape(tree.run().string()) + "</h1>\n";
  h += "<p>Task <b>" + Escape(config.task) + "</b>, cost structure <b>" +
       Escape(config.cost_structure) + "</b>, target J &ge; <b>" + Num(target) + "</b>, " +
       std::to_string(last + 1) + " generations (0.." + std::to_string(last) + "), " +
       std::to_string(results.size()) + " designs.</p>\n";
  const DesignResult* returned = best[last];
  if (returned) {
    h += "<h2>Returned design (archive argmin)</h2><p><a href=\"#" + Escape(returned->id) + "\">" +
         Escape(returned->id) + "</a> (generation " + std::to_string(returned->generation) +
         "): J " + Num(returned->metrics->J_mean) + " &plusmn; " +
         Num(returned->metrics->J_std, "%.3g") + ", R " + Num(returned->metrics->R_per_step) +
         " per step (" + Num(returned->metrics->R_per_episode) + " per episode), " +
         (Feasible(ToCandidate(*returned), target) ? "<span class=ok>feasible</span>"
                                                   : "<span class=bad>not feasible</span>") +
         ". " + Escape(returned->name) + "</p>\n";
  }
  h += std::string(bo_run ? "<h2>BO-MSC</h2><p>"
                          : "<h2>Against the monolith frontier at the target</h2><p>") +
       verdict + "</p>\n";
  h += "<h2>Plots</h2>\n";
  if (!plot_note.empty()) h += "<p class=bad>" + Escape(plot_note) + "</p>\n";
  for (const char* png : {"plane.png", "best.png", "occupancy.png", "genealogy.png"}) {
    if (fs.IsFile(out / png))
      h += std::string("<p><img src=\"") + png + "\" alt=\"" + png + "\"></p>\n";
  }
  if (sweep_section) h += sweep_section->html;
  h += "<h2>Best design per generation</h2><table><tr><th>generation</th><th>design</th><th>J</th>"
       "<th>R/step</th><th>feasible</th></tr>\n";
  for (int g = 0; g <= last; ++g) {
    if (!best[g]) continue;
    h += "<tr><td>" + std::to_string(g) + "</td><td><a href=\"#" + Escape(best[g]->id) + "\">" +
         Escape(best[g]->id) + "</a></td><td>" + Num(best[g]->metrics->J_mean) + "</td><td>" +
         Num(best[g]->metrics->R_per_step) + "</td><td>" +
         (Feasible(ToCandidate(*best[g]), target) ? "yes" : "no") + "</td></tr>\n";
  }
  h += "</table>\n<h2>Designs</h2><table><tr><th>id</th><th>gen</th><th>parent</th><th>J</th>"
       "<th>R/step</th><th>feasible</th><th>status</th><th>name</th></tr>\n";
  for (const DesignResult& r : results) {
    const bool ok = r.status == "ok" && r.metrics;
    h += "<tr><td><a href=\"#" + Escape(r.id) + "\">" + Escape(r.id) + "</a></td><td>" +
         std::to_string(r.generation) + "</td><td>" + Escape(r.parent.empty() ? "seed" : r.parent) +
         "</td><td>" + (ok ? Num(r.metrics->J_mean) : "") + "</td><td>" +
         (ok ? Num(r.metrics->R_per_step) : "") + "</td><td>" +
         (ok ? (Feasible(ToCandidate(r), target) ? "yes" : "no") : "") + "</td><td>" +
         Escape(r.status) + "</td><td>" + Escape(r.name) + "</td></tr>\n";
  }
  h += "</table>\n<h2>Each design</h2>\n";
  for (const DesignResult& r : results) {
    const fs::path dir = tree.design(r.generation, r.id);
    // a design file is shown once it validated: one that did not may be any file at all.
    const bool shown_yaml = Validated(fs, dir);
    const std::string yaml =
        shown_yaml && fs.IsFile(dir / "design.yaml") ? fs.Read(dir / "design.yaml") : "";
    h += "<h3 id=\"" + Escape(r.id) + "\">" + Escape(r.id) + " (generation " +
         std::to_string(r.generation) + ", " + Escape(r.status) + ")</h3>\n";
    if (r.status == "ok" && r.metrics) {
      std::string occ;
      for (size_t i = 0; i < r.metrics->mode_names.size() && i < r.metrics->mode_occupancy.size();
           ++i) {
        occ += (i ? ", " : "") + Escape(r.metrics->mode_names[i]) + " " +
               Num(100.0 * r.metrics->mode_occupancy[i], "%.1f") + "%";
      }
      h += "<p>J " + Num(r.metrics->J_mean) + " &plusmn; " + Num(r.metrics->J_std, "%.3g") +
           ", R " + Num(r.metrics->R_per_step) + " per step.</p>\n";
      // what the rollouts said about the design: the share of steps in each mode, and the
      // feedback table the designers read (metrics.h5 /feedback; older files: not recorded).
      h += "<details open><summary>rollout feedback</summary><p>mode occupancy: " + occ +
           "</p><pre>" + Escape(FormatFeedback(r.metrics->feedback)) + "</pre></details>\n";
    } else if (!r.reason.empty()) {
      h += "<p class=bad>" + Escape(r.reason) + "</p>\n";
    }
    h += shown_yaml ? "<details open><summary>design.yaml</summary><pre>" + Escape(yaml) +
                          "</pre></details>\n"
                    : std::string("<p>design.yaml is not shown: it has not validated.</p>\n");
    auto parent = by_key.find({r.parent_generation, r.parent});
    if (parent == by_key.end() && fs.IsFile(dir / "proposal" / "diff.patch") &&
        fs.IsFile(dir / "proposal" / "bo.md")) {
      // a BO-MSC candidate: the diff to its template's centre, and what chose it.
      h += "<details><summary>diff against the template's centre</summary><pre>" +
           DiffHtml(fs.Read(dir / "proposal" / "diff.patch")) + "</pre><pre>" +
           Escape(fs.Read(dir / "proposal" / "bo.md")) + "</pre></details>\n";
    }
    if (parent != by_key.end() && shown_yaml) {
      const fs::path pdir = tree.design(parent->second->generation, parent->second->id);
      const std::string pyaml =
          fs.IsFile(pdir / "design.yaml") ? fs.Read(pdir / "design.yaml") : "";
      h += "<details><summary>diff against parent " + Escape(r.parent) + "</summary><pre>" +
           DiffHtml(UnifiedDiff(pyaml, yaml, r.parent + "/design.yaml", r.id + "/design.yaml")) +
           "</pre></details>\n";
    }
  }
  if (fs.IsFile(tree.design_log(last))) {
    h += "<h2>Design log after generation " + std::to_string(last) + "</h2><pre>" +
         Escape(fs.Read(tree.design_log(last))) + "</pre>\n";
  }
  h += "<h2>Run config</h2><pre>" + Escape(fs.Read(tree.run_yaml())) + "</pre>\n" + kPageTail +
       "</body></html>\n";
  fs.Write(out / "index.html", h);
  return out;
}

}  // namespace lemca::jobs
