#include "tasks/cup-catch/cup_catch_env.h"

#include <cmath>

#include "engine/core/check.h"

namespace lemca::cup {

CupCatchEnv::CupCatchEnv(const std::filesystem::path& task_dir)
    : RfDmcEnv("cup-catch", task_dir, 10),
      cup_x_(QposAdr("cup_x")),
      cup_z_(QposAdr("cup_z")),
      ball_x_(QposAdr("ball_x")),
      ball_z_(QposAdr("ball_z")),
      target_site_(compiled().Id(mjOBJ_SITE, "target")),
      ball_site_(compiled().Id(mjOBJ_SITE, "ball")) {
  const mjModel* m = model();
  LEMCA_CHECK(m->nq == 4 && m->nv == 4, "cup-catch model: four slide joints expected");
  target_half_x_ = m->site_size[3 * target_site_];
  target_half_z_ = m->site_size[3 * target_site_ + 2];
  ball_radius_ = m->geom_size[3 * compiled().Id(mjOBJ_GEOM, "ball")];
}

void CupCatchEnv::Reset(EnvInstance* env, Rng* rng, bool training) const {
  auto* inst = static_cast<mj::MujocoInstance*>(env);
  inst->training = training;
  mjData* d = inst->data;
  for (int tries = 0; tries < kMaxResetTries; ++tries) {
    ResetData(inst);
    d->qpos[ball_x_] = rng->Uniform(-0.2, 0.2);
    d->qpos[ball_z_] = rng->Uniform(0.2, 0.5);
    Forward(inst);
    if (d->ncon == 0) return;
  }
  throw Error("cup-catch: no contact-free ball position in " + std::to_string(kMaxResetTries) +
              " draws");
}

StepOut CupCatchEnv::Step(EnvInstance* env, const float* action, Rng* rng) const {
  auto* inst = static_cast<mj::MujocoInstance*>(env);
  PhysicsStep(inst, action);
  return {InTarget(inst->data) ? 1.0 : 0.0, false};
}

void CupCatchEnv::ToTarget(const mjData* d, double* dx, double* dz) const {
  *dx = d->site_xpos[3 * target_site_] - d->site_xpos[3 * ball_site_];
  *dz = d->site_xpos[3 * target_site_ + 2] - d->site_xpos[3 * ball_site_ + 2];
}

bool CupCatchEnv::InTarget(const mjData* d) const {
  double dx, dz;
  ToTarget(d, &dx, &dz);
  return std::abs(dx) < target_half_x_ - ball_radius_ &&
         std::abs(dz) < target_half_z_ - ball_radius_;
}

void CupCatchEnv::Privileged(const EnvInstance& env, float* priv) const {
  const mjData* d = static_cast<const mj::MujocoInstance&>(env).data;
  const int q[4] = {cup_x_, cup_z_, ball_x_, ball_z_};
  for (int i = 0; i < 4; ++i) {
    priv[i] = static_cast<float>(d->qpos[q[i]]);
    priv[4 + i] = static_cast<float>(d->qvel[q[i]]);
  }
  double dx, dz;
  ToTarget(d, &dx, &dz);
  priv[8] = static_cast<float>(dx);
  priv[9] = static_cast<float>(dz);
}

void CupCatchEnv::Variables(const EnvInstance& env, double* vars) const {
  const mjData* d = static_cast<const mj::MujocoInstance&>(env).data;
  double dx, dz;
  ToTarget(d, &dx, &dz);
  vars[0] = dx;
  vars[1] = dz;
  vars[2] = std::sqrt(dx * dx + dz * dz);
  vars[3] = d->qpos[cup_x_];
  vars[4] = d->qpos[cup_z_];
  vars[5] = d->qvel[ball_x_];
  vars[6] = d->qvel[ball_z_];
}

}  // namespace lemca::cup
