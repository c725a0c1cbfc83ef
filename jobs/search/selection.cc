#include "jobs/search/selection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "engine/core/check.h"

namespace lemca::jobs {
namespace {

bool MeetsConstraint(const Candidate& c) {
  return !c.success_rate || *c.success_rate >= kSuccessConstraint;
}

double Shortfall(const Candidate& c, double target) { return std::max(target - c.J, 0.0); }

}  // namespace

bool Feasible(const Candidate& c, double target) { return MeetsConstraint(c) && c.J >= target; }

bool RanksBefore(const Candidate& a, const Candidate& b, double target) {
  if (MeetsConstraint(a) != MeetsConstraint(b)) return MeetsConstraint(a);
  const double sa = Shortfall(a, target), sb = Shortfall(b, target);
  if (sa != sb) return sa < sb;
  if (a.R != b.R) return a.R < b.R;
  if (a.J != b.J) return a.J > b.J;
  if (a.generation != b.generation) return a.generation < b.generation;
  return a.id < b.id;
}

std::vector<Candidate> Ranked(std::vector<Candidate> designs, double target) {
  std::sort(designs.begin(), designs.end(),
            [target](const Candidate& a, const Candidate& b) { return RanksBefore(a, b, target); });
  return designs;
}

int Tournament(const std::vector<Candidate>& population, int tournament, double target, Rng* rng) {
  const int n = static_cast<int>(population.size());
  LEMCA_CHECK(n > 0, "tournament on an empty population");
  // a partial fisher-yates shuffle draws min(T, n) distinct entrants.
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  const int entrants = std::min(tournament, n);
  int best = -1;
  for (int i = 0; i < entrants; ++i) {
    const int j = i + static_cast<int>(rng->Below(static_cast<uint64_t>(n - i)));
    std::swap(order[i], order[j]);
    const int e = order[i];
    if (best < 0 || RanksBefore(population[e], population[best], target)) best = e;
  }
  return best;
}

std::string OffspringId(int generation, int k) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "g%03d_o%d", generation, k);
  return buf;
}

std::vector<OffspringPlan> PlanOffspring(const RunConfig& config, int generation,
                                         const std::vector<Candidate>& population,
                                         const std::vector<Candidate>& archive,
                                         const std::optional<Candidate>& latest) {
  LEMCA_CHECK(generation >= 1, "offspring are planned from generation 1 on");
  if (population.empty()) {
    throw Error("generation " + std::to_string(generation) +
                ": the population is empty (no design of the previous generation was evaluated)");
  }
  Rng rng(config.seed, kSelectStream, static_cast<uint64_t>(generation));
  const double target = config.target;
  std::vector<OffspringPlan> plans;
  for (int k = 0; k < config.ga.offspring; ++k) {
    OffspringPlan plan;
    plan.id = OffspringId(generation, k);
    if (config.variant == "ga" || config.variant == "ga+log") {
      // tournaments until K + 1 distinct winners; weak designs may never win, so draws are
      // bounded and fewer inspirations are accepted then.
      const int wanted = std::min<int>(config.ga.inspirations + 1, population.size());
      std::vector<int> chosen;
      std::set<int> seen;
      for (int draw = 0; draw < 64 * wanted && static_cast<int>(chosen.size()) < wanted; ++draw) {
        const int w = Tournament(population, config.ga.tournament, target, &rng);
        if (seen.insert(w).second) chosen.push_back(w);
      }
      plan.parent = population[chosen.front()];
      for (size_t i = 1; i < chosen.size(); ++i) plan.inspirations.push_back(population[chosen[i]]);
    } else if (config.variant == "refine-best+log") {
      const auto& pool = archive.empty() ? population : archive;
      plan.parent = Ranked(pool, target).front();
    } else {
      plan.parent = latest ? *latest : Ranked(population, target).front();
    }
    plan.objective = rng.Uniform() < config.ga.explore ? "explore" : "improve";
    plans.push_back(std::move(plan));
  }
  return plans;
}

std::vector<Candidate> Survive(const RunConfig& config, const std::vector<Candidate>& previous,
                               const std::vector<Candidate>& offspring) {
  const double target = config.target;
  std::vector<Candidate> kept = Ranked(previous, target);
  const size_t keep = static_cast<size_t>(config.ga.population - config.ga.offspring);
  if (kept.size() > keep) kept.resize(keep);
  kept.insert(kept.end(), offspring.begin(), offspring.end());
  kept = Ranked(kept, target);
  if (kept.size() > static_cast<size_t>(config.ga.population)) kept.resize(config.ga.population);
  return kept;
}

}  // namespace lemca::jobs
