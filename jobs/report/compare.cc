#include "jobs/report/compare.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "engine/core/check.h"
#include "engine/core/yaml_io.h"
#include "jobs/bo/bo_run.h"
#include "jobs/generation.h"
#include "jobs/report/report.h"
#include "jobs/report/report_model.h"
#include "jobs/report/report_util.h"
#include "jobs/scheduler/command_runner.h"
#include "jobs/search/selection.h"
#include "jobs/stages/stage.h"

namespace lemca::jobs {
namespace {

using report_util::Escape;
using report_util::Num;

struct RunSummary {
  fs::path dir;
  RunConfig config;
  std::string kind;                   // "ga" | "bo"
  std::string label;                  // the variant, or "BO-MSC T1"
  std::vector<DesignResult> results;  // evaluation order: generation (round), then plan order
  int generations = 0;
  const DesignResult* returned = nullptr;
  const DesignResult* cheapest_seed = nullptr;  // the monolith frontier at the target (GA runs)
  std::vector<DesignResult> done;               // the evaluated ones (not pending), same order
  std::vector<double> best_r;  // best feasible R/step after each of `done` (inf while none)
  double wall_s = 0.0;         // synthesize + evaluate time summed over `done`, second
  int training_seeds = 0;      // MSC-PPO seeds per design (the run's, else its budget's); 0: none
};

// the trainings of each design of the run: msc-ppo's seeds, else its budget's; 0 for a kind
// that trains nothing (a planner).
int TrainingSeeds(const RunConfig& config) {
  try {
    return SynthesizerOptionsOf(config)->trainings();
  } catch (const Error&) {
    return 0;
  }
}

RunSummary Summarize(const FileSystem& fs, const fs::path& dir) {
  RunSummary s;
  s.dir = dir;
  const RunTree tree(dir);
  s.config = LoadFrozenConfig(fs, tree);
  const int last = report_util::LastGeneration(fs, tree);
  s.generations = last + 1;
  s.results = LoadResults(fs, tree, last);
  if (bo::IsBoRun(fs, tree)) {
    s.kind = "bo";
    const bo::BoSettings b =
        bo::ParseSettings(fs.Read(bo::SettingsFile(tree)), bo::SettingsFile(tree).string());
    s.label = "BO-MSC " + b.template_name;
  } else {
    s.kind = "ga";
    s.label = s.config.variant;
  }
  s.returned = ArchiveArgmin(s.results, s.config.target);
  for (const DesignResult& r : s.results) {
    if (r.status != "ok" || !r.metrics) continue;
    const bool seed = s.kind == "ga" && r.generation == 0;
    if (seed && Feasible(ToCandidate(r), s.config.target) &&
        (!s.cheapest_seed ||
         r.metrics->R_per_step_mean < s.cheapest_seed->metrics->R_per_step_mean))
      s.cheapest_seed = &r;
  }
  for (const DesignResult& r : s.results) {
    if (r.status == "pending") continue;
    s.done.push_back(r);
    s.wall_s += r.wall_s;
  }
  s.best_r = bo::BestFeasibleCurve(s.done, s.config.target);
  s.training_seeds = TrainingSeeds(s.config);
  return s;
}

// the evaluation counts the best-after-k table shows: a fixed ladder up to the longest run,
// and that run's own count.
std::vector<size_t> EvaluationLadder(const std::vector<RunSummary>& runs) {
  size_t longest = 0;
  for (const RunSummary& s : runs) longest = std::max(longest, s.done.size());
  std::vector<size_t> ks;
  for (size_t k : {3, 6, 10, 15, 20, 30, 40, 50, 60, 80, 100, 150, 200}) {
    if (k < longest) ks.push_back(k);
  }
  if (longest > 0) ks.push_back(longest);
  return ks;
}

// the table behind the BO-MSC and ablation curves: best feasible R/step after k evaluations
// per run ("-" past a run's last evaluation, "none" while nothing is feasible).
std::string BestAfterTable(const std::vector<RunSummary>& runs) {
  const std::vector<size_t> ks = EvaluationLadder(runs);
  std::string h =
      "<h2>Best feasible R/step after k evaluations</h2><p>Evaluations in the order they were "
      "made (generation or round, then plan order); the design wall time is the synthesize and "
      "evaluate time of the run's designs, summed (runs side by side share the cores).</p>"
      "<table id=\"best-after-k\"><tr><th>run</th><th>search</th>";
  for (size_t k : ks) h += "<th>" + std::to_string(k) + "</th>";
  h += "<th>design wall time (min)</th></tr>\n";
  for (const RunSummary& s : runs) {
    h += "<tr><td>" + Escape(s.dir.filename().string()) + "</td><td>" + Escape(s.label) + "</td>";
    for (size_t k : ks) {
      std::string cell = "-";
      if (k <= s.best_r.size()) {
        const double r = s.best_r[k - 1];
        cell = std::isfinite(r) ? Num(r) : "none";
      }
      h += "<td>" + cell + "</td>";
    }
    h += "<td>" + Num(s.wall_s / 60.0, "%.1f") + "</td></tr>\n";
  }
  return h + "</table>\n";
}

// the returned design's R over the cheapest feasible seed monolith's (the paper's grid table:
// below 0.8 is the paper's >= 20 % saving); empty when either is missing or infeasible.
std::string RatioCell(const RunSummary& s) {
  if (!s.returned || !s.cheapest_seed || !Feasible(ToCandidate(*s.returned), s.config.target))
    return "";
  const double seed_r = s.cheapest_seed->metrics->R_per_step_mean;
  if (!(seed_r > 0)) return "";
  return Num(s.returned->metrics->R_per_step_mean / seed_r, "%.3f") + " (vs " +
         Escape(s.cheapest_seed->id) + ")";
}

// 1/R of the best feasible design after each step (null while none is feasible).
nlohmann::json Reciprocal(const std::vector<double>& best_r) {
  nlohmann::json out = nlohmann::json::array();
  for (double r : best_r)
    out.push_back(std::isfinite(r) && r > 0 ? nlohmann::json(1.0 / r) : nlohmann::json());
  return out;
}

}  // namespace

std::vector<fs::path> ExpandRuns(const fs::path& dir) {
  if (fs::is_regular_file(dir / "run.yaml")) return {dir};
  std::vector<fs::path> runs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_directory() && fs::is_regular_file(e.path() / "run.yaml")) runs.push_back(e.path());
  }
  if (ec) throw Error(dir.string() + ": cannot list (" + ec.message() + ")");
  std::sort(runs.begin(), runs.end());
  if (runs.empty())
    throw Error(dir.string() + ": not a run folder and holds no run folders (no run.yaml)");
  return runs;
}

