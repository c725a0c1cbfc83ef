// the three rf-dmc runtimes: dimensions, resets, rewards (dm_control's, the paper's training
// variants), variables in the TaskInfo's order, and the RayScan sensor (analytic = mj_ray, the
// beam mixture, rigid attachment to the site).
#include "tasks/rf-dmc/rf_dmc_env.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/design/design_yaml.h"
#include "engine/design/validate.h"
#include "engine/sim/batch_env.h"
#include "jobs/run_config.h"
#include "jobs/synthesis.h"
#include "tasks/cartpole-swingup/cartpole_swingup_env.h"
#include "tasks/cup-catch/cup_catch_env.h"
#include "tasks/finger-spin/finger_spin_env.h"
#include "tasks/task_registry.h"
#include "tests/engine/sim/mujoco_warnings.h"
#include "tests/tasks/spec_builders.h"

namespace lemca {
namespace {

using testing::NoMujocoWarnings;
constexpr double kPi = std::numbers::pi;
const char* const kTasks[] = {"cartpole-swingup", "cup-catch", "finger-spin"};

mjData* Data(EnvInstance* env) { return static_cast<mj::MujocoInstance*>(env)->data; }

const rfdmc::RfDmcEnv& AsRf(const TaskEnv& task) {
  return dynamic_cast<const rfdmc::RfDmcEnv&>(task);
}

TEST_CASE_METHOD(NoMujocoWarnings, "rf-dmc runtimes: sizes of the paper and of the task info",
                 "[rfdmc]") {
  const int priv[] = {5, 10, 19};  // the paper's privileged state sizes
  const int act[] = {1, 2, 2};
  const double dt[] = {0.01, 0.02, 0.02};
  for (int k = 0; k < 3; ++k) {
    INFO(kTasks[k]);
    const auto task = MakeTaskEnv(kTasks[k]);
    const TaskInfo& info = GetTaskInfo(kTasks[k]);
    CHECK(task->name() == info.name());
    CHECK(task->priv_dim() == priv[k]);
    CHECK(task->act_dim() == act[k]);
    CHECK(info.horizon() == 1000);
    CHECK(info.variables().size() == std::vector<size_t>{4, 7, 5}[k]);
    CHECK(AsRf(*task).control_dt() == Approx(info.control_dt()));
    CHECK(info.control_dt() == Approx(dt[k]));
    CHECK(AsRf(*task).caster().analytic());
  }
}

TEST_CASE_METHOD(NoMujocoWarnings, "cartpole-swingup: dm_control's reward, reset and variables",
                 "[rfdmc]") {
  const cartpole::CartpoleSwingupEnv task(TaskDir("cartpole-swingup"));
  auto env = task.NewInstance();
  mjData* d = Data(env.get());
  // upright, centred, still, no force: every factor is 1.
  mju_zero(d->qpos, 2);
  mju_zero(d->qvel, 2);
  CHECK(task.Reward(d, 0.0) == Approx(1.0));
  // hanging at x = 2 with thetadot = 5 and u = 1: 0 * ... = 0; and a mid case by hand.
  d->qpos[1] = kPi / 2;
  d->qpos[0] = 2.0;
  d->qvel[1] = 5.0;
  const double centered = (1 + 0.1) / 2, velocity = (1 + 0.1) / 2, control = (4 + 0.0) / 5;
  CHECK(task.Reward(d, 1.0) == Approx(0.5 * centered * control * velocity));

  // evaluation resets hang down; training starts half of them roughly upright.
  Rng rng(11, 0);
  int upright = 0;
  double vars[4];
  for (int n = 0; n < 400; ++n) {
    task.Reset(env.get(), &rng, false);
    task.Variables(*env, vars);
    CHECK(std::abs(std::abs(vars[2]) - kPi) < 0.06);
    CHECK(std::abs(vars[0]) < 0.06);
    task.Reset(env.get(), &rng, true);
    task.Variables(*env, vars);
    if (std::abs(vars[2]) < 0.035) ++upright;
  }
  CHECK(upright > 160);
  CHECK(upright < 240);

  // variables in the info's order: cart_pos cart_vel pole_angle pole_angvel.
  d->qpos[0] = 0.3;
  d->qpos[1] = 2 * kPi + 0.25;
  d->qvel[0] = -1.5;
  d->qvel[1] = 4.0;
  task.Variables(*env, vars);
  CHECK(vars[0] == Approx(0.3));
  CHECK(vars[1] == Approx(-1.5));
  CHECK(vars[2] == Approx(0.25));
  CHECK(vars[3] == Approx(4.0));
  float priv[5];
  task.Privileged(*env, priv);
  CHECK(priv[1] == Approx(std::cos(0.25)));
  CHECK(priv[2] == Approx(std::sin(0.25)));
}

// a hand-written controller in the same dynamics: energy pumping from hanging, then a
// discrete LQR about upright from a finite-difference linearisation of the task's own step.
// It bounds what the model allows (dm_control-level swing-up agents reach 850-880) apart from
// what MSC-PPO finds, and catches a model whose force, masses or limits make that unreachable.
class HandSwingUp {
 public:
  explicit HandSwingUp(const cartpole::CartpoleSwingupEnv& task) : task_(task) {
    const mjModel* m = task.model();
    const int pole = mj_name2id(m, mjOBJ_BODY, "pole_1");
    const double mass = m->body_mass[pole], lc = m->body_ipos[3 * pole + 2];
    inertia_ = m->body_inertia[3 * pole + 1] + mass * lc * lc;  // kg m^2 about the hinge
    mgl_ = mass * -m->opt.gravity[2] * lc;                      // N m
    Linearise();
  }

