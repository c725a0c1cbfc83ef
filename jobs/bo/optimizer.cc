#include "jobs/bo/optimizer.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "engine/core/check.h"
#include "engine/core/rng.h"

namespace lemca::jobs::bo {
namespace {

constexpr int kPool = 2048;          // uniform points per round
constexpr int kLocal = 256;          // perturbations around each of the best observations
constexpr int kLocalAround = 3;      // how many best observations are perturbed
constexpr double kLocalStep = 0.08;  // unit-cube standard deviation of a perturbation

Eigen::VectorXd AsVector(const std::vector<double>& u) {
  return Eigen::Map<const Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(u.size()));
}

// the candidate pool: uniform points, then perturbations of the best observations, each
// snapped to the values a design would get (so the GP scores what would be trained).
std::vector<ParamValues> Pool(const Template& t, const std::vector<Observation>& best, Rng* rng) {
  std::vector<ParamValues> pool;
  const int d = t.dims();
  for (int i = 0; i < kPool; ++i) {
    std::vector<double> u(d);
    for (double& x : u) x = rng->Uniform();
    pool.push_back(t.FromUnit(u));
  }
  for (const Observation& o : best) {
    const std::vector<double> centre = t.ToUnit(o.values);
    for (int i = 0; i < kLocal; ++i) {
      std::vector<double> u = centre;
      for (double& x : u) x += kLocalStep * rng->Normal();
      pool.push_back(t.FromUnit(u));
    }
  }
  // a small space of integers whole, after the drawn points (which win ties): no untried
  // point is out of reach, so the space is used up before a round comes short.
  for (ParamValues& v : t.Points(kExhaustiblePoints)) pool.push_back(std::move(v));
  return pool;
}

}  // namespace

std::string CandidateId(int round, int k) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "r%03d_c%d", round, k);
  return buf;
}

