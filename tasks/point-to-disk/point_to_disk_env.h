// point-to-disk runtime (paper appendix "point-to-disk", SPEC §5.1): a velocity-controlled
// point x in R^2 starts on the unit circle and must reach and stay in the disk ||x|| < 0.01.
//
//   u = action                       commanded velocity, unit/s, in [-1, 1]^2
//   v = u + 0.25 ||u|| xi            xi uniform in the unit disk: v uniform in B_{0.25||u||}(u)
//   x_{t+1} = x_t + dt v             dt = 0.02 s (50 Hz), horizon H = 500 steps (10 s, TaskInfo)
//   r_t = 1[||x_{t+1}|| < 0.01]      J = sum of r_t over the episode; never terminates
// Privileged state (||x||, cos θ, sin θ); predicate variables x y r theta, θ = atan2(y, x).
// The speed scale (1 unit/s per action unit) and the resulting J* ≈ 455 are derived in
// tasks/point-to-disk/README.md.
#pragma once

#include <cmath>
#include <memory>
#include <numbers>
#include <string_view>

#include "engine/sim/task_env.h"
#include "tasks/point-to-disk/point_to_disk_info.h"  // kTargetRadius

namespace lemca::p2d {

inline constexpr double kDt = 0.02;          // second per control step
inline constexpr double kNoiseRatio = 0.25;  // ε: ||v - u|| <= ε ||u||
inline constexpr double kSpeedScale = 1.0;   // unit/s per action unit

// The state of one point.
class PointInstance : public EnvInstance {
 public:
  double x = 1.0;
  double y = 0.0;
};

// One noisy step of the point under command (ux, uy) (action units); returns the reward.
// Exposed so benchmarks and tests can run the bare dynamics without the engine.
inline double StepPoint(double ux, double uy, Rng* rng, double* x, double* y);

class PointToDiskEnv : public TaskEnv {
 public:
  std::string_view name() const override { return "point-to-disk"; }
  int act_dim() const override { return 2; }
  int priv_dim() const override { return 3; }

  std::unique_ptr<EnvInstance> NewInstance() const override;
  void Reset(EnvInstance* env, Rng* rng, bool training) const override;
  StepOut Step(EnvInstance* env, const float* action, Rng* rng) const override;
  void Privileged(const EnvInstance& env, float* priv) const override;
  void Variables(const EnvInstance& env, double* vars) const override;  // x y r theta
  std::unique_ptr<SensorReader> MakeSensor(const SensorSpec& spec) const override;
  // Φ₁ = -‖x‖ (priv[0]): moving inward raises the potential.
  bool has_potential() const override { return true; }
  float Potential(const float* priv) const override { return -priv[0]; }
};

inline double StepPoint(double ux, double uy, Rng* rng, double* x, double* y) {
  ux *= kSpeedScale;
  uy *= kSpeedScale;
  // xi uniform in the unit disk: radius sqrt(U1), angle 2π U2.
  const double speed = std::sqrt(ux * ux + uy * uy);
  const double rho = std::sqrt(rng->Uniform());
  const double phi = 2.0 * std::numbers::pi * rng->Uniform();
  const double spread = kNoiseRatio * speed * rho;
  *x += kDt * (ux + spread * std::cos(phi));
  *y += kDt * (uy + spread * std::sin(phi));
  return (*x * *x + *y * *y) < kTargetRadius * kTargetRadius ? 1.0 : 0.0;
}

}  // namespace lemca::p2d