  // action in [-1, 1] for state (x, θ from upright, xdot, θdot).
  float Act(const double s[4]) const {
    if (std::cos(s[1]) > std::cos(0.6)) {
      double u = 0.0;
      for (int i = 0; i < 4; ++i) u -= gain_[i] * s[i];
      return static_cast<float>(std::clamp(u, -1.0, 1.0));
    }
    // dE/dt from the cart ∝ b cos θ θdot u: push with the sign that adds energy up to E = 0.
    const double energy = 0.5 * inertia_ * s[3] * s[3] + mgl_ * (std::cos(s[1]) - 1.0);
    const double push = b_sign_ * std::cos(s[1]) * s[3] > 0.0 ? 1.0 : -1.0;
    const double pump = energy < 0.0 ? push : -push;
    const double u = 0.9 * pump - 0.4 * s[0] - 0.2 * s[2];
    return static_cast<float>(std::clamp(u, -1.0, 1.0));
  }

 private:
  // state after one control step from (x, θ, xdot, θdot) under u.
  void StepFrom(const double s[4], double u, double out[4]) const {
    auto env = task_.NewInstance();
    mjData* d = Data(env.get());
    d->qpos[0] = s[0];
    d->qpos[1] = s[1];
    d->qvel[0] = s[2];
    d->qvel[1] = s[3];
    Rng rng(0, 0);
    const float a = static_cast<float>(u);
    task_.Step(env.get(), &a, &rng);
    out[0] = d->qpos[0];
    out[1] = d->qpos[1];
    out[2] = d->qvel[0];
    out[3] = d->qvel[1];
  }

  void Linearise() {
    const double eps = 1e-6, zero[4] = {0, 0, 0, 0};
    Eigen::Matrix4d a;
    Eigen::Vector4d b;
    double plus[4], minus[4];
    for (int j = 0; j < 4; ++j) {
      double sp[4] = {0, 0, 0, 0}, sm[4] = {0, 0, 0, 0};
      sp[j] = eps;
      sm[j] = -eps;
      StepFrom(sp, 0.0, plus);
      StepFrom(sm, 0.0, minus);
      for (int i = 0; i < 4; ++i) a(i, j) = (plus[i] - minus[i]) / (2 * eps);
    }
    StepFrom(zero, eps, plus);
    StepFrom(zero, -eps, minus);
    for (int i = 0; i < 4; ++i) b(i) = (plus[i] - minus[i]) / (2 * eps);
    b_sign_ = b(3) > 0 ? 1.0 : -1.0;
    // discrete Riccati by fixed-point iteration.
    const Eigen::Vector4d q_diag(1.0, 20.0, 0.1, 0.5);
    const Eigen::Matrix4d q = q_diag.asDiagonal();
    const double r = 1.0;
    Eigen::Matrix4d p = q;
    Eigen::RowVector4d k;
    for (int it = 0; it < 5000; ++it) {
      k = (b.transpose() * p * a) / (r + b.dot(p * b));
      p = q + a.transpose() * p * (a - b * k);
    }
    for (int i = 0; i < 4; ++i) gain_[i] = k(i);
  }

