#include "tasks/point-to-disk/point_to_disk_sensors.h"

#include <cmath>
#include <numbers>
#include <string>

#include "engine/core/check.h"
#include "tasks/point-to-disk/point_to_disk_env.h"

namespace lemca::p2d {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kZero = 0.0;

// a scalar parameter, finite and within [lo, hi]; an optional one takes its SPEC §3 default
// (offset 0, sigma_* 0) when omitted, a required one (sectors) must be present.
double Number(const SensorSpec& spec, const std::string& key, double lo, double hi,
              const double* fallback = nullptr) {
  const auto it = spec.numbers.find(key);
  if (it == spec.numbers.end()) {
    if (fallback != nullptr) return *fallback;
    throw Error(spec.type + ": missing required parameter '" + key + "'");
  }
  const double v = it->second;
  if (!std::isfinite(v) || v < lo || v > hi) {
    throw Error(spec.type + ": " + key + " = " + std::to_string(v) + " is outside [" +
                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

}  // namespace

int SectorIndex(double theta_m, double offset, int sectors) {
  double w = std::fmod(theta_m - offset, kTwoPi);
  if (w < 0.0) w += kTwoPi;
  if (w >= kTwoPi) w = 0.0;  // -tiny + 2π rounds to 2π
  const int k = static_cast<int>(std::floor(w / (kTwoPi / sectors)));
  return k < sectors ? k : sectors - 1;
}

double SectorCentroid(int k, double offset, int sectors) {
  return offset + (k + 0.5) * (kTwoPi / sectors);
}

int BandIndex(double r_m, const std::vector<double>& bands) {
  int b = 0;
  while (b < static_cast<int>(bands.size()) && r_m >= bands[b]) ++b;
  return b;
}

void GpsReader::Read(const EnvInstance& env, Rng* rng, float* out) const {
  const auto& p = static_cast<const PointInstance&>(env);
  double x = p.x, y = p.y;
  if (sigma_xy_ > 0.0) {
    x += sigma_xy_ * rng->Normal();
    y += sigma_xy_ * rng->Normal();
  }
  out[0] = static_cast<float>(x);
  out[1] = static_cast<float>(y);
}

SectorRadarReader::SectorRadarReader(int sectors, double offset, std::vector<double> bands,
                                     double sigma_theta, double sigma_r)
    : sectors_(sectors),
      offset_(offset),
      bands_(std::move(bands)),
      num_bands_(bands_.empty() ? 0 : static_cast<int>(bands_.size()) + 1),
      sigma_theta_(sigma_theta),
      sigma_r_(sigma_r) {
  for (int k = 0; k < sectors_; ++k) {
    const double centroid = SectorCentroid(k, offset_, sectors_);
    centroids_.push_back(static_cast<float>(std::cos(centroid)));
    centroids_.push_back(static_cast<float>(std::sin(centroid)));
  }
}

void SectorRadarReader::Read(const EnvInstance& env, Rng* rng, float* out) const {
  const auto& p = static_cast<const PointInstance&>(env);
  double r = std::sqrt(p.x * p.x + p.y * p.y);
  double theta = std::atan2(p.y, p.x);
  if (sigma_r_ > 0.0) r += sigma_r_ * rng->Normal();
  if (sigma_theta_ > 0.0) theta += sigma_theta_ * rng->Normal();

  // one-hot radial band, then the unit vector of the sector centroid.
  if (num_bands_ > 0) {
    for (int b = 0; b < num_bands_; ++b) out[b] = 0.0f;
    out[BandIndex(r, bands_)] = 1.0f;
  }
  const int k = SectorIndex(theta, offset_, sectors_);
  out[num_bands_] = centroids_[2 * k];
  out[num_bands_ + 1] = centroids_[2 * k + 1];
}

std::unique_ptr<SensorReader> MakePointToDiskSensor(const SensorSpec& spec) {
  if (spec.type == "GPS") {
    return std::make_unique<GpsReader>(Number(spec, "sigma_xy", 0.0, 1e6, &kZero));
  }
  if (spec.type == "SectorRadar") {
    const double sectors = Number(spec, "sectors", 1, 360);
    if (sectors != std::floor(sectors)) {
      throw Error("SectorRadar: sectors must be an integer, got " + std::to_string(sectors));
    }
    std::vector<double> bands;
    if (const auto it = spec.lists.find("bands"); it != spec.lists.end()) bands = it->second;
    for (size_t j = 0; j < bands.size(); ++j) {
      const bool increasing = j == 0 || bands[j] > bands[j - 1];
      if (!std::isfinite(bands[j]) || bands[j] <= 0.0 || bands[j] > 1.0 || !increasing) {
        throw Error("SectorRadar: bands must be increasing thresholds in (0, 1], got bands[" +
                    std::to_string(j) + "] = " + std::to_string(bands[j]));
      }
    }
    return std::make_unique<SectorRadarReader>(
        static_cast<int>(sectors), Number(spec, "offset", -1e6, 1e6, &kZero), std::move(bands),
        Number(spec, "sigma_theta", 0.0, 1e6, &kZero), Number(spec, "sigma_r", 0.0, 1e6, &kZero));
  }
  throw Error("point-to-disk has no sensor type '" + spec.type + "' (known: GPS, SectorRadar)");
}

}  // namespace lemca::p2d
