#include "jobs/search/design_log.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include "jobs/search/offline_designer.h"
#include "jobs/search/results.h"
#include "jobs/search/selection.h"

namespace lemca::jobs {
namespace {

std::string Num(double v, int digits = 4) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
  return buf;
}

std::string Describe(const DesignResult& r) {
  return r.id + " (gen " + std::to_string(r.generation) + "): J " + Num(r.metrics->J_mean) + " ± " +
         Num(r.metrics->J_std, 3) + ", R " + Num(r.metrics->R_per_step_mean) + "/step";
}

}  // namespace

std::string DeterministicDesignLog(const SummaryContext& c) {
  const double target = c.config->target;
  std::vector<const DesignResult*> evaluated;
  for (const DesignResult& r : c.archive) {
    if (r.status == "ok" && r.metrics) evaluated.push_back(&r);
  }
  auto ranks_before = [&](const DesignResult* a, const DesignResult* b) {
    return RanksBefore(ToCandidate(*a), ToCandidate(*b), target);
  };
  std::sort(evaluated.begin(), evaluated.end(), ranks_before);
  int feasible = 0;
  for (const auto* r : evaluated) feasible += Feasible(ToCandidate(*r), target);

  std::string log = "# Design log after generation " + std::to_string(c.generation) + "\n\n";
  log += "Task " + c.config->task + ", cost structure " + c.config->cost_structure +
         ", target J >= " + Num(target) +
         ". Evaluated so far: " + std::to_string(evaluated.size()) + " designs, " +
         std::to_string(feasible) + " feasible.\n\n";

  // the returned design so far and the cheapest design per performance level.
  log += "## Best so far\n\n";
  if (evaluated.empty()) {
    log += "- no design evaluated yet\n";
  } else if (feasible > 0) {
    log += "- best feasible: " + Describe(*evaluated.front()) + "\n";
  } else {
    log += "- nothing feasible; closest: " + Describe(*evaluated.front()) + "\n";
  }
  std::vector<double> levels = {target, 0.5 * target, 0.75 * target, 1.25 * target, 1.5 * target};
  std::sort(levels.begin(), levels.end());
  log += "\n| J at least | cheapest design | J | R/step |\n|---|---|---|---|\n";
  for (double level : levels) {
    const DesignResult* best = nullptr;
    for (const auto* r : evaluated) {
      if (r->metrics->J_mean >= level &&
          (!best || r->metrics->R_per_step_mean < best->metrics->R_per_step_mean)) {
        best = r;
      }
    }
    log += "| " + Num(level) + (level == target ? " (target)" : "") + " | " +
           (best ? best->id + " | " + Num(best->metrics->J_mean) + " | " +
                       Num(best->metrics->R_per_step_mean)
                 : std::string("none | | ")) +
           " |\n";
  }

  // the pareto front: no other design has J at least as high at no more cost.
  log += "\n## Pareto front (higher J, lower R)\n\n";
  std::vector<const DesignResult*> front;
  for (const auto* r : evaluated) {
    bool dominated = false;
    for (const auto* o : evaluated) {
      if (o == r) continue;
      const bool ge = o->metrics->J_mean >= r->metrics->J_mean &&
                      o->metrics->R_per_step_mean <= r->metrics->R_per_step_mean;
      const bool strict = o->metrics->J_mean > r->metrics->J_mean ||
                          o->metrics->R_per_step_mean < r->metrics->R_per_step_mean;
      if (ge && strict) dominated = true;
    }
    if (!dominated) front.push_back(r);
  }
  std::sort(front.begin(), front.end(), [](const auto* a, const auto* b) {
    return a->metrics->R_per_step_mean < b->metrics->R_per_step_mean;
  });
  if (front.size() > 10) front.resize(10);
  for (const auto* r : front) log += "- " + Describe(*r) + ": " + r->name + "\n";

  // this generation against the parents.
  std::map<std::pair<int, std::string>, const DesignResult*> by_key;
  for (const DesignResult& r : c.archive) by_key[{r.generation, r.id}] = &r;
  log += "\n## Generation " + std::to_string(c.generation) + "\n\n";
  log +=
      "| design | parent | change | status | J | R/step | vs parent "
      "|\n|---|---|---|---|---|---|---|\n";
  for (const DesignResult& r : c.new_designs) {
    std::string ops;
    for (const auto& op : OperatorsOf(r.rationale)) ops += (ops.empty() ? "" : "+") + op;
    std::string verdict;
    auto parent = by_key.find({r.parent_generation, r.parent});
    if (r.status == "ok" && r.metrics && parent != by_key.end() && parent->second->metrics) {
      const auto& pm = *parent->second->metrics;
      verdict =
          (RanksBefore(ToCandidate(r), ToCandidate(*parent->second), target) ? "better" : "worse") +
          std::string(" (dJ ") + Num(r.metrics->J_mean - pm.J_mean, 3) + ", dR " +
          Num(r.metrics->R_per_step_mean - pm.R_per_step_mean, 3) + ")";
    }
    log += "| " + r.id + " | " + (r.parent.empty() ? "seed" : r.parent) + " | " +
           (ops.empty() ? "-" : ops) + " | " + r.status +
           (r.note.empty() ? "" : " (" + r.note + ")") + " | " +
           (r.metrics ? Num(r.metrics->J_mean) : "") + " | " +
           (r.metrics ? Num(r.metrics->R_per_step_mean) : "") + " | " + verdict + " |\n";
  }

  // which mutations helped: offspring that rank before their parent, per operator.
  std::map<std::string, std::pair<int, int>> stats;  // op -> (tried, better)
  for (const DesignResult& r : c.archive) {
    const auto ops = OperatorsOf(r.rationale);
    if (ops.empty()) continue;
    auto parent = by_key.find({r.parent_generation, r.parent});
    const bool better = r.status == "ok" && r.metrics && parent != by_key.end() &&
                        parent->second->metrics &&
                        RanksBefore(ToCandidate(r), ToCandidate(*parent->second), target);
    for (const auto& op : ops) {
      ++stats[op].first;
      stats[op].second += better;
    }
  }
  if (!stats.empty()) {
    log += "\n## Mutations (offspring better than their parent / tried)\n\n";
    for (const auto& [op, st] : stats) {
      log += "- " + op + ": " + std::to_string(st.second) + "/" + std::to_string(st.first) + "\n";
    }
  }
  int invalid = 0, failed = 0;
  for (const DesignResult& r : c.archive) {
    invalid += r.status == "invalid";
    failed += r.status == "failed";
  }
  if (invalid + failed > 0) {
    log += "\nNot evaluated: " + std::to_string(invalid) + " invalid, " + std::to_string(failed) +
           " failed (see each design's validation.txt and .lemca records).\n";
  }
  return log;
}

}  // namespace lemca::jobs
