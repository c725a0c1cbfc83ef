// The report model of a run (report_model.h).
#include "jobs/report/report_model.h"

#include <algorithm>
#include <regex>

#include "engine/core/check.h"
#include "engine/io/artifacts.h"
#include "engine/io/table.h"
#include "jobs/bo/bo_run.h"
#include "jobs/generation.h"
#include "jobs/report/report_util.h"
#include "jobs/search/selection.h"

namespace lemca::jobs {
namespace {

bool Measured(const DesignResult& r) { return r.status == "ok" && r.metrics.has_value(); }

// the evaluations of each seed in a train.h5, in file order; a missing or unreadable log
// (a planner's design, an older damaged file) has none.
std::vector<SeedCurve> ReadCurves(const fs::path& train_h5) {
  std::vector<SeedCurve> curves;
  std::error_code ec;
  if (!fs::is_regular_file(train_h5, ec)) return curves;
  try {
    const io::h5::File file = io::h5::File::Open(train_h5, io::kTrainFormat);
    const io::h5::Table t = io::h5::ReadTable(file, "/iterations");
    const std::vector<int64_t>& seed = t.Ints("seed");
    const std::vector<int64_t>& steps = t.Ints("env_steps");
    const std::vector<double>& j = t.Doubles("J_eval");
    const std::vector<double>* cpu = t.Has("cpu_s") ? &t.Doubles("cpu_s") : nullptr;
    for (size_t r = 0; r < t.rows(); ++r) {
      if (std::isnan(j[r])) continue;
      auto it = std::find_if(curves.begin(), curves.end(),
                             [&](const SeedCurve& c) { return c.seed == seed[r]; });
      if (it == curves.end()) it = curves.insert(curves.end(), SeedCurve{.seed = seed[r]});
      it->env_steps.push_back(steps[r]);
      it->J_eval.push_back(j[r]);
      if (cpu) it->cpu_s.push_back((*cpu)[r]);
    }
  } catch (const Error&) {
    curves.clear();
  }
  return curves;
}

// the saved exchange and usage of an LLM proposal, when there is one.
std::optional<ProposalUsage> ReadProposal(const FileSystem& fs, const fs::path& dir) {
  const fs::path usage = dir / "proposal" / "usage.json";
  if (!fs.IsFile(usage)) return std::nullopt;
  ProposalUsage p;
  try {
    p.usage = ReadUsage(usage);
  } catch (const Error&) {
    return std::nullopt;
  }
  for (int n = 1; fs.IsFile(dir / "proposal" / ("call_" + std::to_string(n) + ".prompt.md")); ++n) {
    p.prompts.push_back(dir / "proposal" / ("call_" + std::to_string(n) + ".prompt.md"));
    const fs::path reply = dir / "proposal" / ("call_" + std::to_string(n) + ".reply.md");
    p.replies.push_back(fs.IsFile(reply) ? reply : fs::path());
  }
  return p;
}

}  // namespace

const DesignResult* ArchiveArgmin(const std::vector<DesignResult>& results, double target) {
  const DesignResult* best = nullptr;
  for (const DesignResult& r : results) {
    if (!Measured(r)) continue;
    if (!best || RanksBefore(ToCandidate(r), ToCandidate(*best), target)) best = &r;
  }
  return best;
}

bool FrontierVerdict::beaten() const {
  return cheapest_seed && cheapest_offspring &&
         cheapest_offspring->metrics->R_per_step_mean < cheapest_seed->metrics->R_per_step_mean;
}

double FrontierVerdict::saving() const {
  return beaten() ? 1.0 - cheapest_offspring->metrics->R_per_step_mean /
                              cheapest_seed->metrics->R_per_step_mean
                  : 0.0;
}

const DesignResult* ReportModel::returned() const {
  return best_per_generation.empty() ? nullptr : best_per_generation.back();
}

bool ReportModel::Feasible(const DesignResult& r) const {
  return Measured(r) && jobs::Feasible(ToCandidate(r), config.target);
}

ReportModel LoadReportModel(const FileSystem& fs, const RunTree& tree) {
  ReportModel m;
  m.run = tree.run();
  m.config = LoadFrozenConfig(fs, tree);
  m.last = report_util::LastGeneration(fs, tree);
  if (m.last < 0)
    throw Error(tree.run().string() + ": nothing to report yet (no generation has started)");
  m.results = LoadResults(fs, tree, m.last);
  const double target = m.config.target;

  for (const DesignResult& r : m.results) {
    ReportDesign d;
    d.result = &r;
    d.dir = tree.design(r.generation, r.id);
    d.feasible = m.Feasible(r);
    if (Measured(r)) d.curves = ReadCurves(d.dir / "train.h5");
    d.llm = ReadProposal(fs, d.dir);
    m.designs.push_back(std::move(d));
  }
  // the archive argmin after each generation, and after each evaluation.
  for (int g = 0; g <= m.last; ++g) {
    const DesignResult* best = nullptr;
    for (const DesignResult& r : m.results) {
      if (r.generation > g || !Measured(r)) continue;
      if (!best || RanksBefore(ToCandidate(r), ToCandidate(*best), target)) best = &r;
    }
    m.best_per_generation.push_back(best);
  }
  const DesignResult* so_far = nullptr;
  for (const DesignResult& r : m.results) {
    if (r.status == "pending") continue;
    if (Measured(r) && (!so_far || RanksBefore(ToCandidate(r), ToCandidate(*so_far), target)))
      so_far = &r;
    m.best_so_far.push_back(so_far);
  }

  if (bo::IsBoRun(fs, tree)) {
    // a BO-MSC run has no seeds: its rounds are the optimiser's (jobs/bo/bo_run.h).
    const bo::BoSettings b =
        bo::ParseSettings(fs.Read(bo::SettingsFile(tree)), bo::SettingsFile(tree).string());
    BoVerdict v;
    v.template_name = b.template_name;
    v.per_round = b.per_round;
    for (const DesignResult& r : m.results) {
      if (r.status == "pending") continue;
      ++v.evaluations;
      if (!m.Feasible(r)) continue;
      if (!v.best || RanksBefore(ToCandidate(r), ToCandidate(*v.best), target)) {
        v.best = &r;
        v.found_at = v.evaluations;
      }
    }
    m.bo = v;
  } else {
    for (const DesignResult& r : m.results) {
      if (!m.Feasible(r)) continue;
      const DesignResult*& slot =
          r.generation == 0 ? m.frontier.cheapest_seed : m.frontier.cheapest_offspring;
      if (!slot || RanksBefore(ToCandidate(r), ToCandidate(*slot), target)) slot = &r;
    }
  }
  if (fs.IsFile(tree.run() / "usage.json")) {
    try {
      m.llm_usage = ReadUsage(tree.run() / "usage.json");
    } catch (const Error&) {
      m.llm_usage.reset();
    }
  }
  return m;
}

}  // namespace lemca::jobs
