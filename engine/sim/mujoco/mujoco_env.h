// The MuJoCo task base (SPEC §4): one compiled mjModel per TaskEnv, loaded once from the
// task's folder and shared read-only by every thread; one small mjData per environment (the
// model's <size> keeps it to tens of KB); `frame_skip` physics steps per control step; the
// kinematics of the new state up to date before rewards, privileged state or rays are read.
//
// A control step follows dm_control's legacy step (research anchors §3): with Euler,
//   mj_step2, (frame_skip - 1) x mj_step, mj_step1
// (the previous step or the reset left mj_step1's position/velocity stage done), with RK4,
//   frame_skip x mj_step, mj_step1.
// Either way site_xpos, geom_xpos, qpos and qvel describe the state after the step. An RK4
// model whose task reads only poses may ask for AfterStep::kKinematics: mj_kinematics instead
// of mj_step1 (body, geom and site poses only; no com, velocity-stage or sensor quantities),
// 4 % of cartpole's step instead of 19 % (engine/sim/mujoco/README.md). Euler needs mj_step1
// (the next mj_step2 continues from it), so there it is refused.
//
// Instability: a MuJoCo warning or error during the step, or a non-finite qpos/qvel/qacc
// after it, makes PhysicsStep reset the mjData (so the instance stays usable) and throw a
// lemca::Error naming the task, the simulated time and MuJoCo's message; the batch engine
// prefixes the env index and episode step and the run stops (engine/sim/README.md).
#pragma once

#include <mujoco/mujoco.h>

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "engine/sim/task_env.h"

namespace lemca::mj {

// An owned compiled model. Loading a missing or malformed file throws lemca::Error
// "<file>: cannot load MuJoCo model: <MuJoCo's message>".
class Model {
 public:
  explicit Model(const std::filesystem::path& xml);
  ~Model();
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  const mjModel* get() const { return model_; }
  const std::string& path() const { return path_; }

  // id of a named object; throws naming the model file when it does not exist.
  int Id(mjtObj type, std::string_view name) const;

 private:
  mjModel* model_ = nullptr;
  std::string path_;
};

// The state of one MuJoCo environment: an mjData over the shared model.
class MujocoInstance : public EnvInstance {
 public:
  explicit MujocoInstance(const mjModel* model);
  ~MujocoInstance() override;
  MujocoInstance(const MujocoInstance&) = delete;
  MujocoInstance& operator=(const MujocoInstance&) = delete;

  mjData* data = nullptr;
  bool training = true;  // the regime of the current episode (TaskEnv::Reset)
};

// what runs after the physics steps of a control step.
enum class AfterStep { kStep1, kKinematics };

class MujocoTaskEnv : public TaskEnv {
 public:
  std::string_view name() const override { return name_; }
  int act_dim() const override { return model()->nu; }
  std::unique_ptr<EnvInstance> NewInstance() const override;

  const mjModel* model() const { return model_->get(); }
  const Model& compiled() const { return *model_; }
  int frame_skip() const { return frame_skip_; }
  double control_dt() const { return frame_skip_ * model()->opt.timestep; }  // second

  // bytes one environment's mjData allocates (buffer + stack).
  size_t BytesPerEnv() const;

  // One control step: ctrl = action (act_dim values in [-1, 1], scaled to ctrlrange), then
  // frame_skip physics steps and the kinematics of the new state. Throws on instability.
  void PhysicsStep(MujocoInstance* env, const float* action) const;

  // After a task wrote qpos/qvel in a reset: time 0, mj_forward. Throws on instability.
  void Forward(MujocoInstance* env) const;

 protected:
  // `xml` is the task's model file; frame_skip >= 1 physics steps per control step.
  MujocoTaskEnv(std::string name, const std::filesystem::path& xml, int frame_skip,
                AfterStep after = AfterStep::kStep1);

  // sets everything to the model's defaults (qpos0, zero velocity, time 0).
  void ResetData(MujocoInstance* env) const;

 private:
  [[noreturn]] void Unstable(MujocoInstance* env, const std::string& why) const;
  void CheckFinite(MujocoInstance* env) const;

  std::string name_;
  std::unique_ptr<Model> model_;
  int frame_skip_;
  AfterStep after_;
};

}  // namespace lemca::mj