  const cartpole::CartpoleSwingupEnv& task_;
  double inertia_, mgl_, b_sign_ = 1.0;
  double gain_[4];
};

TEST_CASE_METHOD(NoMujocoWarnings,
                 "cartpole-swingup: a hand-written swing-up reaches dm_control-level return",
                 "[rfdmc]") {
  const cartpole::CartpoleSwingupEnv task(TaskDir("cartpole-swingup"));
  const HandSwingUp controller(task);
  auto env = task.NewInstance();
  Rng rng(3, 0);
  double total = 0.0;
  const int episodes = 20;
  for (int e = 0; e < episodes; ++e) {
    task.Reset(env.get(), &rng, false);
    double ret = 0.0, vars[4];
    int first_up = -1;
    for (int t = 0; t < 1000; ++t) {
      task.Variables(*env, vars);
      const double s[4] = {vars[0], vars[2], vars[1], vars[3]};
      if (first_up < 0 && std::cos(s[1]) > std::cos(0.2)) first_up = t;
      const float a = controller.Act(s);
      ret += task.Step(env.get(), &a, &rng).reward;
    }
    // up within 2.5 s of the 10 s episode, then balanced at the centre.
    CHECK(first_up > 0);
    CHECK(first_up < 250);
    CHECK(std::abs(vars[0]) < 0.01);
    total += ret;
  }
  // measured 859.7 (the first reaches the top after about 215 steps); the MSC-PPO oracle at
  // `cpu` reaches 782 (tasks/cartpole-swingup/README.md).
  CHECK(total / episodes > 850.0);
}

TEST_CASE_METHOD(NoMujocoWarnings, "cup-catch: the ball starts free and is caught in the target",
                 "[rfdmc]") {
  const cup::CupCatchEnv task(TaskDir("cup-catch"));
  auto env = task.NewInstance();
  mjData* d = Data(env.get());
  Rng rng(5, 0);
  for (int n = 0; n < 200; ++n) {
    task.Reset(env.get(), &rng, n % 2 == 0);
    CHECK(d->ncon == 0);
    CHECK(d->qpos[0] == 0.0);
    CHECK(d->qpos[1] == 0.0);
    CHECK(std::abs(d->qpos[2]) <= 0.2);
    CHECK(d->qpos[3] >= 0.2);
    CHECK(d->qpos[3] <= 0.5);
  }
  // the ball at the target point (cup frame (0, -0.05), world (0, 0.55); its body sits at
  // z = 0.2) is caught; 0.03 m off in x is not (0.05 - 0.025 = 0.025).
  mj_resetData(task.model(), d);
  d->qpos[3] = 0.35;
  task.Forward(static_cast<mj::MujocoInstance*>(env.get()));
  CHECK(task.InTarget(d));
  double vars[7];
  task.Variables(*env, vars);
  CHECK(vars[0] == Approx(0.0).margin(1e-12));
  CHECK(vars[1] == Approx(0.0).margin(1e-12));
  d->qpos[2] = 0.03;
  task.Forward(static_cast<mj::MujocoInstance*>(env.get()));
  CHECK(!task.InTarget(d));
  task.Variables(*env, vars);
  CHECK(vars[0] == Approx(-0.03));  // target - ball
  CHECK(vars[2] == Approx(0.03));
}

TEST_CASE_METHOD(NoMujocoWarnings, "cup-catch: the 0.3 m string holds the falling ball",
                 "[rfdmc]") {
  const cup::CupCatchEnv task(TaskDir("cup-catch"));
  auto env = task.NewInstance();
  mjData* d = Data(env.get());
  const mjModel* m = task.model();
  const int cup_site = mj_name2id(m, mjOBJ_SITE, "cup");
  const int ball_site = mj_name2id(m, mjOBJ_SITE, "ball");
  Rng rng(8, 0);
  const float still[2] = {0.0f, 0.0f};
  for (int episode = 0; episode < 4; ++episode) {
    task.Reset(env.get(), &rng, false);
    double longest = 0.0;
    for (int t = 0; t < 150; ++t) {
      task.Step(env.get(), still, &rng);
      double gap[3];
      mju_sub3(gap, d->site_xpos + 3 * ball_site, d->site_xpos + 3 * cup_site);
      longest = std::max(longest, mju_norm3(gap));
    }
    // the ball dropped until the string went taut; the limit is soft (MuJoCo's default solref,
    // as in dm_control) and stretches by up to ~2 cm at the jerk, never more.
    CHECK(longest > 0.29);
    CHECK(longest < 0.325);
  }
}

TEST_CASE_METHOD(NoMujocoWarnings, "finger-spin: binary reward at evaluation, dense in training",
                 "[rfdmc]") {
  const finger::FingerSpinEnv task(TaskDir("finger-spin"));
  auto env = task.NewInstance();
  auto* inst = static_cast<mj::MujocoInstance*>(env.get());
  Rng rng(9, 0);
  for (int n = 0; n < 100; ++n) {
    task.Reset(env.get(), &rng, true);
    CHECK(inst->data->ncon == 0);
    CHECK(std::abs(inst->data->qpos[0]) <= 110 * kPi / 180);
  }
  const int hinge = task.model()->jnt_dofadr[mj_name2id(task.model(), mjOBJ_JOINT, "hinge")];
  // training saturates at 18 rad/s, 20 % above the target; evaluation is the binary 15.
  const double omegas[] = {-19.0, -18.0, -15.0, -9.0, 3.0};
  const double train[] = {1.0, 1.0, 15.0 / 18.0, 0.5, 0.0};
  const double eval[] = {1.0, 1.0, 1.0, 0.0, 0.0};
  for (int k = 0; k < 5; ++k) {
    inst->data->qvel[hinge] = omegas[k];
    inst->training = true;
    CHECK(task.Reward(*inst) == Approx(train[k]));
    inst->training = false;
    CHECK(task.Reward(*inst) == Approx(eval[k]));
  }
  double vars[5];
  task.Variables(*env, vars);
  CHECK(vars[1] == 3.0);  // hinge_angvel
  CHECK(vars[2] > 0.0);
  CHECK(vars[2] < 0.8);
}

TEST_CASE_METHOD(NoMujocoWarnings, "finger-spin: strikes of the finger turn the spinner",
                 "[rfdmc]") {
  // the spinner starts at rest and only contact can turn it (no gravity, no actuator).
  const finger::FingerSpinEnv task(TaskDir("finger-spin"));
  auto env = task.NewInstance();
  auto* inst = static_cast<mj::MujocoInstance*>(env.get());
  const int hinge = task.model()->jnt_dofadr[mj_name2id(task.model(), mjOBJ_JOINT, "hinge")];
  Rng rng(17, 0);
  float action[2] = {0.0f, 0.0f};
  double fastest = 0.0;
  int touching = 0;
  for (int episode = 0; episode < 3; ++episode) {
    task.Reset(env.get(), &rng, false);
    for (int t = 0; t < 300; ++t) {
      if (t % 15 == 0) {
        for (float& a : action) a = rng.Uniform() < 0.5 ? -1.0f : 1.0f;
      }
      task.Step(env.get(), action, &rng);
      fastest = std::max(fastest, std::abs(inst->data->qvel[hinge]));
      touching += inst->data->ncon > 0;
    }
  }
  INFO("fastest " << fastest << " rad/s, " << touching << " steps in contact");
  CHECK(touching > 0);
  CHECK(fastest > 1.0);
}

TEST_CASE_METHOD(NoMujocoWarnings, "RayScan: the analytic cast equals mj_ray on random states",
                 "[rfdmc]") {
  for (const char* name : kTasks) {
    INFO(name);
    const auto task = MakeTaskEnv(name);
    const auto& rf = AsRf(*task);
    const auto analytic =
        rf.MakeRayScan(rfdmc::kRayScanGrades[0], 360, 0.1, rfdmc::RayMethod::kAnalytic);
    const auto ray = rf.MakeRayScan(rfdmc::kRayScanGrades[0], 360, 0.1, rfdmc::RayMethod::kMujoco);
    auto env = task->NewInstance();
    auto* inst = static_cast<mj::MujocoInstance*>(env.get());
    Rng rng(21, 0);
    std::vector<float> action(task->act_dim());
    std::vector<double> a(360), b(360);
    double worst = 0.0;
    for (int state = 0; state < 40; ++state) {
      task->Reset(env.get(), &rng, state % 2 == 0);
      for (int t = 0; t < 25; ++t) {
        for (float& u : action) u = static_cast<float>(rng.Uniform(-1.0, 1.0));
        task->Step(env.get(), action.data(), &rng);
      }
      analytic->TrueRanges(*inst, a.data());
      ray->TrueRanges(*inst, b.data());
      for (int k = 0; k < 360; ++k) {
        worst = std::max(worst, std::abs(a[k] - b[k]));
        CHECK(a[k] > 0.0);
        CHECK(a[k] < rfdmc::kZMax);  // the enclosure closes every direction
      }
    }
    CHECK(worst < 1e-9);
  }
}

TEST_CASE_METHOD(NoMujocoWarnings, "RayScan: rays are rigidly attached to the pole tip",
                 "[rfdmc]") {
  const cartpole::CartpoleSwingupEnv task(TaskDir("cartpole-swingup"));
  auto env = task.NewInstance();
  auto* inst = static_cast<mj::MujocoInstance*>(env.get());
  // ray 1 of 4 points along the site's +z: up the pole.
  const auto scan = task.MakeRayScan(rfdmc::kRayScanGrades[0], 4, 0.0, rfdmc::RayMethod::kAuto);
  double ranges[4];
  mj_resetData(task.model(), inst->data);
  task.Forward(inst);  // upright: tip at z = 2, ceiling at 2.5
  scan->TrueRanges(*inst, ranges);
  CHECK(ranges[1] == Approx(0.5));
  CHECK(ranges[0] + ranges[2] == Approx(6.0));  // the walls at x = -3 and 3
  CHECK(ranges[3] == Approx(0.9));              // down the pole, unseen, to the cart's top
  inst->data->qpos[1] = kPi;                    // hanging: tip at z = 0, +z now points down
  task.Forward(inst);
  scan->TrueRanges(*inst, ranges);
  CHECK(ranges[1] == Approx(0.05));  // the floor's inner face at z = -0.05
  CHECK(ranges[3] == Approx(0.9));   // up the pole to the cart's bottom at z = 0.9
}

TEST_CASE_METHOD(NoMujocoWarnings, "RayScan: the rays see the other bodies, never the site's own",
                 "[rfdmc]") {
  // a ray aimed at the centre of the body to watch (inside its geoms) hits at most that far.
  const std::pair<const char*, const char*> watched[] = {
      {"cartpole-swingup", "cart"}, {"cup-catch", "ball"}, {"finger-spin", "spinner"}};
  for (const auto& [name, body] : watched) {
    INFO(name);
    const auto task = MakeTaskEnv(name);
    const auto& rf = AsRf(*task);
    const int id = rf.compiled().Id(mjOBJ_BODY, body);
    auto env = task->NewInstance();
    auto* inst = static_cast<mj::MujocoInstance*>(env.get());
    Rng rng(5, 0);
    std::vector<float> action(task->act_dim());
    for (int state = 0; state < 30; ++state) {
      task->Reset(env.get(), &rng, true);
      for (int t = 0; t < 10; ++t) {
        for (float& u : action) u = static_cast<float>(rng.Uniform(-1.0, 1.0));
        task->Step(env.get(), action.data(), &rng);
      }
      // the body's centre in the site frame's x-z plane (every task is planar in y = 0).
      const mjData* d = inst->data;
      const double* p = d->site_xpos + 3 * rf.rangefinder_site();
      const double* r = d->site_xmat + 9 * rf.rangefinder_site();
      const double* c = d->xpos + 3 * id;
      const double w[3] = {c[0] - p[0], c[1] - p[1], c[2] - p[2]};
      const double lx = r[0] * w[0] + r[3] * w[1] + r[6] * w[2];
      const double lz = r[2] * w[0] + r[5] * w[1] + r[8] * w[2];
      const auto scan =
          rf.MakeRayScan(rfdmc::kRayScanGrades[0], 1, std::atan2(lz, lx), rfdmc::RayMethod::kAuto);
      double range;
      scan->TrueRanges(*inst, &range);
      // the enclosure lies beyond the body, so only a hit on the body (or one in front of it)
      // comes this near; a ray starting inside the body (a ball in the cup) exits it at once.
      const double dist = std::hypot(lx, lz);
      CHECK(range > 0.0);
      CHECK((range <= dist + 1e-9 || dist < 0.05));
    }
  }

  // the cup's own walls (0.042 m from its centre) are not seen: level rays reach the enclosure.
  const cup::CupCatchEnv cup(TaskDir("cup-catch"));
  auto env = cup.NewInstance();
  auto* inst = static_cast<mj::MujocoInstance*>(env.get());
  mj_resetData(cup.model(), inst->data);
  cup.Forward(inst);  // cup centre at (0, 0.55), ball centre at (0, 0.2)
  const auto scan = cup.MakeRayScan(rfdmc::kRayScanGrades[0], 4, 0.0, rfdmc::RayMethod::kAuto);
  double ranges[4];
  scan->TrueRanges(*inst, ranges);
  CHECK(ranges[0] == Approx(1.0));    // the wall at x = 1
  CHECK(ranges[1] == Approx(1.05));   // the ceiling at z = 1.6
  CHECK(ranges[2] == Approx(1.0));    // the wall at x = -1
  CHECK(ranges[3] == Approx(0.325));  // the ball's top at z = 0.225
}

TEST_CASE_METHOD(NoMujocoWarnings, "rf-dmc: a model without an enclosure is refused by name",
                 "[rfdmc]") {
  // cup-catch's model with its walls, floor and ceiling taken out of geom group 3.
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "lemca-cup-no-walls";
  fs::create_directories(dir);
  std::string xml = ReadFile(fs::path(TaskDir("cup-catch")) / "model.xml");
  const std::string group = "group=\"3\"";
  REQUIRE(xml.find(group) != std::string::npos);
  xml.replace(xml.find(group), group.size(), "group=\"2\"");
  std::ofstream(dir / "model.xml") << xml;
  CHECK_THROWS_WITH(cup::CupCatchEnv(dir), Catch::Contains((dir / "model.xml").string()) &&
                                               Catch::Contains("no enclosure") &&
                                               Catch::Contains("group 3"));
}

TEST_CASE("RayScan: the beam mixture of each grade, quantised and normalised", "[rfdmc]") {
  Rng rng(4, 0);
  const double z_true = 2.5;
  for (const rfdmc::RayScanGrade& grade : rfdmc::kRayScanGrades) {
    INFO(grade.name);
    const int n = 20000;
    int at_max = 0, near_hit = 0;
    for (int k = 0; k < n; ++k) {
      const double z = rfdmc::SampleBeam(grade, z_true, &rng);
      REQUIRE(z >= 0.0);
      REQUIRE(z <= 1.0);
      const double steps = z * rfdmc::kZMax / rfdmc::kZRes;
      REQUIRE(std::abs(steps - std::round(steps)) < 1e-6);
      if (z == 1.0) ++at_max;
      if (std::abs(z * rfdmc::kZMax - z_true) < 3 * grade.sigma_hit + rfdmc::kZRes) ++near_hit;
    }
    // within 3 sigma: c_hit * 0.997 of the hits plus the uniform draws that land there.
    const double window = 6 * grade.sigma_hit / (rfdmc::kZMax - rfdmc::kZMin);
    CHECK(near_hit / double(n) == Approx(grade.c_hit * 0.997 + grade.c_rand * window).margin(0.01));
    CHECK(at_max / double(n) == Approx(grade.c_max).margin(0.006));
  }
}

TEST_CASE_METHOD(NoMujocoWarnings, "RayScan: sensors from design entries, bad ones named",
                 "[rfdmc]") {
  const auto task = MakeTaskEnv("cup-catch");
  using testing::Sensor;
  const auto reader = task->MakeSensor(
      Sensor("RayScan", {{"nrays", 60}, {"offset", 0.1}, {"history", 4}}, {}, {{"quality", "C"}}));
  CHECK(reader->width() == 60);
  auto env = task->NewInstance();
  Rng rng(1, 0);
  task->Reset(env.get(), &rng, false);
  std::vector<float> out(60);
  reader->Read(*env, &rng, out.data());
  for (float v : out) {
    CHECK(v >= 0.0f);
    CHECK(v <= 1.0f);
  }
  CHECK_THROWS_WITH(task->MakeSensor(Sensor("RayScan", {{"nrays", 7}}, {}, {{"quality", "A"}})),
                    Catch::Contains("divisor of 360"));
  CHECK_THROWS_WITH(task->MakeSensor(Sensor("RayScan", {{"nrays", 4}}, {}, {{"quality", "G"}})),
                    Catch::Contains("quality"));
  CHECK_THROWS_WITH(task->MakeSensor(Sensor("GPS", {{"sigma_xy", 0.1}})),
                    Catch::Contains("no sensor type 'GPS'"));
}

TEST_CASE_METHOD(NoMujocoWarnings, "rf-dmc: a seed synthesizes and evaluates at the smoke budget",
                 "[rfdmc][synthesize][slow]") {
  // a two-mode cartpole design (swing-up scan, a cheaper one near upright) end to end.
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "rf-dmc-smoke";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path design = dir / "two_mode.yaml";
  std::ofstream(design) << R"(task: cartpole-swingup
name: two-mode
modes:
  swing:
    sensors: [{type: RayScan, quality: B, nrays: 12, history: 2}]
  balance:
    sensors: [{type: RayScan, quality: E, nrays: 4, offset: 0.3}]
transitions:
  - {from: swing, to: balance, when: "abs(pole_angle) < 0.5"}
  - {from: balance, to: swing, when: "abs(pole_angle) >= 0.5"}
initial:
  - {mode: balance, when: "abs(pole_angle) < 0.5"}
  - {mode: swing}
)";
  SynthesisOptions options;
  options.kind =
      jobs::CommandLineOptions("cartpole-swingup", YAML::Load("{budget: smoke}"), "test");
  options.quiet = true;
  jobs::SynthesizeDesign(design, options, dir / "run");
  CHECK(fs::exists(dir / "run" / "checkpoint.h5"));
  eval::EvaluationOptions eval;
  eval.episodes = 4;
  const io::MetricsSummary r = jobs::EvaluateDesign(dir / "run", eval);
  CHECK(r.episodes == 4);
  CHECK(r.J_mean >= 0.0);
  CHECK(r.J_mean <= 1000.0);
  REQUIRE(r.mode_occupancy.size() == 2);
  CHECK(r.mode_occupancy[0] + r.mode_occupancy[1] == Approx(1.0));
  // (B 15.39 + 0.5 log2 2) * 12 and E 2.44 * 4, weighted by occupancy.
  const double expect = r.mode_occupancy[0] * 15.89 * 12 + r.mode_occupancy[1] * 2.44 * 4;
  CHECK(r.R_per_step_mean == Approx(expect).epsilon(1e-4));
  fs::remove_all(dir);
}

TEST_CASE_METHOD(NoMujocoWarnings, "rf-dmc: every seed monolith runs in the batch engine",
                 "[rfdmc]") {
  namespace fs = std::filesystem;
  for (const char* name : kTasks) {
    const auto task = MakeTaskEnv(name);
    const TaskInfo& info = GetTaskInfo(name);
    int seeds = 0;
    for (const auto& entry : fs::directory_iterator(fs::path(TaskDir(name)) / "seeds")) {
      INFO(entry.path().string());
      Design design = LoadDesignFile(entry.path());
      ApplyDefaults(&design, info);
      BatchConfig config;
      config.num_envs = 2;
      BatchEnv env(*task, info, design, config);
      env.Reset();
      const std::vector<float> actions(2 * env.act_dim(), 0.5f);
      for (int t = 0; t < 3; ++t) env.Step(actions.data());
      // n rays x h readings, each a range normalised into [0, 1].
      CHECK(env.obs_dim() == static_cast<int>(design.modes[0].sensors[0].numbers.at("nrays") *
                                              design.modes[0].sensors[0].numbers.at("history")));
      const auto [lo, hi] = std::minmax_element(env.obs().begin(), env.obs().end());
      CHECK(*lo >= 0.0f);
      CHECK(*hi <= 1.0f);
      ++seeds;
    }
    CHECK(seeds == 11);
  }
}

TEST_CASE("rf-dmc: run configs carry the paper's targets and load", "[rfdmc]") {
  const double targets[] = {650, 700, 750};
  for (int k = 0; k < 3; ++k) {
    INFO(kTasks[k]);
    const jobs::RunConfig config =
        jobs::LoadRunConfig(std::filesystem::path(TaskDir(kTasks[k])) / "runs" / "default.yaml");
    CHECK(config.task == kTasks[k]);
    CHECK(config.target == targets[k]);
    CHECK(config.cost_structure == "RayScan");
    CHECK(jobs::SynthesizerSetting(config, "budget") == "cpu");
    CHECK(config.generations == 10);
  }
}

}  // namespace
}  // namespace lemca
