// A Gaussian process on the unit cube (Eigen, in-process, deterministic): Matern 5/2 kernel,
// one length scale and a noise level chosen by maximum marginal likelihood (ML-II) over a
// small grid, outputs standardised. Small n (tens of points): a Cholesky solve per fit.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace lemca::jobs::bo {

struct GpHyper {
  double length = 0.3;  // in unit-cube coordinates
  double noise = 1e-3;  // noise variance relative to the signal variance (1 after scaling)
  double log_marginal = 0.0;
};

class GaussianProcess {
 public:
  // Fits to x (n x d, rows in [0,1]^d) and y (n); chooses hyperparameters by ML-II over the
  // grid unless `fixed` is given (kriging believer refits keep them).
  void Fit(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const GpHyper* fixed = nullptr);

  // posterior mean and variance of the latent function at one point (original y units).
  void Predict(const Eigen::VectorXd& point, double* mean, double* variance) const;

  const GpHyper& hyper() const { return hyper_; }
  int size() const { return static_cast<int>(x_.rows()); }
  const Eigen::MatrixXd& x() const { return x_; }
  const Eigen::VectorXd& y() const { return y_; }

 private:
  double Kernel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;
  double FitWith(const GpHyper& h);  // returns the log marginal likelihood

  Eigen::MatrixXd x_;
  Eigen::VectorXd y_;
  double mean_ = 0.0;
  double scale_ = 1.0;
  GpHyper hyper_;
  Eigen::LLT<Eigen::MatrixXd> chol_;
  Eigen::VectorXd alpha_;
};

// Expected improvement of a minimisation below `best` for a normal prediction.
double ExpectedImprovement(double mean, double variance, double best);
// P(value >= threshold) for a normal prediction.
double ProbabilityAtLeast(double mean, double variance, double threshold);

}  // namespace lemca::jobs::bo
