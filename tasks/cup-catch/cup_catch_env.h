// cup-catch runtime (paper appendix RF-DMC, dm_control's ball_in_cup catch): a cup on two
// spring-loaded slide joints (5 N per action unit in x and z) must catch a ball tied to it by
// a 0.3 m string. 50 Hz, 10 Euler physics steps of 0.002 s per control step, H = 1000, never
// terminates.
//
//   r = 1 when |target - ball| < 0.05 - 0.025 in x and in z (the ball's centre inside the
//       target box of the cup, shrunk by the ball's radius), else 0     (training and evaluation)
// Reset (dm_control): cup at rest, ball_x ~ U(-0.2, 0.2), ball_z ~ U(0.2, 0.5) (slide-joint
// positions; the ball's body sits at z = 0.2), redrawn until nothing touches (ncon = 0).
// Privileged state (10): cup_x cup_z ball_x ball_z (qpos), their velocities (qvel), and
// target - ball (x, z).
// Variables: ball_to_target_x _z _dist, cup_x, cup_z, ball_vel_x, ball_vel_z.
#pragma once

#include <filesystem>

#include "tasks/rf-dmc/rf_dmc_env.h"

namespace lemca::cup {

inline constexpr int kMaxResetTries = 1000;

class CupCatchEnv final : public rfdmc::RfDmcEnv {
 public:
  explicit CupCatchEnv(const std::filesystem::path& task_dir);  // loads <task_dir>/model.xml

  int priv_dim() const override { return 10; }

  void Reset(EnvInstance* env, Rng* rng, bool training) const override;
  StepOut Step(EnvInstance* env, const float* action, Rng* rng) const override;
  void Privileged(const EnvInstance& env, float* priv) const override;
  void Variables(const EnvInstance& env, double* vars) const override;

  bool InTarget(const mjData* d) const;

 private:
  // target - ball in the x-z plane (m).
  void ToTarget(const mjData* d, double* dx, double* dz) const;

  int cup_x_, cup_z_, ball_x_, ball_z_;  // qpos addresses (= dof addresses: slide joints)
  int target_site_, ball_site_;
  double target_half_x_, target_half_z_, ball_radius_;  // m
};

}  // namespace lemca::cup
