// The run report: a ReportModel (report_model.h) drawn by scripts/plot_report.py and shown
// through templates/run.html.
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
#include "jobs/generation.h"
#include "jobs/report/markdown.h"
#include "jobs/report/report_model.h"
#include "jobs/report/report_util.h"
#include "jobs/report/sweep_section.h"
#include "jobs/scheduler/command_runner.h"
#include "jobs/scheduler/job.h"
#include "jobs/stages/stage.h"

namespace lemca::jobs {
namespace {

using report_util::Escape;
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

// links to an LLM proposal's prompts and replies, relative to the report folder.
std::string CallLinks(const ProposalUsage& p, const fs::path& out) {
  std::string h;
  auto link = [&](const fs::path& file, const std::string& text) {
    return "<a href=\"" + Escape(fs::relative(file, out).generic_string()) + "\">" + text + "</a>";
  };
  for (size_t n = 0; n < p.prompts.size(); ++n) {
    h += (n ? "; " : "") + std::string("call ") + std::to_string(n + 1) + ": " +
         link(p.prompts[n], "prompt");
    if (!p.replies[n].empty()) h += ", " + link(p.replies[n], "reply");
  }
  return h;
}

// whether the design in `dir` passed validation (its validate job ran and was ok).
bool Validated(const FileSystem& fs, const fs::path& dir) {
  const std::optional<JobRecord> record = ReadRecord(fs, RunTree::Record(dir, "validate"));
  return record && record->outcome == Outcome::kOk;
}

// the page's numbers and tables, from the model.
std::string Yes(bool b) { return b ? "yes" : "no"; }

std::string Anchor(const DesignResult& r) {
  return "<a href=\"#" + Escape(r.id) + "\">" + Escape(r.id) + "</a>";
}

std::string VerdictHtml(const ReportModel& m) {
  if (m.bo) {
    const BoVerdict& b = *m.bo;
    std::string v = "BO-MSC run of template <b>" + Escape(b.template_name) + "</b> (" +
                    std::to_string(b.per_round) +
                    " candidates per round; generation g is round g). ";
    return v + (b.best ? "The cheapest feasible candidate is <b>" + Escape(b.best->id) +
                             "</b> (J " + Num(b.best->metrics->J_mean) + ", R " +
                             Num(b.best->metrics->R_per_step_mean) +
                             " per step), found at evaluation " + std::to_string(b.found_at) +
                             " of " + std::to_string(b.evaluations) + "."
                       : "No candidate meets the target yet (" + std::to_string(b.evaluations) +
                             " evaluations).");
  }
  const FrontierVerdict& f = m.frontier;
  const double target = m.config.target;
  if (!f.cheapest_seed) {
    return "No seed monolith meets J &ge; " + Num(target) +
           ", so there is no frontier point at the target to beat.";
  }
  const double seed_r = f.cheapest_seed->metrics->R_per_step_mean;
  std::string v = "The cheapest seed monolith that meets J &ge; " + Num(target) + " is <b>" +
                  Escape(f.cheapest_seed->id) + "</b> (J " + Num(f.cheapest_seed->metrics->J_mean) +
                  ", R " + Num(seed_r) + " per step). ";
  if (!f.cheapest_offspring) return v + "No offspring meets the target.";
  const double r = f.cheapest_offspring->metrics->R_per_step_mean;
  const std::string who = "<b>" + Escape(f.cheapest_offspring->id) + "</b> (generation " +
                          std::to_string(f.cheapest_offspring->generation) + ", J " +
                          Num(f.cheapest_offspring->metrics->J_mean) + ", R " + Num(r) + ")";
  return v + (f.beaten() ? "<span class=ok>Beaten</span>: " + who + " costs " +
                               Num(100.0 * f.saving(), "%.1f") + " % less (" +
                               Num(seed_r / r, "%.2f") + "&times; cheaper)."
                         : "<span class=bad>Not beaten</span>: the cheapest feasible offspring " +
                               who + " costs as much or more.");
}

// the tokens and cost of an LLM run, and the proposals' calls.
std::string UsageHtml(const ReportModel& m, const fs::path& out) {
  if (!m.llm_usage) return "";
  const llm::UsageTotals& u = *m.llm_usage;
  std::string h = "<h2>LLM usage</h2><p>" + std::to_string(u.calls) + " calls, " +
                  std::to_string(u.prompt_tokens) + " prompt + " +
                  std::to_string(u.completion_tokens) + " completion tokens (" +
                  std::to_string(u.total_tokens) + " in all), " + Num(u.usd, "%.4f") +
                  " USD (the run's usage.json).</p>\n";
  h += "<table><tr><th>design</th><th>generation</th><th>calls</th><th>prompt tokens</th>"
       "<th>completion tokens</th><th>USD</th><th>exchange</th></tr>\n";
  for (const ReportDesign& d : m.designs) {
    if (!d.llm) continue;
    h += "<tr><td>" + Anchor(*d.result) + "</td><td>" + std::to_string(d.result->generation) +
         "</td><td>" + std::to_string(d.llm->usage.calls) + "</td><td>" +
         std::to_string(d.llm->usage.prompt_tokens) + "</td><td>" +
         std::to_string(d.llm->usage.completion_tokens) + "</td><td>" +
         Num(d.llm->usage.usd, "%.4f") + "</td><td>" + CallLinks(*d.llm, out) + "</td></tr>\n";
  }
  return h + "</table>\n";
}

std::string BestTable(const ReportModel& m) {
  std::string h =
      "<table><tr><th>generation</th><th>design</th><th>J</th><th>R/step</th><th>feasible</th>"
      "</tr>\n";
  for (int g = 0; g <= m.last; ++g) {
    const DesignResult* b = m.best_per_generation[g];
    if (!b) continue;
    h += "<tr><td>" + std::to_string(g) + "</td><td>" + Anchor(*b) + "</td><td>" +
         Num(b->metrics->J_mean) + "</td><td>" + Num(b->metrics->R_per_step_mean) + "</td><td>" +
         Yes(m.Feasible(*b)) + "</td></tr>\n";
  }
  return h + "</table>\n";
}

std::string DesignsTable(const ReportModel& m) {
  std::string h =
      "<table><tr><th>id</th><th>gen</th><th>parent</th><th>J</th><th>R/step</th>"
      "<th>feasible</th><th>status</th><th>name</th></tr>\n";
  for (const ReportDesign& d : m.designs) {
    const DesignResult& r = *d.result;
    const bool ok = r.status == "ok" && r.metrics;
    h += "<tr><td>" + Anchor(r) + "</td><td>" + std::to_string(r.generation) + "</td><td>" +
         Escape(r.parent.empty() ? "seed" : r.parent) + "</td><td>" +
         (ok ? Num(r.metrics->J_mean) : "") + "</td><td>" +
         (ok ? Num(r.metrics->R_per_step_mean) : "") + "</td><td>" + (ok ? Yes(d.feasible) : "") +
         "</td><td>" + Escape(r.status) + "</td><td>" + Escape(r.name) + "</td></tr>\n";
  }
  return h + "</table>\n";
}

// the plots the script draws, with what each shows; learning curves when a design was
// trained (train.h5), on CPU-seconds too when the logs have them.
struct Plot {
  const char* png;
  const char* caption;
};

std::vector<Plot> Plots(const ReportModel& m) {
  bool curves = false, cpu = false;
  for (const ReportDesign& d : m.designs) {
    for (const SeedCurve& c : d.curves) {
      curves = true;
      cpu = cpu || !c.cpu_s.empty();
    }
  }
  std::vector<Plot> plots = {
      {"plane.png",
       "The performance-resource plane: every design (colour: generation), the seed monoliths' "
       "frontier, the target. R is on a log axis when it spans more than a few times."},
      {"best.png", "The best design (feasible first, then cheapest) after each generation."},
      {"best_so_far.png",
       "The best design so far after each evaluated design (evaluation order): its J and R."}};
  if (curves) {
    plots.push_back({"learning.png",
                     "Learning curves: J of each training evaluation against environment steps, "
                     "one panel per design (best first), one line per training seed."});
  }
  if (cpu) {
    plots.push_back({"learning_cpu.png",
                     "The same learning curves against the training process's CPU-seconds."});
  }
  plots.push_back({"occupancy.png", "Mode occupancy of each design: the share of steps per mode."});
  plots.push_back({"genealogy.png", "The genealogy: which design each offspring came from."});
  return plots;
}

// data.json: what the plots are drawn from (also handy for people's own plots).
nlohmann::ordered_json PlotData(const ReportModel& m) {
  nlohmann::ordered_json data;
  data["task"] = m.config.task;
  data["cost_structure"] = m.config.cost_structure;
  data["target"] = m.config.target;
  // a BO-MSC run: round 0 is the optimiser's first candidates, not seed monoliths.
  data["bo"] = m.bo.has_value();
  data["designs"] = nlohmann::json::array();
  for (const ReportDesign& rd : m.designs) {
    const DesignResult& r = *rd.result;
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
    d["R"] = ok ? r.metrics->R_per_step_mean : 0.0;
    d["R_per_episode"] = ok ? r.metrics->R_per_episode_mean : 0.0;
    d["feasible"] = rd.feasible;
    d["mode_names"] = ok ? r.metrics->mode_names : std::vector<std::string>{};
    d["occupancy"] = ok ? r.metrics->mode_occupancy : std::vector<double>{};
    d["curves"] = nlohmann::json::array();
    for (const SeedCurve& c : rd.curves) {
      nlohmann::ordered_json curve;
      curve["seed"] = c.seed;
      curve["env_steps"] = c.env_steps;
      if (!c.cpu_s.empty()) curve["cpu_s"] = c.cpu_s;
      curve["J_eval"] = c.J_eval;
      d["curves"].push_back(curve);
    }
    data["designs"].push_back(d);
  }
  auto best_row = [&](const DesignResult* b, nlohmann::ordered_json row) {
    if (b) {
      row["id"] = b->id;
      row["J"] = b->metrics->J_mean;
      row["R"] = b->metrics->R_per_step_mean;
      row["feasible"] = m.Feasible(*b);
    }
    return row;
  };
  data["best_per_generation"] = nlohmann::json::array();
  for (int g = 0; g <= m.last; ++g) {
    data["best_per_generation"].push_back(best_row(m.best_per_generation[g], {{"generation", g}}));
  }
  data["best_so_far"] = nlohmann::json::array();
  for (size_t i = 0; i < m.best_so_far.size(); ++i) {
    data["best_so_far"].push_back(best_row(m.best_so_far[i], {{"evaluation", i + 1}}));
  }
  if (!m.bo && m.frontier.cheapest_seed) {
    const FrontierVerdict& f = m.frontier;
    data["frontier"] = {
        {"cheapest_feasible_seed", f.cheapest_seed->id},
        {"seed_R", f.cheapest_seed->metrics->R_per_step_mean},
        {"cheapest_feasible_offspring",
         f.cheapest_offspring ? f.cheapest_offspring->id : std::string()},
        {"offspring_R", f.cheapest_offspring ? f.cheapest_offspring->metrics->R_per_step_mean
                                             : std::numeric_limits<double>::quiet_NaN()},
        {"beaten", f.beaten()}};
  }
  return data;
}

// one design's section: its numbers, rollout feedback, LLM exchange, file and diffs.
std::string DesignSection(const FileSystem& fs, const ReportModel& m, const ReportDesign& d,
                          const fs::path& out) {
  const DesignResult& r = *d.result;
  // a design file is shown once it validated: one that did not may be any file at all.
  const bool shown_yaml = Validated(fs, d.dir);
  const std::string yaml =
      shown_yaml && fs.IsFile(d.dir / "design.yaml") ? fs.Read(d.dir / "design.yaml") : "";
  std::string h = "<h3 id=\"" + Escape(r.id) + "\">" + Escape(r.id) + " (generation " +
                  std::to_string(r.generation) + ", " + Escape(r.status) + ")</h3>\n";
  if (r.status == "ok" && r.metrics) {
    std::string occ;
    for (size_t i = 0; i < r.metrics->mode_names.size() && i < r.metrics->mode_occupancy.size();
         ++i) {
      occ += (i ? ", " : "") + Escape(r.metrics->mode_names[i]) + " " +
             Num(100.0 * r.metrics->mode_occupancy[i], "%.1f") + "%";
    }
    h += "<p>J " + Num(r.metrics->J_mean) + " &plusmn; " + Num(r.metrics->J_std, "%.3g") + ", R " +
         Num(r.metrics->R_per_step_mean) + " per step.</p>\n";
    // what the rollouts said about the design: the share of steps in each mode, and the
    // feedback table the designers read (metrics.h5 /feedback; older files: not recorded).
    h += "<details open><summary>rollout feedback</summary><p>mode occupancy: " + occ + "</p>" +
         MarkdownHtml(llm::FormatFeedback(r.metrics->feedback)) + "</details>\n";
  } else if (!r.reason.empty()) {
    h += "<p class=bad>" + Escape(r.reason) + "</p>\n";
  }
  if (d.llm) {
    h += "<p>LLM proposal: " + std::to_string(d.llm->usage.total_tokens) + " tokens in " +
         std::to_string(d.llm->usage.calls) + " calls, " + Num(d.llm->usage.usd, "%.4f") +
         " USD; " + CallLinks(*d.llm, out) + ".</p>\n";
  }
  h += shown_yaml ? "<details open><summary>design.yaml</summary><pre>" + Escape(yaml) +
                        "</pre></details>\n"
                  : std::string("<p>design.yaml is not shown: it has not validated.</p>\n");
  const ReportDesign* parent = nullptr;
  for (const ReportDesign& p : m.designs) {
    if (p.result->id == r.parent && p.result->generation == r.parent_generation) parent = &p;
  }
  if (!parent && fs.IsFile(d.dir / "proposal" / "diff.patch") &&
      fs.IsFile(d.dir / "proposal" / "bo.md")) {
    // a BO-MSC candidate: the diff to its template's centre, and what chose it.
    h += "<details><summary>diff against the template's centre</summary><pre>" +
         DiffHtml(fs.Read(d.dir / "proposal" / "diff.patch")) + "</pre><pre>" +
         Escape(fs.Read(d.dir / "proposal" / "bo.md")) + "</pre></details>\n";
  }
  if (parent && shown_yaml) {
    const std::string pyaml =
        fs.IsFile(parent->dir / "design.yaml") ? fs.Read(parent->dir / "design.yaml") : "";
    h += "<details><summary>diff against parent " + Escape(r.parent) + "</summary><pre>" +
         DiffHtml(UnifiedDiff(pyaml, yaml, r.parent + "/design.yaml", r.id + "/design.yaml")) +
         "</pre></details>\n";
  }
  return h;
}

}  // namespace

fs::path WriteReport(const fs::path& run_dir, const fs::path& sweep_dir, const fs::path& out_dir) {
  RealFileSystem fs;
  const RunTree tree(run_dir);
  const ReportModel m = LoadReportModel(fs, tree);
  const fs::path out = out_dir.empty() ? tree.report_dir() : out_dir;
  fs.MakeDirs(out);
  const double target = m.config.target;

  nlohmann::ordered_json data = PlotData(m);
  const std::optional<fs::path> sweep = FindSweep(run_dir, sweep_dir);
  const std::optional<SweepSection> sweep_section =
      sweep ? std::optional(MakeSweepSection(*sweep, m.results, target)) : std::nullopt;
  if (sweep_section) data["sweep"] = sweep_section->data;
  // a report of the same run state is not redrawn (a rerun of a finished run does nothing):
  // data.json carries a hash of everything the page shows.
  std::string shown = fs.Read(tree.run_yaml());
  for (const ReportDesign& d : m.designs) {
    if (fs.IsFile(d.dir / "design.yaml")) shown += fs.Read(d.dir / "design.yaml");
  }
  if (fs.IsFile(tree.design_log(m.last))) shown += fs.Read(tree.design_log(m.last));
  if (fs.IsFile(tree.run() / "usage.json")) shown += fs.Read(tree.run() / "usage.json");
  data["content_hash"] = HashHex(shown + data.dump() + CodeVersion());
  const std::string data_text = data.dump(1) + "\n";
  const std::vector<Plot> plots = Plots(m);
  bool current = fs.IsFile(out / "data.json") && fs.Read(out / "data.json") == data_text &&
                 fs.IsFile(out / "index.html");
  for (const Plot& p : plots) current = current && fs.IsFile(out / p.png);
  current = current && (!sweep_section || fs.IsFile(out / "sweep.png"));
  if (current) return out;
  fs.Write(out / "data.json", data_text);

  // plots: the script draws them from data.json.
  std::string plot_html;
  const Captured plot =
      report_util::DrawPlots(ScriptsDir() / "plot_report.py", out / "data.json", out);
  if (!plot.result.ok()) {
    plot_html =
        "<p class=bad>" +
        Escape("plots could not be drawn (" + plot.result.Describe() + "): " + plot.output) +
        "</p>\n";
  }
  for (const Plot& p : plots) {
    if (!fs.IsFile(out / p.png)) continue;
    plot_html += std::string("<figure><img src=\"") + p.png + "\" alt=\"" + p.png +
                 "\"><figcaption>" + p.caption + "</figcaption></figure>\n";
  }

  std::string returned;
  if (const DesignResult* b = m.returned()) {
    returned = "<h2>Returned design (archive argmin)</h2><p>" + Anchor(*b) + " (generation " +
               std::to_string(b->generation) + "): J " + Num(b->metrics->J_mean) + " &plusmn; " +
               Num(b->metrics->J_std, "%.3g") + ", R " + Num(b->metrics->R_per_step_mean) +
               " per step (" + Num(b->metrics->R_per_episode_mean) + " per episode), " +
               (m.Feasible(*b) ? "<span class=ok>feasible</span>"
                               : "<span class=bad>not feasible</span>") +
               ". " + Escape(b->name) + "</p>\n";
  }
  std::string each;
  for (const ReportDesign& d : m.designs) each += DesignSection(fs, m, d, out);
  std::string log;
  if (fs.IsFile(tree.design_log(m.last))) {
    log = "<h2>Design log after generation " + std::to_string(m.last) + "</h2>\n" +
          MarkdownHtml(fs.Read(tree.design_log(m.last)));
  }
  const std::string page = report_util::RenderPage(
      "run.html",
      {{"run_name", Escape(tree.run().filename().string())},
       {"run_path", Escape(tree.run().string())},
       {"overview", "Task <b>" + Escape(m.config.task) + "</b>, cost structure <b>" +
                        Escape(m.config.cost_structure) + "</b>, target J &ge; <b>" + Num(target) +
                        "</b>, " + std::to_string(m.last + 1) + " generations (0.." +
                        std::to_string(m.last) + "), " + std::to_string(m.results.size()) +
                        " designs."},
       {"returned", returned},
       {"verdict_heading", m.bo ? "BO-MSC" : "Against the monolith frontier at the target"},
       {"verdict", VerdictHtml(m)},
       {"llm_usage", UsageHtml(m, out)},
       {"plots", plot_html},
       {"sweep", sweep_section ? sweep_section->html : ""},
       {"best_table", BestTable(m)},
       {"designs_table", DesignsTable(m)},
       {"each_design", each},
       {"design_log", log},
       {"run_config", Escape(fs.Read(tree.run_yaml()))}});
  fs.Write(out / "index.html", page);
  return out;
}

}  // namespace lemca::jobs
