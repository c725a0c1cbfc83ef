#include "tasks/clutter-nav/clutter_nav_radar.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "engine/core/check.h"

namespace lemca::nav {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr int kMaxBins = 360;

bool FullCircle(const RadarConfig& radar) { return radar.bins() == kMaxBins; }

// the bin of a bearing (rad, wrapped) or -1 outside the fov.
int BinOf(const RadarConfig& radar, double bearing) {
  const int bins = radar.bins();
  if (FullCircle(radar)) {
    const int b = static_cast<int>(std::floor((bearing + std::numbers::pi) / kDegree));
    return std::clamp(b, 0, bins - 1);
  }
  if (std::abs(bearing) > 0.5 * radar.fov) return -1;
  const int b = static_cast<int>(std::floor((bearing + 0.5 * radar.fov) / kDegree));
  return std::clamp(b, 0, bins - 1);
}

// first bin's lower bearing edge.
double BinStart(const RadarConfig& radar) {
  return FullCircle(radar) ? -std::numbers::pi : -0.5 * radar.fov;
}

// keeps the nearer of the bin's detection and (r, az, size, v_r).
void Place(float* out, int bin, double r, double az, double size, double v_r) {
  float* slot = out + kValuesPerBin * bin;
  if (slot[0] > 0.0f && slot[0] <= r) return;
  slot[0] = static_cast<float>(r);
  slot[1] = static_cast<float>(az);
  slot[2] = static_cast<float>(size);
  slot[3] = static_cast<float>(v_r);
}

// one draw of Poisson(mean) by inversion.
int Poisson(double mean, Rng* rng) {
  const double u = rng->Uniform();
  double p = std::exp(-mean), cdf = p;
  int k = 0;
  while (u > cdf && k < 1000) {
    ++k;
    p *= mean / k;
    cdf += p;
  }
  return k;
}

}  // namespace

int RadarConfig::bins() const {
  const double degrees = fov / kDegree;
  return std::clamp(static_cast<int>(std::ceil(degrees - 1e-9)), 1, kMaxBins);
}

double DetectProbability(double r0, double r) {
  if (r <= 0.0) return 1.0;
  const double p = std::pow(r0 / r, 4);
  return std::pow(kPFalsePositive, 1.0 / (1.0 + p));
}

void Scan(const NavInstance& env, const RadarConfig& radar, Rng* rng, float* out) {
  const int bins = radar.bins();
  std::fill(out, out + kValuesPerBin * bins, 0.0f);
  const int n = static_cast<int>(env.obstacles.size());

  // z-buffer: the nearest surface spanning each bin and whose it is.
  std::array<double, kMaxBins> nearest;
  std::array<int, kMaxBins> owner;
  nearest.fill(std::numeric_limits<double>::infinity());
  owner.fill(-1);
  const double start = BinStart(radar);
  const auto ego = [&](const Obstacle& o, double* d, double* az) {
    *d = std::hypot(o.x - env.x, o.y - env.y);
    *az = WrapAngle(std::atan2(o.y - env.y, o.x - env.x) - env.theta);
  };
  for (int j = 0; j < n; ++j) {
    const Obstacle& o = env.obstacles[j];
    double d, az;
    ego(o, &d, &az);
    const double surface = std::max(d - o.radius, 0.0);
    if (surface > radar.max_range) continue;
    const double half = d > o.radius ? std::asin(o.radius / d) : std::numbers::pi;
    int lo = static_cast<int>(std::floor((az - half - start) / kDegree));
    int hi = static_cast<int>(std::floor((az + half - start) / kDegree));
    if (hi - lo >= kMaxBins) {
      lo = 0;
      hi = kMaxBins - 1;
    }
    for (int k = lo; k <= hi; ++k) {
      int b = k;
      if (FullCircle(radar)) {
        b = ((k % kMaxBins) + kMaxBins) % kMaxBins;
      } else if (b < 0 || b >= bins) {
        continue;
      }
      if (surface < nearest[b]) {
        nearest[b] = surface;
        owner[b] = j;
      }
    }
  }

  // visible candidates: detected with p_detect, then noisy in all four values.
  for (int j = 0; j < n; ++j) {
    const Obstacle& o = env.obstacles[j];
    double d, az;
    ego(o, &d, &az);
    if (d > radar.max_range) continue;
    const int b = BinOf(radar, az);
    if (b < 0 || owner[b] != j) continue;
    if (rng->Uniform() >= DetectProbability(radar.r0, d)) continue;
    const double scale = d * d / radar.r0;
    const double ux = (o.x - env.x) / std::max(d, 1e-9), uy = (o.y - env.y) / std::max(d, 1e-9);
    const double v_r = o.vx * ux + o.vy * uy;
    const double r_m =
        std::clamp(d + kSigmaRange * scale * rng->Normal(), kMinRange, radar.max_range);
    const double az_m = WrapAngle(az + kSigmaBearing * scale * rng->Normal());
    const double size_m = std::max(o.radius + kSigmaSize * scale * rng->Normal(), 0.0);
    const double v_m = v_r + kSigmaVelocity * scale * rng->Normal();
    Place(out, b, r_m, az_m, size_m, v_m);
  }

  // spurious blips anywhere in the fov and range.
  const int blips = Poisson(kBlipRate, rng);
  for (int k = 0; k < blips; ++k) {
    const double r = std::max(rng->Uniform() * radar.max_range, kMinRange);
    const double az = WrapAngle(start + rng->Uniform() * std::min(radar.fov, 2 * std::numbers::pi));
    const double scale = r * r / radar.r0;
    const double size = std::max(kSigmaSize * scale * rng->Normal(), 0.0);
    const double v_m = kSigmaVelocity * scale * rng->Normal();
    const int b = BinOf(radar, az);
    if (b >= 0) Place(out, b, r, az, size, v_m);
  }
}