fs::path WriteComparison(const std::vector<fs::path>& runs, const fs::path& out) {
  RealFileSystem fs;
  std::vector<RunSummary> summaries;
  for (const fs::path& dir : runs) summaries.push_back(Summarize(fs, dir));
  LEMCA_CHECK(!summaries.empty(), "lemca report: no runs to compare");
  for (const RunSummary& s : summaries) {
    if (s.config.task != summaries.front().config.task) {
      throw Error("lemca report: runs of different tasks cannot be compared: " +
                  summaries.front().dir.string() + " is " + summaries.front().config.task + ", " +
                  s.dir.string() + " is " + s.config.task);
    }
  }
  fs.MakeDirs(out);
  nlohmann::ordered_json data;
  data["task"] = summaries.front().config.task;
  data["runs"] = nlohmann::json::array();
  for (const RunSummary& s : summaries) {
    const double target = s.config.target;
    nlohmann::ordered_json run;
    run["name"] = s.dir.filename().string();
    run["kind"] = s.kind;
    run["label"] = s.label;
    run["seed"] = s.config.seed;
    run["target"] = target;
    run["cost_structure"] = s.config.cost_structure;
    run["training_seeds"] = s.training_seeds;
    // best feasible R after each generation, and after each evaluation.
    std::vector<double> per_gen(s.generations, std::numeric_limits<double>::infinity());
    for (size_t i = 0; i < s.done.size(); ++i) {
      for (int g = s.done[i].generation; g < s.generations; ++g)
        per_gen[g] = std::min(per_gen[g], s.best_r[i]);
    }
    run["inv_R_per_generation"] = Reciprocal(per_gen);
    run["inv_R_per_evaluation"] = Reciprocal(s.best_r);
    // every evaluated design on the performance-resource plane.
    run["designs"] = nlohmann::json::array();
    for (const DesignResult& r : s.results) {
      if (r.status != "ok" || !r.metrics) continue;
      run["designs"].push_back({{"id", r.id},
                                {"generation", r.generation},
                                {"J", ToCandidate(r).J},
                                {"R", r.metrics->R_per_step_mean}});
    }
    run["returned"] = s.returned ? s.returned->id : std::string();
    data["runs"].push_back(run);
  }
  fs.Write(out / "compare.json", data.dump(1) + "\n");
  std::string plot_note;
  for (const char* png : {"plane.png", "ablation.png", "bo.png"}) fs.Remove(out / png);
  const Captured plot = report_util::DrawPlots(report_util::ScriptsDir() / "plot_compare.py",
                                               out / "compare.json", out);
  if (!plot.result.ok())
    plot_note = "plots could not be drawn (" + plot.result.Describe() + "): " + plot.output;

  // runs averaged together should agree on how many seeds each design was trained with,
  // and each search variant should have as many runs as the others.
  std::string warnings;
  std::map<int, std::vector<std::string>> by_seeds;
  std::map<std::string, int> per_label;
  for (const RunSummary& s : summaries) {
    by_seeds[s.training_seeds].push_back(s.dir.filename().string());
    ++per_label[s.label];
  }
  if (by_seeds.size() > 1) {
    std::string which;
    for (const auto& [seeds, names] : by_seeds) {
      which += (which.empty() ? "" : "; ") + std::to_string(seeds) + " training seed(s): ";
      for (size_t i = 0; i < names.size(); ++i) which += (i ? ", " : "") + names[i];
    }
    warnings +=
        "<p class=warn>Warning: these runs train each design with different numbers of "
        "seeds (" +
        Escape(which) + "); their J and R are not measured alike.</p>\n";
  }
  std::set<int> counts;
  for (const auto& [label, n] : per_label) counts.insert(n);
  if (counts.size() > 1) {
    std::string which;
    for (const auto& [label, n] : per_label)
      which += (which.empty() ? "" : ", ") + label + ": " + std::to_string(n);
    warnings +=
        "<p class=warn>Warning: the curves average different numbers of runs (seeds) "
        "per search (" +
        Escape(which) + ").</p>\n";
  }
  std::string h;
  h += "<table><tr><th>run</th><th>search</th><th>seed</th><th>target</th>"
       "<th>cost "
       "structure</th><th>budget</th><th>designer</th><th>generations</th><th>evaluated</th>"
       "<th>returned design</th><th>J</th><th>R/step</th><th>feasible</th>"
       "<th>R / R<sub>monolith</sub></th></tr>\n";
  for (const RunSummary& s : summaries) {
    int evaluated = 0;
    for (const DesignResult& r : s.results) evaluated += r.status == "ok" ? 1 : 0;
    std::string link = s.dir.filename().string();
    try {
      const fs::path report = WriteReport(s.dir) / "index.html";
      link = "<a href=\"" + Escape(fs::relative(report, out).generic_string()) + "\">" +
             Escape(link) + "</a>";
    } catch (const Error& e) {
      link = Escape(link) + " (no report: " + Escape(e.what()) + ")";
    }
    const DesignResult* b = s.returned;
    h += "<tr><td>" + link + "</td><td>" + Escape(s.label) + "</td><td>" +
         std::to_string(s.config.seed) + "</td><td>" + Num(s.config.target) + "</td><td>" +
         Escape(s.config.cost_structure) + "</td><td>" +
         Escape(SynthesizerSetting(s.config, "budget").value_or("-")) + "</td><td>" +
         Escape(s.kind == "bo" ? "BayesOpt" : s.config.designer) + "</td><td>" +
         std::to_string(s.generations) + "</td><td>" + std::to_string(evaluated) + "</td><td>" +
         (b ? Escape(b->id) : "-") + "</td><td>" + (b ? Num(b->metrics->J_mean) : "") +
         "</td><td>" + (b ? Num(b->metrics->R_per_step_mean) : "") + "</td><td>" +
         (b ? (Feasible(ToCandidate(*b), s.config.target) ? "yes" : "no") : "") + "</td><td>" +
         RatioCell(s) + "</td></tr>\n";
  }
  h += "</table>\n";
  const std::string grid = h;
  h.clear();
  if (!plot_note.empty()) h += "<p class=bad>" + Escape(plot_note) + "</p>\n";
  if (fs.IsFile(out / "plane.png")) {
    h += "<h3>Performance-resource plane</h3><p>Every evaluated design of every run; the GA "
         "runs' seed monoliths (generation 0) and their frontier in grey, each run's returned "
         "design as a star.</p><p><img src=\"plane.png\" alt=\"performance-resource "
         "plane\"></p>\n";
  }
  if (fs.IsFile(out / "ablation.png")) {
    h += "<h3>Search variants</h3><p>Reciprocal cost 1/R of the best feasible design so far "
         "against the generation, per variant: each seed faint, the median bold.</p>"
         "<p><img src=\"ablation.png\" alt=\"ablation curves\"></p>\n";
  }
  if (fs.IsFile(out / "bo.png")) {
    h += "<h3>BO-MSC against the GA</h3><p>Reciprocal cost 1/R of the best feasible design "
         "against the number of evaluations, per BO-MSC template; the GA runs' best at the same "
         "number of evaluations as a band (min to max over runs).</p>"
         "<p><img src=\"bo.png\" alt=\"BO-MSC curves\"></p>\n";
  }
  fs.Write(out / "index.html",
           report_util::RenderPage(
               "compare.html", {{"title", "lemca comparison: " + std::to_string(summaries.size()) +
                                              " runs of " + Escape(summaries.front().config.task)},
                                {"warnings", warnings},
                                {"grid", grid},
                                {"best_after", BestAfterTable(summaries)},
                                {"plots", h}}));
  return out;
}

}  // namespace lemca::jobs
