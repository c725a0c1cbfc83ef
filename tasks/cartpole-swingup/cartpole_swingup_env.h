// cartpole-swingup runtime (paper appendix RF-DMC, dm_control's cartpole swingup): a cart on a
// rail (force 10 N per action unit) must swing a 1 m pole up from hanging and balance it.
// 100 Hz, one RK4 physics step of 0.01 s per control step, H = 1000, never terminates.
//
//   r = upright * centered * small_control * small_velocity        in [0, 1]
//     upright        = (cos θ + 1) / 2                    θ from upright
//     centered       = (1 + tol(x, margin 2)) / 2          gaussian, value 0.1 at the margin
//     small_control  = (4 + tol(u, margin 1, quadratic, value 0)) / 5
//     small_velocity = (1 + tol(θdot, margin 5)) / 2
// Reset (evaluation, dm_control): x = 0.01 N, θ = π + 0.01 N, velocities 0.01 N.
// Reset (training, the paper): half of the episodes start like dm_control's balance task
// instead (x ~ U(-0.1, 0.1), θ ~ U(-0.034, 0.034), velocities 0.01 N), the pole roughly upright.
// Privileged state (5): x, cos θ, sin θ, xdot, θdot (dm_control's observation).
// Variables: cart_pos cart_vel pole_angle (wrapped to [-π, π]) pole_angvel.
#pragma once

#include <filesystem>

#include "tasks/rf-dmc/rf_dmc_env.h"

namespace lemca::cartpole {

class CartpoleSwingupEnv final : public rfdmc::RfDmcEnv {
 public:
  // loads <task_dir>/model.xml.
  explicit CartpoleSwingupEnv(const std::filesystem::path& task_dir);

  int priv_dim() const override { return 5; }

  void Reset(EnvInstance* env, Rng* rng, bool training) const override;
  StepOut Step(EnvInstance* env, const float* action, Rng* rng) const override;
  void Privileged(const EnvInstance& env, float* priv) const override;
  void Variables(const EnvInstance& env, double* vars) const override;

  // the dm_control reward of the current state under control u (action units).
  double Reward(const mjData* d, double u) const;

 private:
  int slider_q_, hinge_q_, slider_v_, hinge_v_;
};

}  // namespace lemca::cartpole
