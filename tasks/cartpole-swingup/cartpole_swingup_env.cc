#include "tasks/cartpole-swingup/cartpole_swingup_env.h"

#include <cmath>
#include <numbers>

namespace lemca::cartpole {

CartpoleSwingupEnv::CartpoleSwingupEnv(const std::filesystem::path& task_dir)
    : RfDmcEnv("cartpole-swingup", task_dir, 1, mj::AfterStep::kKinematics),
      slider_q_(QposAdr("slider")),
      hinge_q_(QposAdr("hinge_1")),
      slider_v_(DofAdr("slider")),
      hinge_v_(DofAdr("hinge_1")) {}

void CartpoleSwingupEnv::Reset(EnvInstance* env, Rng* rng, bool training) const {
  auto* inst = static_cast<mj::MujocoInstance*>(env);
  inst->training = training;
  ResetData(inst);
  mjData* d = inst->data;
  const bool upright = training && rng->Uniform() < 0.5;
  if (upright) {
    d->qpos[slider_q_] = rng->Uniform(-0.1, 0.1);
    d->qpos[hinge_q_] = rng->Uniform(-0.034, 0.034);
  } else {
    d->qpos[slider_q_] = 0.01 * rng->Normal();
    d->qpos[hinge_q_] = std::numbers::pi + 0.01 * rng->Normal();
  }
  for (int i = 0; i < model()->nv; ++i) d->qvel[i] = 0.01 * rng->Normal();
  Forward(inst);
}

StepOut CartpoleSwingupEnv::Step(EnvInstance* env, const float* action, Rng* rng) const {
  auto* inst = static_cast<mj::MujocoInstance*>(env);
  PhysicsStep(inst, action);
  return {Reward(inst->data, action[0]), false};
}

double CartpoleSwingupEnv::Reward(const mjData* d, double u) const {
  const double cos_theta = std::cos(d->qpos[hinge_q_]);
  const double upright = (cos_theta + 1.0) / 2.0;
  const double centered = (1.0 + rfdmc::ToleranceGaussian(d->qpos[slider_q_], 0, 0, 2.0, 0.1)) / 2;
  const double small_control = (4.0 + rfdmc::ToleranceQuadratic(u, 0, 0, 1.0, 0.0)) / 5.0;
  const double small_velocity =
      (1.0 + rfdmc::ToleranceGaussian(d->qvel[hinge_v_], 0, 0, 5.0, 0.1)) / 2.0;
  return upright * centered * small_control * small_velocity;
}

void CartpoleSwingupEnv::Privileged(const EnvInstance& env, float* priv) const {
  const mjData* d = static_cast<const mj::MujocoInstance&>(env).data;
  priv[0] = static_cast<float>(d->qpos[slider_q_]);
  priv[1] = static_cast<float>(std::cos(d->qpos[hinge_q_]));
  priv[2] = static_cast<float>(std::sin(d->qpos[hinge_q_]));
  priv[3] = static_cast<float>(d->qvel[slider_v_]);
  priv[4] = static_cast<float>(d->qvel[hinge_v_]);
}

void CartpoleSwingupEnv::Variables(const EnvInstance& env, double* vars) const {
  const mjData* d = static_cast<const mj::MujocoInstance&>(env).data;
  vars[0] = d->qpos[slider_q_];
  vars[1] = d->qvel[slider_v_];
  vars[2] = std::remainder(d->qpos[hinge_q_], 2.0 * std::numbers::pi);
  vars[3] = d->qvel[hinge_v_];
}

}  // namespace lemca::cartpole
