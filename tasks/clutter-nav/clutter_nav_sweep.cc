#include "tasks/clutter-nav/clutter_nav_sweep.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/core/text.h"
#include "engine/core/yaml_io.h"
#include "engine/design/validate.h"
#include "engine/io/artifacts.h"
#include "engine/planners/mppi_controller.h"
#include "engine/planners/mppi_synthesizer.h"
#include "tasks/clutter-nav/clutter_nav_artifacts.h"
#include "tasks/task_registry.h"

namespace lemca::nav {
namespace {

const std::vector<std::string> kColumns = {"R0",      "max_range", "fov",   "n_samples",
                                           "n_iters", "horizon",   "period"};

using text::Trim;

// the one-mode design of a configuration.
Design MonolithDesign(const Configuration& c, const std::string& name) {
  Design d;
  d.task = "clutter-nav";
  d.name = name;
  d.path = name;
  Mode mode;
  mode.name = "monolith";
  SensorSpec radar;
  radar.type = "Radar";
  radar.numbers = {{"R0", c.r0}, {"max_range", c.max_range}, {"fov", c.fov}};
  mode.sensors = {radar};
  PlannerSpec planner;
  planner.numbers = {{"n_samples", double(c.n_samples)},
                     {"n_iters", double(c.n_iters)},
                     {"horizon", c.horizon},
                     {"period", double(c.period)}};
  mode.planner = planner;
  d.modes = {mode};
  InitialRule always;
  always.mode = "monolith";
  d.initial = {always};
  return d;
}

std::string Cell(double v) { return FormatNumber(v); }

std::string RowText(const SweepRow& r) {
  const Configuration& c = r.config;
  return fmt::format(
      "index: {}\nR0: {}\nmax_range: {}\nfov: {}\nn_samples: {}\nn_iters: {}\nhorizon: {}\n"
      "period: {}\ncost: {}\nsuccess_rate: {}\ncpt90: {}\ninv_cpt90: {}\nepisodes: {}\n"
      "wall_s: {}\n",
      r.index, Cell(c.r0), Cell(c.max_range), Cell(c.fov), c.n_samples, c.n_iters, Cell(c.horizon),
      c.period, Cell(r.cost), Cell(r.success_rate), Cell(r.cpt90), Cell(r.inv_cpt90), r.episodes,
      Cell(r.wall_s));
}

bool SameConfig(const Configuration& a, const Configuration& b) {
  return a.r0 == b.r0 && a.max_range == b.max_range && a.fov == b.fov &&
         a.n_samples == b.n_samples && a.n_iters == b.n_iters && a.horizon == b.horizon &&
         a.period == b.period;
}

// a finished row of an earlier run, when its file names the same configuration and count.
bool ReadDone(const std::filesystem::path& path, const Configuration& c, int episodes,
              SweepRow* row) {
  if (!std::filesystem::exists(path)) return false;
  const YAML::Node n = LoadYamlFile(path);
  const std::string f = path.string();
  SweepRow r;
  r.index = static_cast<int>(ReadInt(n["index"], f, "index"));
  r.config = {ReadDouble(n["R0"], f, "R0"),
              ReadDouble(n["max_range"], f, "max_range"),
              ReadDouble(n["fov"], f, "fov"),
              static_cast<int>(ReadInt(n["n_samples"], f, "n_samples")),
              static_cast<int>(ReadInt(n["n_iters"], f, "n_iters")),
              ReadDouble(n["horizon"], f, "horizon"),
              static_cast<int>(ReadInt(n["period"], f, "period"))};
  r.cost = ReadDouble(n["cost"], f, "cost");
  r.success_rate = ReadDouble(n["success_rate"], f, "success_rate");
  r.cpt90 = ReadDouble(n["cpt90"], f, "cpt90");
  r.inv_cpt90 = ReadDouble(n["inv_cpt90"], f, "inv_cpt90");
  r.episodes = static_cast<int>(ReadInt(n["episodes"], f, "episodes"));
  r.wall_s = ReadDouble(n["wall_s"], f, "wall_s");
  if (!SameConfig(r.config, c) || r.episodes != episodes) return false;
  *row = r;
  return true;
}

}  // namespace

std::vector<Configuration> ReadSweepFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw Error(path.string() + ": cannot read the sweep file");
  const TaskInfo& info = GetTaskInfo("clutter-nav");
  std::vector<Configuration> configs;
  std::string line;
  int number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = fmt::format("{}:{}: ", path.string(), number);
    line = Trim(line);
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(Trim(cell));
    if (!header) {
      if (cells != kColumns) {
        throw Error(where + "the header must be " + fmt::format("{}", fmt::join(kColumns, ",")));
      }
      header = true;
      continue;
    }
    if (cells.size() != kColumns.size()) {
      throw Error(where + fmt::format("{} values, expected {} ({})", cells.size(), kColumns.size(),
                                      fmt::join(kColumns, ",")));
    }
    std::vector<double> v;
    for (size_t k = 0; k < cells.size(); ++k) {
      double x = 0;
      if (ScanNumber(cells[k], &x) != NumberText::kNumber) {
        throw Error(where + kColumns[k] + ": '" + cells[k] + "' is not a number");
      }
      v.push_back(x);
    }
    const Configuration c{v[0], v[1], v[2], int(v[3]), int(v[4]), v[5], int(v[6])};
    // the design validator checks every domain and names the parameter.
    Design d = MonolithDesign(c, "row");
    d.modes[0].planner->numbers = {
        {"n_samples", v[3]}, {"n_iters", v[4]}, {"horizon", v[5]}, {"period", v[6]}};
    const std::vector<Diagnostic> problems = ValidateDesign(d, info);
    if (!problems.empty()) throw Error(where + problems.front().message);
    configs.push_back(c);
  }
  if (!header) throw Error(path.string() + ": empty sweep file (no header)");
  return configs;
}

