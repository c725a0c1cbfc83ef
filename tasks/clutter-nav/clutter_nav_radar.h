// clutter-nav's Radar{R0, max_range, fov} (paper appendix clutter-nav, "Radar Sensor Model").
// One reading is ceil(fov in degrees) 1-degree bins from bearing -fov/2 (ego frame, 0 ahead,
// + left), 4 values each: (range m, bearing rad, size m, radial velocity m/s); an empty bin is
// all zeros (a detection's range is >= kMinRange).
//
//   candidates   obstacles whose centre is within max_range and |bearing| <= fov / 2
//   occlusion    a z-buffer over the bins holds the nearest surface (distance - radius) of
//                every obstacle spanning each bin; a candidate whose centre bin belongs to
//                another obstacle is hidden
//   detection    P = (R0 / r)^4, p_detect = p_fp^(1 / (1 + P)) with p_fp = kPFalsePositive
//   noise        sigma(r) = sigma_hat r^2 / R0 on range, bearing, size, radial velocity
//   v_r          the radial component of the obstacle's own velocity (ego motion compensated,
//                so a static obstacle reads 0); closing speed = -v_r
//   blips        Poisson(1) spurious detections per scan, uniform in range and bearing
//                within the fov: point returns, size and v_r are noise only (clamped >= 0)
// Each detection lands in the bin of its true bearing (a blip: its drawn one), and a bin keeps
// the nearest. Draws per scan, in order: per candidate (index order) one uniform and, when
// detected, four normals; then the blip count and two uniforms and two normals per blip.
#pragma once

#include <memory>

#include "engine/planners/mppi_task.h"
#include "engine/sim/task_env.h"
#include "tasks/clutter-nav/clutter_nav_env.h"

namespace lemca::nav {

// p_fp: the detection probability far beyond R0 (the paper does not give it). 0.1 makes R0
// the knob it is meant to be over its domain: R0 = 2 detects an obstacle at 2 m in 32 % of the
// scans and at 1 m in 87 %; R0 = 10 detects everything within 5 m in >= 87 % of the scans.
inline constexpr double kPFalsePositive = 0.1;
inline constexpr double kSigmaRange = 0.2;     // m
inline constexpr double kSigmaBearing = 0.05;  // rad
inline constexpr double kSigmaSize = 0.08;     // m
inline constexpr double kSigmaVelocity = 0.3;  // m/s
inline constexpr double kBlipRate = 1.0;       // spurious detections per scan (Poisson mean)
inline constexpr double kMinRange = 0.01;      // m, smallest reported range
inline constexpr int kValuesPerBin = 4;

struct RadarConfig {
  double r0 = 2.0;
  double max_range = 10.0;
  double fov = std::numbers::pi / 3.0;
  int bins() const;  // ceil(fov in degrees), 1..360 (= ClutterNavInfo::ReadingWidth / 4)
};

// The detection probability of an obstacle at range r (m).
double DetectProbability(double r0, double r);

// One scan of `env` into out (4 * radar.bins()).
void Scan(const NavInstance& env, const RadarConfig& radar, Rng* rng, float* out);

// The predicate variables of a reading: min_range n_detections nearest_bearing
// max_closing_speed (a mode that detects nothing: max_range, 0, 0, 0).
ScanSummary SummarizeReading(const float* reading, int bins, double max_range);

// All six predicate variables from the mode's reading and the exact compass (task order).
void DetectionVariables(const float* reading, const RadarConfig& radar, double goal_dist,
                        double goal_bearing, double* vars);

// The Radar of a mode.
class RadarReader : public SensorReader {
 public:
  explicit RadarReader(RadarConfig radar) : radar_(radar) {}
  int width() const override { return kValuesPerBin * radar_.bins(); }
  void Read(const EnvInstance& env, Rng* rng, float* out) const override;
  const RadarConfig& config() const { return radar_; }

 private:
  RadarConfig radar_;
};

// The reading of a Radar as the planner's obstacles (ego frame, velocity along the line of
// sight) and the compass as its goal.
class RadarDecoder : public planners::PlanningDecoder {
 public:
  explicit RadarDecoder(RadarConfig radar) : radar_(radar) {}
  void Decode(const float* row, const double* vars, planners::PlanningInput* out) const override;

 private:
  RadarConfig radar_;
};

// The Radar configuration of a sensor spec (every parameter required).
RadarConfig RadarOf(const SensorSpec& spec);

}  // namespace lemca::nav
