// the mujoco task base: model loading errors, <size> vs the stack, constraint and contact use of
// random episodes, memory per env, kinematics after a step, instability, determinism per seed.
#include "engine/sim/mujoco/mujoco_env.h"

#include <tbb/global_control.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/core/check.h"
#include "engine/core/hash.h"
#include "engine/design/design_yaml.h"
#include "engine/design/validate.h"
#include "engine/sim/batch_env.h"
#include "tasks/rf-dmc/rf_dmc_env.h"
#include "tasks/task_registry.h"
#include "tests/engine/sim/mujoco_warnings.h"

namespace lemca {
namespace {

namespace fs = std::filesystem;
using testing::NoMujocoWarnings;

const char* const kTasks[] = {"cartpole-swingup", "cup-catch", "finger-spin"};

fs::path WriteFile(const std::string& name, const std::string& text) {
  const fs::path path = fs::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path;
}

std::string ErrorOf(const auto& call) {
  try {
    call();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// a minimal model of the base's own, for the error paths. It can pose as cartpole-swingup's
// runtime (same name, four variables) so a blind design runs it in the engine.
class Pendulum final : public mj::MujocoTaskEnv {
 public:
  explicit Pendulum(const fs::path& xml, std::string name = "pendulum")
      : MujocoTaskEnv(std::move(name), xml, 5) {}
  int priv_dim() const override { return 0; }
  void Reset(EnvInstance* env, Rng* rng, bool training) const override {
    auto* inst = static_cast<mj::MujocoInstance*>(env);
    ResetData(inst);
    inst->data->qpos[0] = 0.5;
    Forward(inst);
  }
  StepOut Step(EnvInstance* env, const float* action, Rng* rng) const override {
    PhysicsStep(static_cast<mj::MujocoInstance*>(env), action);
    return {};
  }
  void Privileged(const EnvInstance& env, float* priv) const override {}
  void Variables(const EnvInstance& env, double* vars) const override {
    for (int k = 0; k < 4; ++k) vars[k] = 0.0;
  }
  std::unique_ptr<SensorReader> MakeSensor(const SensorSpec& spec) const override {
    throw Error("no sensors");
  }
};

std::string PendulumXml(const std::string& stiffness) {
  return R"(<mujoco><option timestep="0.01"/><size nstack="1000" njmax="4" nconmax="2"/>
  <worldbody><body><joint name="j" type="hinge" axis="0 1 0" stiffness=")" +
         stiffness + R"("/><geom type="capsule" fromto="0 0 0 0 0 -1" size="0.05"/></body>
  </worldbody><actuator><motor joint="j" ctrllimited="true" ctrlrange="-1 1"/></actuator>
  </mujoco>)";
}

TEST_CASE_METHOD(NoMujocoWarnings, "mujoco model: a missing or malformed file names it and why",
                 "[mujoco]") {
  const fs::path missing = fs::temp_directory_path() / "no-such-model.xml";
  const std::string gone = ErrorOf([&] { mj::Model model(missing); });
  CHECK(gone.find(missing.string()) != std::string::npos);
  CHECK(gone.find("no such file") != std::string::npos);

  const fs::path bad = WriteFile("bad-model.xml", "<mujoco><worldbody><body></mujoco>");
  const std::string broken = ErrorOf([&] { mj::Model model(bad); });
  CHECK(broken.find(bad.string() + ": cannot load MuJoCo model: ") == 0);
  CHECK(broken.find("XML") != std::string::npos);  // mujoco's parser message follows

  const fs::path unknown = WriteFile("unknown-attr.xml", "<mujoco><option timestap='1'/></mujoco>");
  CHECK(ErrorOf([&] { mj::Model model(unknown); }).find("timestap") != std::string::npos);
}

TEST_CASE_METHOD(NoMujocoWarnings, "mujoco base: an unstable state is an error naming env and step",
                 "[mujoco]") {
  // a hinge spring this stiff diverges under explicit euler within a few steps.
  const Pendulum pendulum(WriteFile("stiff.xml", PendulumXml("1e12")));
  auto env = pendulum.NewInstance();
  Rng rng(1, 0);
  pendulum.Reset(env.get(), &rng, true);
  const float action = 0.0f;
  std::string error;
  for (int t = 0; t < 50 && error.empty(); ++t) {
    error = ErrorOf([&] { pendulum.Step(env.get(), &action, &rng); });
  }
  Forget();  // the instability warning was provoked on purpose
  CHECK(error.find("pendulum: unstable simulation at t = ") == 0);
  // the instance was reset and steps again.
  pendulum.Reset(env.get(), &rng, true);
  CHECK(std::isfinite(static_cast<mj::MujocoInstance*>(env.get())->data->qpos[0]));

  // a soft spring is stable: 100 steps without a warning.
  const Pendulum soft(WriteFile("soft.xml", PendulumXml("1")));
  auto calm = soft.NewInstance();
  soft.Reset(calm.get(), &rng, true);
  for (int t = 0; t < 100; ++t) soft.Step(calm.get(), &action, &rng);
}

TEST_CASE("mujoco base: a warning fails the test through the fixture", "[mujoco]") {
  NoMujocoWarnings fixture;
  CHECK_THROWS_AS(mju_warning("provoked"), MujocoError);
  REQUIRE(NoMujocoWarnings::warnings().size() == 1);
  CHECK(NoMujocoWarnings::warnings()[0] == "provoked");
  NoMujocoWarnings::Forget();
}

TEST_CASE_METHOD(NoMujocoWarnings,
                 "scene rays: the fan equals mj_ray on static and moving geoms, never seeing "
                 "the excluded body",
                 "[mujoco]") {
  // static: a tilted box, an aligned box, a finite and an infinite plane, an invisible box and
  // a capsule; moving: a free body of four primitive types; excluded: the sensor's own body.
  const fs::path xml = WriteFile("scene-rays.xml", R"(<mujoco><worldbody>
    <geom type="box" group="3" pos="1 0 0" size="0.1 1 1" euler="0 20 10"/>
    <geom type="box" group="3" pos="-1 0.2 0" size="0.1 1 1"/>
    <geom type="plane" group="3" pos="0 0 -0.5" size="2 2 0.1" euler="5 0 0"/>
    <geom type="plane" group="3" pos="0 0 1.5" size="0 0 0.1" euler="180 0 0"/>
    <geom type="box" group="3" pos="0 3 0" size="1 1 1" rgba="1 1 1 0"/>
    <geom type="capsule" fromto="-0.5 0.5 0 0.5 0.5 0.2" size="0.05"/>
    <body name="mover"><freejoint/>
      <geom type="sphere" size="0.2"/>
      <geom type="capsule" pos="0.3 0 0" size="0.05 0.2" euler="30 0 0"/>
      <geom type="cylinder" pos="0 0.3 0" size="0.1 0.1"/>
      <geom type="ellipsoid" pos="0 0 0.3" size="0.1 0.2 0.05" group="2"/>
    </body>
    <body name="sensor" pos="0 -0.3 0.5"><joint type="hinge" axis="0 1 0"/>
      <geom type="box" size="0.3 0.3 0.3"/>
    </body>
  </worldbody></mujoco>)");
  const mj::Model model(xml);
  const mjModel* m = model.get();
  mjData* d = mj_makeData(m);
  const int sensor = mj_name2id(m, mjOBJ_BODY, "sensor");
  const int mover = mj_name2id(m, mjOBJ_BODY, "mover");
  const mj::SceneCaster caster(m, sensor);
  REQUIRE(caster.analytic());
  CHECK(caster.num_static() == 4);  // the invisible box does not count, as mj_ray skips it
  CHECK(caster.num_posed() == 5);   // the static capsule and the mover's four geoms
  Rng rng(13, 0);
  int hits = 0, on_mover = 0, hidden = 0;
  for (int state = 0; state < 400; ++state) {
    // the mover anywhere in the scene, turned at random; the sensor body turned too.
    for (int i = 0; i < 3; ++i) d->qpos[i] = rng.Uniform(-0.8, 0.8);
    double quat[4] = {rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()};
    mju_normalize4(quat);
    for (int i = 0; i < 4; ++i) d->qpos[3 + i] = quat[i];
    d->qpos[7] = rng.Uniform(-3.0, 3.0);
    mj_forward(m, d);
    // the origin near the mover, half the time near the sensor body too.
    double pnt[3];
    for (int i = 0; i < 3; ++i) pnt[i] = d->qpos[i] + rng.Uniform(-0.7, 0.7);
    if (state % 2 == 1) pnt[1] = rng.Uniform(-0.3, 0.0);
    constexpr int kFan = 50;
    double vecs[3 * kFan], fan[kFan];
    for (int k = 0; k < kFan; ++k) {
      for (int i = 0; i < 3; ++i) vecs[3 * k + i] = rng.Normal();
      mju_normalize3(vecs + 3 * k);
    }
    caster.CastFan(d, pnt, vecs, kFan, fan);
    for (int k = 0; k < kFan; ++k) {
      int geom = -1;
      const double ray = mj_ray(m, d, pnt, vecs + 3 * k, nullptr, 1, sensor, &geom);
      REQUIRE(fan[k] == Approx(ray).margin(1e-9));
      REQUIRE(caster.CastMujoco(m, d, pnt, vecs + 3 * k) == ray);
      hits += ray >= 0.0;
      on_mover += geom >= 0 && m->geom_bodyid[geom] == mover;
      // the same ray with nothing excluded: the sensor body would have blocked it sometimes.
      hidden += mj_ray(m, d, pnt, vecs + 3 * k, nullptr, 1, -1, &geom) != ray;
    }
  }
  CHECK(hits > 15000);
  CHECK(on_mover > 800);
  CHECK(hidden > 1000);
  mj_deleteData(d);

  // a mesh is MuJoCo's to cast: no analytic fan.
  const fs::path meshed = WriteFile("mesh-scene.xml", R"(<mujoco>
    <asset><mesh name="tet" vertex="0 0 0 1 0 0 0 1 0 0 0 1"/></asset>
    <worldbody><geom type="box" group="3" size="0.1 1 1"/><geom type="mesh" mesh="tet"/></worldbody>
  </mujoco>)");
  const mj::Model meshed_model(meshed);
  CHECK(!mj::SceneCaster(meshed_model.get(), -1).analytic());
}

TEST_CASE_METHOD(NoMujocoWarnings,
                 "mujoco tasks: <size> holds the stack, contacts and constraints of random "
                 "episodes, and 4096 envs fit in well under 1 GB",
                 "[mujoco]") {
  for (const char* name : kTasks) {
    INFO(name);
    const auto task = MakeTaskEnv(name);
    const auto& mt = dynamic_cast<const mj::MujocoTaskEnv&>(*task);
    const mjModel* m = mt.model();
    auto env = task->NewInstance();
    mjData* d = static_cast<mj::MujocoInstance*>(env.get())->data;
    Rng rng(7, 0);
    std::vector<float> action(task->act_dim());
    for (int episode = 0; episode < 3; ++episode) {
      task->Reset(env.get(), &rng, episode % 2 == 0);
      for (int t = 0; t < GetTaskInfo(name).horizon(); ++t) {
        // bang-bang actions held for 10 steps drive the bodies into contacts and limits.
        if (t % 10 == 0) {
          for (float& a : action) a = rng.Uniform() < 0.5 ? -1.0f : 1.0f;
        }
        task->Step(env.get(), action.data(), &rng);
      }
    }
    // at least 10x headroom on the stack, 2x on contacts and constraint rows.
    CHECK(d->maxuse_stack * 10 <= m->nstack);
    CHECK(d->maxuse_con * 2 <= m->nconmax);
    CHECK(d->maxuse_efc * 2 <= m->njmax);
    CHECK(mt.BytesPerEnv() * 4096 < (size_t(1) << 29));  // 512 MB
    for (int w = 0; w < mjNWARNING; ++w) CHECK(d->warning[w].number == 0);
  }
}

TEST_CASE_METHOD(NoMujocoWarnings, "mujoco tasks: kinematics describe the state after each step",
                 "[mujoco]") {
  for (const char* name : kTasks) {
    INFO(name);
    const auto task = MakeTaskEnv(name);
    const mjModel* m = dynamic_cast<const mj::MujocoTaskEnv&>(*task).model();
    auto env = task->NewInstance();
    mjData* d = static_cast<mj::MujocoInstance*>(env.get())->data;
    mjData* check = mj_makeData(m);
    Rng rng(3, 0);
    task->Reset(env.get(), &rng, false);
    std::vector<float> action(task->act_dim(), 0.7f);
    for (int t = 0; t < 20; ++t) task->Step(env.get(), action.data(), &rng);
    // recompute the kinematics from qpos alone: sites and geoms must already match.
    mju_copy(check->qpos, d->qpos, m->nq);
    mj_kinematics(m, check);
    for (int k = 0; k < 3 * m->nsite; ++k) CHECK(check->site_xpos[k] == Approx(d->site_xpos[k]));
    for (int k = 0; k < 3 * m->ngeom; ++k) CHECK(check->geom_xpos[k] == Approx(d->geom_xpos[k]));
    mj_deleteData(check);
  }
}

// fnv-1a over every buffer of the engine after each of `steps` steps.
uint64_t Trace(const std::string& name, const std::string& seed_file, uint64_t seed, int threads,
               int steps) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const auto task = MakeTaskEnv(name);
  const TaskInfo& info = GetTaskInfo(name);
  Design design = LoadDesignFile(fs::path(TaskDir(name)) / "seeds" / seed_file);
  ApplyDefaults(&design, info);
  BatchConfig config;
  config.num_envs = 24;
  config.chunk_size = 4;
  config.seed = seed;
  BatchEnv env(*task, info, design, config);
  env.Reset();
  Rng rng(seed, 99);
  std::vector<float> actions(size_t(env.num_envs()) * env.act_dim());
  uint64_t h = kHashSeed;
  auto mix = [&h](auto span) {
    h = Hash64({reinterpret_cast<const char*>(span.data()), span.size_bytes()}, h);
  };
  for (int t = 0; t < steps; ++t) {
    for (float& a : actions) a = static_cast<float>(rng.Uniform(-1.0, 1.0));
    env.Step(actions.data());
    mix(env.obs());
    mix(env.priv());
    mix(env.rewards());
  }
  return h;
}

TEST_CASE_METHOD(NoMujocoWarnings, "mujoco tasks: same seed, same rollout, for any thread count",
                 "[mujoco]") {
  for (const char* name : kTasks) {
    INFO(name);
    const uint64_t one = Trace(name, "C_h4_n10.yaml", 5, 1, 60);
    CHECK(Trace(name, "C_h4_n10.yaml", 5, 2, 60) == one);
    CHECK(Trace(name, "C_h4_n10.yaml", 6, 2, 60) != one);
  }
}

TEST_CASE_METHOD(NoMujocoWarnings, "mujoco base: the batch engine names env and step of a failure",
                 "[mujoco]") {
  // every env diverges at the same step: the run stops naming the first env and that step.
  const Pendulum stiff(WriteFile("stiff-batch.xml", PendulumXml("1e12")), "cartpole-swingup");
  const TaskInfo& info = GetTaskInfo("cartpole-swingup");
  Design blind = ParseDesign(R"(task: cartpole-swingup
name: blind
modes:
  dark:
    sensors: []
transitions: []
initial:
  - {mode: dark}
)",
                             "<test>");
  ApplyDefaults(&blind, info);
  BatchConfig config;
  config.num_envs = 3;
  BatchEnv env(stiff, info, blind, config);
  env.Reset();
  const std::vector<float> actions(3, 0.0f);
  std::string error;
  int steps = 0;
  while (error.empty() && steps < 50) {
    ++steps;
    error = ErrorOf([&] { env.Step(actions.data()); });
  }
  Forget();  // provoked on purpose
  const std::string prefix = "env 0, episode step " + std::to_string(steps) +
                             ": cartpole-swingup: unstable simulation at t = ";
  CHECK(error.substr(0, prefix.size()) == prefix);
}

}  // namespace
}  // namespace lemca
