#include "tasks/finger-spin/finger_spin_env.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/core/check.h"

namespace lemca::finger {

FingerSpinEnv::FingerSpinEnv(const std::filesystem::path& task_dir)
    : RfDmcEnv("finger-spin", task_dir, 2),
      prox_q_(QposAdr("proximal")),
      dist_q_(QposAdr("distal")),
      hinge_q_(QposAdr("hinge")),
      prox_v_(DofAdr("proximal")),
      dist_v_(DofAdr("distal")),
      hinge_v_(DofAdr("hinge")),
      spinner_body_(compiled().Id(mjOBJ_BODY, "spinner")),
      tip_site_(compiled().Id(mjOBJ_SITE, "tip")),
      fingertip_site_(rangefinder_site()) {
  const mjModel* m = model();
  touch_top_ = m->sensor_adr[compiled().Id(mjOBJ_SENSOR, "touchtop")];
  touch_bottom_ = m->sensor_adr[compiled().Id(mjOBJ_SENSOR, "touchbottom")];
  const int prox = compiled().Id(mjOBJ_JOINT, "proximal");
  const int dist = compiled().Id(mjOBJ_JOINT, "distal");
  LEMCA_CHECK(m->jnt_limited[prox] && m->jnt_limited[dist], "finger joints must be limited");
  for (int k = 0; k < 2; ++k) {
    prox_range_[k] = m->jnt_range[2 * prox + k];
    dist_range_[k] = m->jnt_range[2 * dist + k];
  }
}

void FingerSpinEnv::Reset(EnvInstance* env, Rng* rng, bool training) const {
  auto* inst = static_cast<mj::MujocoInstance*>(env);
  inst->training = training;
  mjData* d = inst->data;
  for (int tries = 0; tries < kMaxResetTries; ++tries) {
    ResetData(inst);
    d->qpos[prox_q_] = rng->Uniform(prox_range_[0], prox_range_[1]);
    d->qpos[dist_q_] = rng->Uniform(dist_range_[0], dist_range_[1]);
    d->qpos[hinge_q_] = rng->Uniform(-std::numbers::pi, std::numbers::pi);
    Forward(inst);
    if (d->ncon == 0) return;
  }
  throw Error("finger-spin: no contact-free joint configuration in " +
              std::to_string(kMaxResetTries) + " draws");
}

StepOut FingerSpinEnv::Step(EnvInstance* env, const float* action, Rng* rng) const {
  auto* inst = static_cast<mj::MujocoInstance*>(env);
  PhysicsStep(inst, action);
  return {Reward(*inst), false};
}

double FingerSpinEnv::Reward(const mj::MujocoInstance& env) const {
  const double omega = env.data->qvel[hinge_v_];
  if (env.training) return std::clamp(-omega / kTrainingSpinVelocity, 0.0, 1.0);
  return omega <= -kSpinVelocity ? 1.0 : 0.0;
}

void FingerSpinEnv::Privileged(const EnvInstance& env, float* priv) const {
  const mjModel* m = model();
  const mjData* d = static_cast<const mj::MujocoInstance&>(env).data;
  const double* spinner = d->xpos + 3 * spinner_body_;
  const double* tip = d->site_xpos + 3 * tip_site_;
  const double* fingertip = d->site_xpos + 3 * fingertip_site_;
  double velocity[6];  // rotational (3), linear (3), world frame
  mj_objectVelocity(m, d, mjOBJ_SITE, fingertip_site_, velocity, 0);
  const double values[19] = {
      d->qpos[prox_q_],
      d->qpos[dist_q_],
      std::cos(d->qpos[prox_q_]),
      std::sin(d->qpos[prox_q_]),
      std::cos(d->qpos[dist_q_]),
      std::sin(d->qpos[dist_q_]),
      std::cos(d->qpos[hinge_q_]),
      std::sin(d->qpos[hinge_q_]),
      d->qvel[prox_v_],
      d->qvel[dist_v_],
      d->qvel[hinge_v_],
      tip[0] - spinner[0],
      tip[2] - spinner[2],
      fingertip[0] - spinner[0],
      fingertip[2] - spinner[2],
      velocity[3],
      velocity[5],
      std::log1p(d->sensordata[touch_top_]),
      std::log1p(d->sensordata[touch_bottom_]),
  };
  for (int i = 0; i < 19; ++i) priv[i] = static_cast<float>(values[i]);
}

void FingerSpinEnv::Variables(const EnvInstance& env, double* vars) const {
  const mjData* d = static_cast<const mj::MujocoInstance&>(env).data;
  const double* spinner = d->xpos + 3 * spinner_body_;
  const double* fingertip = d->site_xpos + 3 * fingertip_site_;
  vars[0] = std::remainder(d->qpos[hinge_q_], 2.0 * std::numbers::pi);
  vars[1] = d->qvel[hinge_v_];
  vars[2] = std::hypot(fingertip[0] - spinner[0], fingertip[2] - spinner[2]);
  vars[3] = d->qpos[prox_q_];
  vars[4] = d->qpos[dist_q_];
}

}  // namespace lemca::finger
