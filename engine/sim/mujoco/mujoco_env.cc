#include "engine/sim/mujoco/mujoco_env.h"

#include <cmath>
#include <cstdio>

#include "engine/core/check.h"
#include "engine/core/mujoco_errors.h"

namespace lemca::mj {

Model::Model(const std::filesystem::path& xml) : path_(xml.string()) {
  InstallMujocoErrorHandlers();
  if (!std::filesystem::is_regular_file(xml)) {
    throw Error(path_ + ": cannot load MuJoCo model: no such file");
  }
  char message[1024] = "";
  try {
    model_ = mj_loadXML(path_.c_str(), nullptr, message, sizeof(message));
  } catch (const MujocoError& e) {
    throw Error(path_ + ": cannot load MuJoCo model: " + e.what());
  }
  if (model_ == nullptr) throw Error(path_ + ": cannot load MuJoCo model: " + message);
}

Model::~Model() {
  if (model_ != nullptr) mj_deleteModel(model_);
}

int Model::Id(mjtObj type, std::string_view name) const {
  const std::string key(name);
  const int id = mj_name2id(model_, type, key.c_str());
  if (id < 0) {
    throw Error(path_ + ": the model has no " + mju_type2Str(type) + " named '" + key + "'");
  }
  return id;
}

MujocoInstance::MujocoInstance(const mjModel* model) : data(mj_makeData(model)) {
  if (data == nullptr) throw Error("mj_makeData failed (out of memory)");
}

MujocoInstance::~MujocoInstance() { mj_deleteData(data); }

MujocoTaskEnv::MujocoTaskEnv(std::string name, const std::filesystem::path& xml, int frame_skip,
                             AfterStep after)
    : name_(std::move(name)),
      model_(std::make_unique<Model>(xml)),
      frame_skip_(frame_skip),
      after_(after) {
  if (frame_skip_ < 1) {
    throw Error(model_->path() + ": frame_skip must be >= 1, got " + std::to_string(frame_skip));
  }
  const mjtIntegrator integrator = static_cast<mjtIntegrator>(model()->opt.integrator);
  if (integrator != mjINT_EULER && integrator != mjINT_RK4) {
    throw Error(model_->path() + ": the task base steps Euler or RK4 models only");
  }
  if (integrator == mjINT_EULER && after_ == AfterStep::kKinematics) {
    throw Error(model_->path() + ": an Euler model needs mj_step1 after the step");
  }
}

std::unique_ptr<EnvInstance> MujocoTaskEnv::NewInstance() const {
  auto env = std::make_unique<MujocoInstance>(model());
  mj_forward(model(), env->data);
  return env;
}

size_t MujocoTaskEnv::BytesPerEnv() const {
  const MujocoInstance probe(model());
  return sizeof(mjData) + static_cast<size_t>(probe.data->nbuffer) +
         static_cast<size_t>(probe.data->nstack) * sizeof(mjtNum);
}

void MujocoTaskEnv::ResetData(MujocoInstance* env) const { mj_resetData(model(), env->data); }

void MujocoTaskEnv::PhysicsStep(MujocoInstance* env, const float* action) const {
  const mjModel* m = model();
  mjData* d = env->data;
  // actions in [-1, 1] map linearly onto each actuator's ctrlrange.
  for (int j = 0; j < m->nu; ++j) {
    const double lo = m->actuator_ctrlrange[2 * j], hi = m->actuator_ctrlrange[2 * j + 1];
    const double a = action[j];
    d->ctrl[j] = m->actuator_ctrllimited[j] ? lo + 0.5 * (a + 1.0) * (hi - lo) : a;
  }
  try {
    if (m->opt.integrator == mjINT_EULER) {
      mj_step2(m, d);
      for (int k = 1; k < frame_skip_; ++k) mj_step(m, d);
    } else {
      for (int k = 0; k < frame_skip_; ++k) mj_step(m, d);
    }
    if (after_ == AfterStep::kStep1) {
      mj_step1(m, d);
    } else {
      mj_kinematics(m, d);
    }
  } catch (const MujocoError& e) {
    Unstable(env, e.what());
  }
  CheckFinite(env);
}

void MujocoTaskEnv::Forward(MujocoInstance* env) const {
  env->data->time = 0.0;
  try {
    mj_forward(model(), env->data);
  } catch (const MujocoError& e) {
    Unstable(env, e.what());
  }
  CheckFinite(env);
}

void MujocoTaskEnv::CheckFinite(MujocoInstance* env) const {
  const mjModel* m = model();
  const mjData* d = env->data;
  for (int i = 0; i < m->nq; ++i) {
    if (!std::isfinite(d->qpos[i])) Unstable(env, "qpos[" + std::to_string(i) + "] is not finite");
  }
  for (int i = 0; i < m->nv; ++i) {
    if (!std::isfinite(d->qvel[i]) || !std::isfinite(d->qacc[i])) {
      Unstable(env, "qvel or qacc[" + std::to_string(i) + "] is not finite");
    }
  }
}

void MujocoTaskEnv::Unstable(MujocoInstance* env, const std::string& why) const {
  char time[32];
  std::snprintf(time, sizeof(time), "%.4f", env->data->time);
  // a throwing handler skipped MuJoCo's own clean-up: reset so the instance stays usable.
  mj_resetData(model(), env->data);
  throw Error(name_ + ": unstable simulation at t = " + time + " s: " + why);
}

}  // namespace lemca::mj