ScanSummary SummarizeReading(const float* reading, int bins, double max_range) {
  ScanSummary s;
  s.min_range = max_range;
  bool any = false;
  for (int b = 0; b < bins; ++b) {
    const float* slot = reading + kValuesPerBin * b;
    if (slot[0] <= 0.0f) continue;
    s.n_detections += 1;
    if (!any || slot[0] < s.min_range) {
      s.min_range = slot[0];
      s.nearest_bearing = slot[1];
    }
    s.max_closing_speed = any ? std::max(s.max_closing_speed, double(-slot[3])) : -slot[3];
    any = true;
  }
  return s;
}

void DetectionVariables(const float* reading, const RadarConfig& radar, double goal_dist,
                        double goal_bearing, double* vars) {
  const ScanSummary s = SummarizeReading(reading, radar.bins(), radar.max_range);
  vars[0] = s.min_range;
  vars[1] = s.n_detections;
  vars[2] = s.nearest_bearing;
  vars[3] = s.max_closing_speed;
  vars[4] = goal_dist;
  vars[5] = goal_bearing;
}

void RadarReader::Read(const EnvInstance& env, Rng* rng, float* out) const {
  Scan(static_cast<const NavInstance&>(env), radar_, rng, out);
}

void RadarDecoder::Decode(const float* row, const double* vars,
                          planners::PlanningInput* out) const {
  out->obstacles.clear();
  for (int b = 0, bins = radar_.bins(); b < bins; ++b) {
    const float* slot = row + kValuesPerBin * b;
    if (slot[0] <= 0.0f) continue;
    const float c = std::cos(slot[1]), s = std::sin(slot[1]);
    out->obstacles.push_back({slot[0] * c, slot[0] * s, slot[2], slot[3] * c, slot[3] * s});
  }
  const double dist = vars[4], bearing = vars[5];
  out->goal_x = static_cast<float>(dist * std::cos(bearing));
  out->goal_y = static_cast<float>(dist * std::sin(bearing));
}

RadarConfig RadarOf(const SensorSpec& spec) {
  if (spec.type != "Radar") {
    throw Error("clutter-nav has no sensor type '" + spec.type + "' (known: Radar)");
  }
  const auto get = [&](const char* name) {
    const auto it = spec.numbers.find(name);
    if (it == spec.numbers.end()) {
      throw Error(std::string("Radar: parameter '") + name + "' is required");
    }
    return it->second;
  };
  RadarConfig radar{get("R0"), get("max_range"), get("fov")};
  if (!(radar.r0 > 0) || !(radar.max_range > 0) || !(radar.fov > 0)) {
    throw Error("Radar: R0, max_range and fov must be positive");
  }
  return radar;
}

}  // namespace lemca::nav