RoundPlan ProposeRound(const Template& t, const std::vector<Observation>& observations,
                       double target, int round, int count, uint64_t seed) {
  LEMCA_CHECK(count >= 1, "bo: a round needs at least one candidate");
  RoundPlan plan;
  Rng rng(seed, kBoStream, static_cast<uint64_t>(round));
  std::set<std::string> taken;  // parameter sets already evaluated or chosen
  for (const Observation& o : observations) taken.insert(DescribeValues(t, o.values));
  const auto usable = [&](const ParamValues& v) {
    return t.Check(v).empty() && !taken.count(DescribeValues(t, v));
  };

  // round 0 (or nothing observed): the centre, then points as far as possible from the chosen.
  if (observations.empty()) {
    plan.acquisition = "centre+maximin";
    const std::vector<ParamValues> pool = Pool(t, {}, &rng);
    std::vector<std::vector<double>> chosen;
    for (int k = 0; k < count; ++k) {
      Candidate c;
      c.id = CandidateId(round, k);
      if (k == 0 && usable(t.Centre())) {
        c.values = t.Centre();
      } else {
        double best = -1.0;
        for (const ParamValues& v : pool) {
          if (!usable(v)) continue;
          double nearest = std::numeric_limits<double>::infinity();
          for (const auto& u : chosen)
            nearest = std::min(nearest, (AsVector(t.ToUnit(v)) - AsVector(u)).norm());
          if (nearest > best) {
            best = nearest;
            c.values = v;
          }
        }
        if (best < 0.0) break;  // every point is tried: the round comes short
        c.acquisition = best;
      }
      chosen.push_back(t.ToUnit(c.values));
      taken.insert(DescribeValues(t, c.values));
      plan.candidates.push_back(c);
    }
    return plan;
  }

  // the data: J of every observation (failures at 0), log R of the evaluated ones.
  const int d = t.dims();
  std::vector<const Observation*> ok;
  for (const Observation& o : observations) {
    if (o.ok && o.R > 0.0) ok.push_back(&o);
  }
  Eigen::MatrixXd xj(observations.size(), d);
  Eigen::VectorXd yj(observations.size());
  for (size_t i = 0; i < observations.size(); ++i) {
    xj.row(i) = AsVector(t.ToUnit(observations[i].values)).transpose();
    yj(i) = observations[i].ok ? observations[i].J : 0.0;
  }
  Eigen::MatrixXd xr(ok.size(), d);
  Eigen::VectorXd yr(ok.size());
  double best_log_r = std::numeric_limits<double>::infinity();
  std::vector<Observation> best_points;  // the best feasible, else the highest J
  for (size_t i = 0; i < ok.size(); ++i) {
    xr.row(i) = AsVector(t.ToUnit(ok[i]->values)).transpose();
    yr(i) = std::log(ok[i]->R);
    if (ok[i]->J >= target) best_log_r = std::min(best_log_r, yr(i));
  }
  {
    std::vector<const Observation*> ranked;
    for (const Observation& o : observations) ranked.push_back(&o);
    std::stable_sort(ranked.begin(), ranked.end(), [&](const Observation* a, const Observation* b) {
      const bool fa = a->ok && a->J >= target, fb = b->ok && b->J >= target;
      if (fa != fb) return fa;
      if (fa) return a->R < b->R;
      return (a->ok ? a->J : 0.0) > (b->ok ? b->J : 0.0);
    });
    for (size_t i = 0; i < ranked.size() && i < static_cast<size_t>(kLocalAround); ++i) {
      best_points.push_back(*ranked[i]);
    }
  }
  const bool feasible_seen = std::isfinite(best_log_r);
  plan.acquisition = feasible_seen ? "cEI" : "P(feasible)";

  GaussianProcess gp_j, gp_r;
  gp_j.Fit(xj, yj);
  plan.hyper_J = gp_j.hyper();
  const bool have_r = !ok.empty();
  if (have_r) {
    gp_r.Fit(xr, yr);
    plan.hyper_R = gp_r.hyper();
  }
  const std::vector<ParamValues> pool = Pool(t, best_points, &rng);

  for (int k = 0; k < count; ++k) {
    Candidate c;
    c.id = CandidateId(round, k);
    double best_acq = -1.0;
    for (const ParamValues& v : pool) {
      if (!usable(v)) continue;
      const Eigen::VectorXd u = AsVector(t.ToUnit(v));
      double mj, vj, mr = 0.0, vr = 0.0;
      gp_j.Predict(u, &mj, &vj);
      const double pof = ProbabilityAtLeast(mj, vj, target);
      if (have_r) gp_r.Predict(u, &mr, &vr);
      double acq = feasible_seen ? ExpectedImprovement(mr, vr, best_log_r) * pof : pof;
      if (!std::isfinite(acq)) acq = 0.0;  // an untried point stays eligible
      if (acq > best_acq) {
        best_acq = acq;
        c.values = v;
        c.acquisition = acq;
        c.mean_J = mj;
        c.mean_R = have_r ? std::exp(mr) : 0.0;
        c.p_feasible = pof;
      }
    }
    if (best_acq < 0.0) break;  // every point is tried: the round comes short
    taken.insert(DescribeValues(t, c.values));
    plan.candidates.push_back(c);
    // kriging believer: the chosen point joins both GPs at its posterior mean.
    const Eigen::VectorXd u = AsVector(t.ToUnit(c.values));
    xj.conservativeResize(xj.rows() + 1, Eigen::NoChange);
    xj.row(xj.rows() - 1) = u.transpose();
    yj.conservativeResize(yj.size() + 1);
    yj(yj.size() - 1) = c.mean_J;
    gp_j.Fit(xj, yj, &plan.hyper_J);
    if (have_r) {
      xr.conservativeResize(xr.rows() + 1, Eigen::NoChange);
      xr.row(xr.rows() - 1) = u.transpose();
      yr.conservativeResize(yr.size() + 1);
      yr(yr.size() - 1) = std::log(c.mean_R);
      gp_r.Fit(xr, yr, &plan.hyper_R);
    }
  }
  return plan;
}

}  // namespace lemca::jobs::bo
