#include "jobs/bo/gp.h"

#include <cmath>
#include <limits>

#include "engine/core/check.h"

namespace lemca::jobs::bo {
namespace {

constexpr double kPi = 3.14159265358979323846;

double NormalPdf(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * kPi); }
double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

}  // namespace

double GaussianProcess::Kernel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  const double r = (a - b).norm() / hyper_.length;
  const double s = std::sqrt(5.0) * r;
  return (1.0 + s + s * s / 3.0) * std::exp(-s);  // Matern 5/2, unit signal variance
}

double GaussianProcess::FitWith(const GpHyper& h) {
  hyper_ = h;
  const int n = size();
  Eigen::MatrixXd k(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) {
      k(i, j) = k(j, i) = Kernel(x_.row(i).transpose(), x_.row(j).transpose());
    }
  }
  k.diagonal().array() += h.noise + 1e-9;
  chol_.compute(k);
  if (chol_.info() != Eigen::Success) return -std::numeric_limits<double>::infinity();
  const Eigen::VectorXd z = (y_.array() - mean_) / scale_;
  alpha_ = chol_.solve(z);
  const Eigen::MatrixXd l = chol_.matrixL();
  const double log_det = 2.0 * l.diagonal().array().log().sum();
  hyper_.log_marginal = -0.5 * z.dot(alpha_) - 0.5 * log_det - 0.5 * n * std::log(2.0 * kPi);
  return hyper_.log_marginal;
}

void GaussianProcess::Fit(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                          const GpHyper* fixed) {
  LEMCA_CHECK(x.rows() == y.size() && x.rows() > 0, "gp: need matching, non-empty x and y");
  x_ = x;
  y_ = y;
  if (!fixed) {
    mean_ = y.mean();
    const double var = (y.array() - mean_).square().mean();
    scale_ = var > 1e-12 ? std::sqrt(var) : 1.0;
  }
  if (fixed) {
    FitWith(*fixed);
    return;
  }
  // ML-II over a grid (deterministic; the first best wins ties).
  GpHyper best;
  double best_lml = -std::numeric_limits<double>::infinity();
  for (double length : {0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.2, 2.0}) {
    for (double noise : {1e-4, 1e-3, 1e-2, 0.05, 0.1, 0.3}) {
      const double lml = FitWith({length, noise, 0.0});
      if (lml > best_lml) {
        best_lml = lml;
        best = hyper_;
      }
    }
  }
  LEMCA_CHECK(std::isfinite(best_lml), "gp: no hyperparameters give a positive-definite kernel");
  FitWith(best);
}

void GaussianProcess::Predict(const Eigen::VectorXd& point, double* mean, double* variance) const {
  const int n = size();
  Eigen::VectorXd k(n);
  for (int i = 0; i < n; ++i) k(i) = Kernel(point, x_.row(i).transpose());
  const double m = k.dot(alpha_);
  const Eigen::VectorXd v = chol_.matrixL().solve(k);
  const double var = std::max(1.0 - v.squaredNorm(), 1e-12);
  *mean = mean_ + scale_ * m;
  *variance = var * scale_ * scale_;
}

double ExpectedImprovement(double mean, double variance, double best) {
  const double sd = std::sqrt(std::max(variance, 1e-18));
  const double z = (best - mean) / sd;
  return (best - mean) * NormalCdf(z) + sd * NormalPdf(z);
}

double ProbabilityAtLeast(double mean, double variance, double threshold) {
  const double sd = std::sqrt(std::max(variance, 1e-18));
  return NormalCdf((mean - threshold) / sd);
}

}  // namespace lemca::jobs::bo