std::string SweepFileText(const std::vector<Configuration>& configs) {
  std::string text = fmt::format("{}\n", fmt::join(kColumns, ","));
  for (const Configuration& c : configs) {
    text += fmt::format("{},{},{:.17g},{},{},{},{}\n", Cell(c.r0), Cell(c.max_range), c.fov,
                        c.n_samples, c.n_iters, Cell(c.horizon), c.period);
  }
  return text;
}

std::vector<int> ParetoFrontier(const std::vector<SweepRow>& rows) {
  std::vector<int> order;
  for (int i = 0; i < static_cast<int>(rows.size()); ++i) {
    if (rows[i].success_rate >= kSuccessBar) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (rows[a].cost != rows[b].cost) return rows[a].cost < rows[b].cost;
    return rows[a].inv_cpt90 > rows[b].inv_cpt90;
  });
  std::vector<int> frontier;
  double best = -1;
  for (int i : order) {
    if (rows[i].inv_cpt90 > best) {
      frontier.push_back(i);
      best = rows[i].inv_cpt90;
    }
  }
  return frontier;
}

std::filesystem::path SweepRowFile(const std::filesystem::path& out_dir, int index) {
  return out_dir / "rows" / fmt::format("row_{}.yaml", index);
}

std::string ConfigurationText(const Configuration& c) {
  return fmt::format("R0={} max_range={} fov={:.17g} n_samples={} n_iters={} horizon={} period={}",
                     Cell(c.r0), Cell(c.max_range), c.fov, c.n_samples, c.n_iters, Cell(c.horizon),
                     c.period);
}

std::vector<int> PendingRows(const std::vector<Configuration>& configs,
                             const std::filesystem::path& out_dir, const SweepOptions& options) {
  std::vector<int> pending;
  for (int i = 0; i < static_cast<int>(configs.size()); ++i) {
    SweepRow row;
    if (!ReadDone(SweepRowFile(out_dir, i), configs[i], options.episodes, &row)) {
      pending.push_back(i);
    }
  }
  return pending;
}

bool RunSweepRow(const std::vector<Configuration>& configs, int index,
                 const std::filesystem::path& out_dir, const SweepOptions& options) {
  if (options.episodes < 1) throw Error("sweep: episodes must be >= 1");
  if (index < 0 || index >= static_cast<int>(configs.size())) {
    throw Error(fmt::format("sweep: row {} does not exist (the file has rows 0..{})", index,
                            static_cast<int>(configs.size()) - 1));
  }
  const std::filesystem::path row_file = SweepRowFile(out_dir, index);
  SweepRow row;
  if (ReadDone(row_file, configs[index], options.episodes, &row)) return false;
  const TaskInfo& info = GetTaskInfo("clutter-nav");
  const ClutterNavEnv task;
  Design design = MonolithDesign(configs[index], fmt::format("grid_{}", index));
  ApplyDefaults(&design, info);
  planners::MppiController controller(task, design, planners::DesignSettings(info, design),
                                      options.seed);
  NavEvalOptions eval_options;
  eval_options.episodes = options.episodes;
  eval_options.seed = options.seed;
  eval_options.track = 0;
  const NavEvaluation eval = EvaluateNav(task, info, design, &controller, eval_options);
  row.index = index;
  row.config = configs[index];
  row.cost = ConfigurationCost(configs[index]);
  row.success_rate = eval.metrics.success_rate;
  row.cpt90 = eval.metrics.cpt90;
  row.inv_cpt90 = eval.metrics.inv_cpt90;
  row.episodes = eval.metrics.episodes;
  row.wall_s = eval.wall_s;
  WriteFileAtomic(row_file, RowText(row));
  if (options.on_row) options.on_row(index, row.wall_s);
  return true;
}

