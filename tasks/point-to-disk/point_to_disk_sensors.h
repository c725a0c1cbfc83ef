// point-to-disk sensor library (paper appendix "Sensors"):
//   GPS{sigma_xy}                 -> (x + n_x, y + n_y), n ~ N(0, sigma_xy^2)          2 values
//   SectorRadar{sectors s, offset φ, bands d_1 < ... < d_n, sigma_theta, sigma_r}
//     measured polar state r_m = r + N(0, sigma_r^2), θ_m = θ + N(0, sigma_theta^2);
//     sector k = floor(wrap(θ_m - φ, [0, 2π)) / (2π/s)), centroid angle φ + (k + 0.5) 2π/s;
//     band b = #{j : r_m >= d_j} in 0..n;
//     reading = [one-hot of b over n+1 bands (absent when n = 0), cos, sin of the centroid]
// Noise is drawn only for a nonzero sigma, in the order r then θ (GPS: x then y).
#pragma once

#include <memory>
#include <vector>

#include "engine/sim/task_env.h"

namespace lemca::p2d {

// the sector of a measured angle (radians, any value), in [0, sectors).
int SectorIndex(double theta_m, double offset, int sectors);

// the centroid angle of sector k (radians, not wrapped).
double SectorCentroid(int k, double offset, int sectors);

// the radial band of a measured radius among bands.size() + 1 bands.
int BandIndex(double r_m, const std::vector<double>& bands);

class GpsReader : public SensorReader {
 public:
  explicit GpsReader(double sigma_xy) : sigma_xy_(sigma_xy) {}
  int width() const override { return 2; }
  void Read(const EnvInstance& env, Rng* rng, float* out) const override;

 private:
  double sigma_xy_;
};

class SectorRadarReader : public SensorReader {
 public:
  SectorRadarReader(int sectors, double offset, std::vector<double> bands, double sigma_theta,
                    double sigma_r);
  int width() const override { return num_bands_ + 2; }
  void Read(const EnvInstance& env, Rng* rng, float* out) const override;

 private:
  int sectors_;
  double offset_;
  std::vector<double> bands_;
  int num_bands_;  // bands_.size() + 1, or 0 when there are no thresholds
  double sigma_theta_, sigma_r_;
  std::vector<float> centroids_;  // (sectors, 2) cos, sin of each sector's centroid angle
};

// Builds a reader from a design's sensor entry; throws lemca::Error naming a missing or
// out-of-domain parameter or an unknown type.
std::unique_ptr<SensorReader> MakePointToDiskSensor(const SensorSpec& spec);

}  // namespace lemca::p2d
