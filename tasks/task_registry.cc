#include "tasks/task_registry.h"

#include <cstdlib>

#include "engine/core/check.h"
#include "engine/core/data_dirs.h"
#include "engine/core/spellcheck.h"
#include "tasks/cartpole-swingup/cartpole_swingup_env.h"
#include "tasks/cartpole-swingup/cartpole_swingup_info.h"
#include "tasks/clutter-nav/clutter_nav_env.h"
#include "tasks/clutter-nav/clutter_nav_info.h"
#include "tasks/cup-catch/cup_catch_env.h"
#include "tasks/cup-catch/cup_catch_info.h"
#include "tasks/finger-spin/finger_spin_env.h"
#include "tasks/finger-spin/finger_spin_info.h"
#include "tasks/point-to-disk/point_to_disk_env.h"
#include "tasks/point-to-disk/point_to_disk_info.h"

namespace lemca {
namespace {

namespace fs = std::filesystem;

// the static side of a task, built once and never freed (entries hand out raw pointers).
template <typename Info>
const TaskInfo* Static() {
  static const Info info;
  return &info;
}

// a runtime without a model file to read.
template <typename Env>
std::unique_ptr<TaskEnv> Runtime(const fs::path&) {
  return std::make_unique<Env>();
}

// a MuJoCo runtime: loads <task folder>/model.xml once, here.
template <typename Env>
std::unique_ptr<TaskEnv> MujocoRuntime(const fs::path& dir) {
  return std::make_unique<Env>(dir);
}

// every task, in the order of TaskNames(). One entry per task: its static side, the kind of
// controller its designs become, its runtime factory and its defaults for that kind's options.
const std::vector<TaskEntry>& Entries() {
  static const std::vector<TaskEntry> entries = {
      // the paper's setup: "the privileged critic and monitors operate on the polar state"; a
      // run may ask for observation monitors instead (`msc-ppo: {monitor_input: observation}`).
      {Static<PointToDiskInfo>(), kMscPpo, Runtime<p2d::PointToDiskEnv>,
       "{monitor_input: privileged}"},
      {Static<CartpoleSwingupInfo>(), kMscPpo, MujocoRuntime<cartpole::CartpoleSwingupEnv>},
      {Static<CupCatchInfo>(), kMscPpo, MujocoRuntime<cup::CupCatchEnv>},
      {Static<FingerSpinInfo>(), kMscPpo, MujocoRuntime<finger::FingerSpinEnv>},
      {Static<ClutterNavInfo>(), kMppi, Runtime<nav::ClutterNavEnv>},
  };
  return entries;
}

std::string BuiltRuntimes() {
  std::string list;
  for (const TaskEntry& e : Entries()) {
    if (e.has_runtime()) list += (list.empty() ? "" : ", ") + std::string(e.name());
  }
  return list;
}

}  // namespace

fs::path TaskEntry::dir() const {
  return DataDir("LEMCA_TASKS_DIR", "tasks") / std::string(name());
}

fs::path TaskEntry::budget_file(std::string_view budget) const {
  return dir() / "budgets" / (std::string(budget) + ".yaml");
}

fs::path TaskEntry::oracle_file() const { return dir() / "oracle.yaml"; }

fs::path TaskEntry::run_file(std::string_view run) const {
  return dir() / "runs" / (std::string(run) + ".yaml");
}

std::unique_ptr<TaskEnv> TaskEntry::MakeEnv() const {
  if (!has_runtime()) {
    throw Error("task '" + std::string(name()) +
                "' has no simulation runtime yet (built: " + BuiltRuntimes() + ")");
  }
  std::unique_ptr<TaskEnv> env = make_env(dir());
  LEMCA_CHECK(env->name() == name(), "runtime and static side of a task disagree on its name");
  return env;
}

const std::vector<std::string>& TaskNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const TaskEntry& e : Entries()) out.emplace_back(e.name());
    return out;
  }();
  return names;
}

const TaskEntry* FindTask(std::string_view name) {
  for (const TaskEntry& e : Entries()) {
    if (e.name() == name) return &e;
  }
  return nullptr;
}

const TaskEntry& GetTask(std::string_view name) {
  if (const TaskEntry* e = FindTask(name)) return *e;
  throw Error(UnknownName("task", name, TaskNames()));
}

const TaskInfo* FindTaskInfo(std::string_view name) {
  const TaskEntry* e = FindTask(name);
  return e != nullptr ? e->info : nullptr;
}

const TaskInfo& GetTaskInfo(std::string_view name) { return *GetTask(name).info; }

std::string TaskDir(std::string_view name) { return GetTask(name).dir().string(); }

std::unique_ptr<TaskEnv> MakeTaskEnv(std::string_view task) { return GetTask(task).MakeEnv(); }

TaskHandle TaskEntry::Handle(const TaskEnv* env) const {
  return {info, env, dir(), synthesizer_defaults};
}

TaskHandle HandleOf(const TaskEntry& entry, const TaskEnv& env) { return entry.Handle(&env); }

}  // namespace lemca
