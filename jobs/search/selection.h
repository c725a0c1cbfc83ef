// Selection for the designer loop (the paper's Algorithm 3): the feasible-first rank
// (max(eps - J, 0), R), tournaments of size T, K inspirations, the explore draw, survival of
// the top N - N_new, and the parent choice of the non-GA search variants.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/core/rng.h"
#include "jobs/run_config.h"

namespace lemca::jobs {

// An evaluated design as selection sees it.
struct Candidate {
  std::string id;
  int generation = 0;
  double J = 0.0;                      // J_mean
  double R = 0.0;                      // R per step
  std::optional<double> success_rate;  // clutter-nav: feasible also needs >= 0.8
};

inline constexpr double kSuccessConstraint = 0.8;  // clutter-nav success rate constraint

// feasible: J >= target (and the success constraint where there is one).
bool Feasible(const Candidate& c, double target);
// True when `a` ranks before `b`: success constraint met first, then smaller max(eps - J, 0),
// then smaller R; ties by larger J, then older generation, then id (a total order).
bool RanksBefore(const Candidate& a, const Candidate& b, double target);
std::vector<Candidate> Ranked(std::vector<Candidate> designs, double target);

// One tournament: T distinct designs drawn uniformly (all when fewer), the best returned
// (index into `population`).
int Tournament(const std::vector<Candidate>& population, int tournament, double target, Rng* rng);

// What one offspring is made from.
struct OffspringPlan {
  std::string id;  // "g001_o0"
  Candidate parent;
  std::vector<Candidate> inspirations;  // K distinct designs other than the parent
  std::string objective;                // "improve" | "explore"
};

// The offspring id of generation g, index k: "g001_o0".
std::string OffspringId(int generation, int k);

// The offspring of generation `g` (>= 1) under the run's variant:
//  ga, ga+log: per offspring, tournaments until K + 1 distinct designs (or as many as can be
//    found in a bounded number of draws): the first is the parent, the rest inspirations;
//  refine-best+log: parent = the archive's best, no inspirations;
//  refine-latest+log, single-chat: parent = `latest` (the newest evaluated design), none.
// The objective is explore with probability rho, else improve. The stream is
// Rng(config.seed, kSelectStream, g), so a generation's plan is reproducible.
std::vector<OffspringPlan> PlanOffspring(const RunConfig& config, int generation,
                                         const std::vector<Candidate>& population,
                                         const std::vector<Candidate>& archive,
                                         const std::optional<Candidate>& latest);

// Survivors after generation g: the top (N - N_new) of the previous population plus the
// offspring, ranked (gen 0: the top N seeds).
std::vector<Candidate> Survive(const RunConfig& config, const std::vector<Candidate>& previous,
                               const std::vector<Candidate>& offspring);

inline constexpr uint64_t kSelectStream = 0x53454c454354ULL;     // "SELECT"
inline constexpr uint64_t kProposeStream = 0x50524f504f5345ULL;  // "PROPOSE"

}  // namespace lemca::jobs
