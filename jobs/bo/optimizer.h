// The constrained Bayesian optimiser of BO-MSC: minimise R (per step) subject to
// J >= J_target over a template's free parameters. Two Gaussian processes (gp.h) on the unit
// cube, one for log R (evaluated designs) and one for J (a design that failed or did not
// validate counts as J = 0); feasible-first like the GA's rank: while nothing evaluated is
// feasible the acquisition is P(J >= target), then constrained EI = EI(log R) x P(J >= target).
// A round's candidates come one at a time by the kriging believer (each chosen point joins
// both GPs at its posterior mean). Round 0 is the centre of the space plus maximin points.
// Deterministic: the candidate pool is drawn from Rng(seed, kBoStream, round).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "jobs/bo/gp.h"
#include "jobs/bo/template.h"

namespace lemca::jobs::bo {

inline constexpr uint64_t kBoStream = 0x424f4d5343ULL;  // "BOMSC"
// A space of integers with at most this many grid points is searched until every point is
// tried (all of them join the candidate pool), then the run stops.
inline constexpr size_t kExhaustiblePoints = 4096;

// One evaluated candidate of an earlier round.
struct Observation {
  std::string id;
  int round = 0;
  ParamValues values;
  bool ok = false;  // evaluated (else invalid or failed: J counts as 0)
  double J = 0.0;
  double R = 0.0;  // per step
};

struct Candidate {
  std::string id;  // "r003_c1"
  ParamValues values;
  double acquisition = 0.0;  // what chose it (constrained EI, P(feasible) or maximin distance)
  double mean_J = 0.0;       // GP predictions when it was chosen (0 in round 0)
  double mean_R = 0.0;
  double p_feasible = 0.0;
};

struct RoundPlan {
  std::string acquisition;  // "centre+maximin" | "P(feasible)" | "cEI"
  GpHyper hyper_R, hyper_J;
  std::vector<Candidate> candidates;
};

// The candidates of `round` given every earlier observation: `count`, or fewer (none) once
// every point of the space is tried (a small space of integers; bo_run.h says when to stop).
RoundPlan ProposeRound(const Template& t, const std::vector<Observation>& observations,
                       double target, int round, int count, uint64_t seed);

// "r003_c1".
std::string CandidateId(int round, int k);

}  // namespace lemca::jobs::bo
