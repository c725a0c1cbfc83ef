// finger-spin runtime (paper appendix RF-DMC, dm_control's finger spin): a two-link planar
// finger (30 N m / 15 N m per action unit) must keep a free spinner turning at -15 rad/s or
// faster. No gravity; 50 Hz, 2 physics steps of 0.01 s per control step, H = 1000, never
// terminates.
//
//   evaluation  r = 1[ω <= -15 rad/s]                    (dm_control: binary spin reward)
//   training    r = clamp(-ω / 15, 0, 1)                 (the paper's smoother training reward;
//                                                         1 exactly where the binary one is 1)
// Reset (dm_control): proximal, distal ~ U(joint range), hinge ~ U(-π, π), zero velocity,
// redrawn until nothing touches (ncon = 0), at most 1000 draws.
// Privileged state (19): proximal, distal; cos, sin of proximal, distal and hinge; the three
// joint velocities; spinner tip - spinner (x, z); fingertip - spinner (x, z); fingertip
// velocity (x, z); log1p of the two touch sensors.
// Variables: hinge_angle (wrapped) hinge_angvel tip_to_spinner_dist proximal distal.
#pragma once

#include <filesystem>

#include "tasks/rf-dmc/rf_dmc_env.h"

namespace lemca::finger {

inline constexpr double kSpinVelocity = 15.0;  // rad/s, in the negative direction
// the training reward saturates a margin above the target ("a rate higher than the target"):
// a policy that holds exactly 15 rad/s earns the full training reward for a coin flip at
// evaluation.
inline constexpr double kTrainingSpinVelocity = 1.2 * kSpinVelocity;  // rad/s
inline constexpr int kMaxResetTries = 1000;

class FingerSpinEnv final : public rfdmc::RfDmcEnv {
 public:
  explicit FingerSpinEnv(const std::filesystem::path& task_dir);  // loads <task_dir>/model.xml

  int priv_dim() const override { return 19; }

  void Reset(EnvInstance* env, Rng* rng, bool training) const override;
  StepOut Step(EnvInstance* env, const float* action, Rng* rng) const override;
  void Privileged(const EnvInstance& env, float* priv) const override;
  void Variables(const EnvInstance& env, double* vars) const override;

  // the reward of the current state in the instance's regime.
  double Reward(const mj::MujocoInstance& env) const;

 private:
  int prox_q_, dist_q_, hinge_q_, prox_v_, dist_v_, hinge_v_;
  int spinner_body_, tip_site_, fingertip_site_;
  int touch_top_, touch_bottom_;  // sensordata addresses
  double prox_range_[2], dist_range_[2];
};

}  // namespace lemca::finger