std::vector<SweepRow> RunSweep(const std::filesystem::path& sweep_file,
                               const std::filesystem::path& out_dir, const SweepOptions& options) {
  if (options.episodes < 1) throw Error("sweep: episodes must be >= 1");
  const std::vector<Configuration> configs = ReadSweepFile(sweep_file);
  for (int i : PendingRows(configs, out_dir, options)) RunSweepRow(configs, i, out_dir, options);
  return WriteSweepTable(configs, out_dir, options);
}

std::vector<SweepRow> WriteSweepTable(const std::vector<Configuration>& configs,
                                      const std::filesystem::path& out_dir,
                                      const SweepOptions& options) {
  std::vector<SweepRow> rows;
  std::vector<int> missing;
  for (int i = 0; i < static_cast<int>(configs.size()); ++i) {
    SweepRow row;
    if (ReadDone(SweepRowFile(out_dir, i), configs[i], options.episodes, &row)) {
      rows.push_back(row);
    } else {
      missing.push_back(i);
    }
  }
  if (!missing.empty()) {
    throw Error(fmt::format("{}: {} of {} rows are not evaluated (first: row {}, {})",
                            out_dir.string(), missing.size(), configs.size(), missing.front(),
                            SweepRowFile(out_dir, missing.front()).string()));
  }

  // the archive-shaped table, feasible at the first target.
  const double target = options.targets.empty() ? 0.0 : options.targets.front();
  std::vector<io::ArchiveRow> archive;
  for (const SweepRow& r : rows) {
    io::ArchiveRow a;
    a.generation = 0;
    a.design_id = fmt::format("grid_{}", r.index);
    a.J_mean = r.success_rate;
    a.J_std = std::sqrt(r.success_rate * (1 - r.success_rate));
    a.R_per_step = r.cost;
    a.R_per_episode = std::nan("");
    a.feasible = r.success_rate >= kSuccessBar && r.inv_cpt90 >= target;
    a.valid = true;
    a.status = "ok";
    a.wall_s = r.wall_s;
    a.extra = {{"success_rate", r.success_rate},
               {"inv_cpt90", r.inv_cpt90},
               {"cpt90", r.cpt90},
               {"episodes", double(r.episodes)},
               {"R0", r.config.r0},
               {"max_range", r.config.max_range},
               {"fov", r.config.fov},
               {"n_samples", double(r.config.n_samples)},
               {"n_iters", double(r.config.n_iters)},
               {"horizon", r.config.horizon},
               {"period", double(r.config.period)}};
    archive.push_back(a);
  }
  io::WriteArchive(out_dir / "sweep.h5", archive);

  // frontier.yaml: the frontier rows, then the cheapest row reaching each target.
  std::string text = "# Pareto frontier over (cost low, 1/cpt90 high) among success >= 0.8\n";
  text += fmt::format("episodes: {}\nseed: {}\nfrontier:\n", options.episodes, options.seed);
  for (int i : ParetoFrontier(rows)) {
    const SweepRow& r = rows[i];
    text += fmt::format("  - {{index: {}, cost: {}, success_rate: {}, inv_cpt90: {}}}\n", r.index,
                        Cell(r.cost), Cell(r.success_rate), Cell(r.inv_cpt90));
  }
  text += "cheapest_feasible:\n";
  for (double t : options.targets) {
    const SweepRow* best = nullptr;
    for (const SweepRow& r : rows) {
      if (r.success_rate >= kSuccessBar && r.inv_cpt90 >= t && (!best || r.cost < best->cost))
        best = &r;
    }
    text += best ? fmt::format("  - {{target: {}, index: {}, cost: {}}}\n", Cell(t), best->index,
                               Cell(best->cost))
                 : fmt::format("  - {{target: {}, index: null}}\n", Cell(t));
  }
  WriteFileAtomic(out_dir / "frontier.yaml", text);
  return rows;
}

}  // namespace lemca::nav
