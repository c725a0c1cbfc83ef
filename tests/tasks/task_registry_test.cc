// The task registry: stable names, lookups, the "did you mean" error, task folders, and every
// registered runtime stepped through its episode ends.
#include "tasks/task_registry.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "engine/core/check.h"
#include "engine/core/rng.h"
#include "engine/design/validate.h"
#include "engine/sim/batch_env.h"

using Catch::Matchers::Contains;
using Catch::Matchers::Equals;

TEST_CASE("registry lists the five tasks in a stable order", "[tasks][registry]") {
  CHECK(lemca::TaskNames() == std::vector<std::string>{"point-to-disk", "cartpole-swingup",
                                                       "cup-catch", "finger-spin", "clutter-nav"});
  for (const std::string& name : lemca::TaskNames()) {
    const lemca::TaskInfo* info = lemca::FindTaskInfo(name);
    REQUIRE(info != nullptr);
    CHECK(info->name() == name);
    CHECK(&lemca::GetTaskInfo(name) == info);
    // every task prices a blind-free mode with its first (default) cost structure.
    CHECK_FALSE(info->cost_structures().empty());
    CHECK_FALSE(info->variables().empty());
    CHECK_FALSE(info->sensor_types().empty());
    CHECK_FALSE(info->CostModelText(info->cost_structures().front()).empty());
  }
  CHECK(lemca::FindTaskInfo("cartpole") == nullptr);
  CHECK(lemca::FindTaskInfo("") == nullptr);
}

TEST_CASE("an unknown task names the closest and every known task", "[tasks][registry]") {
  CHECK_THROWS_WITH(lemca::GetTaskInfo("point-to-dsk"),
                    Equals("unknown task 'point-to-dsk' (did you mean 'point-to-disk'?); known: "
                           "point-to-disk, cartpole-swingup, cup-catch, finger-spin, "
                           "clutter-nav"));
  CHECK_THROWS_WITH(lemca::GetTaskInfo("cup_catch"), Contains("did you mean 'cup-catch'?"));
  // nothing close: no suggestion, still the list.
  CHECK_THROWS_WITH(lemca::GetTaskInfo("humanoid-run"),
                    Equals("unknown task 'humanoid-run'; known: point-to-disk, cartpole-swingup, "
                           "cup-catch, finger-spin, clutter-nav"));
}

TEST_CASE("task folders live under the tasks dir, overridable by LEMCA_TASKS_DIR",
          "[tasks][registry]") {
  ::unsetenv("LEMCA_TASKS_DIR");
  const std::filesystem::path dir = lemca::TaskDir("cup-catch");
  CHECK(dir == std::filesystem::path(LEMCA_SOURCE_DIR) / "tasks" / "cup-catch");
  CHECK(std::filesystem::is_directory(dir / "seeds"));
  ::setenv("LEMCA_TASKS_DIR", "/tmp/lemca-tasks", 1);
  CHECK(lemca::TaskDir("clutter-nav") == "/tmp/lemca-tasks/clutter-nav");
  ::unsetenv("LEMCA_TASKS_DIR");
  // only registered names map to folders: no "../" escapes.
  CHECK_THROWS_AS(lemca::TaskDir("../etc"), lemca::Error);
}

TEST_CASE("every registered runtime steps its first seed design through episode ends",
          "[tasks][registry]") {
  std::vector<std::string> without_runtime;
  for (const std::string& name : lemca::TaskNames()) {
    INFO(name);
    const lemca::TaskEntry& entry = lemca::GetTask(name);
    CHECK((entry.synthesizer == lemca::kMscPpo || entry.synthesizer == lemca::kMppi));
    CHECK(entry.dir() == std::filesystem::path(lemca::TaskDir(name)));
    if (!entry.has_runtime()) {
      without_runtime.push_back(name);
      CHECK_THROWS_WITH(entry.MakeEnv(), Contains("has no simulation runtime yet"));
      continue;
    }
    const auto env = entry.MakeEnv();
    CHECK(env->name() == name);
    std::vector<std::filesystem::path> seeds;
    for (const auto& e : std::filesystem::directory_iterator(entry.dir() / "seeds")) {
      seeds.push_back(e.path());
    }
    std::sort(seeds.begin(), seeds.end());
    REQUIRE_FALSE(seeds.empty());
    const lemca::Design design = lemca::LoadAndValidate(
        seeds.front(),
        [](std::string_view n) -> const lemca::TaskInfo& { return lemca::GetTaskInfo(n); });
    lemca::BatchConfig config;
    config.num_envs = 4;
    config.seed = 11;
    lemca::BatchEnv batch(*env, *entry.info, design, config);
    batch.Reset();
    lemca::Rng rng(5);
    std::vector<float> actions(static_cast<size_t>(batch.num_envs()) * batch.act_dim());
    int ended = 0;
    for (int t = 0; t < batch.horizon() + 2; ++t) {
      for (float& a : actions) a = static_cast<float>(rng.Uniform(-1.0, 1.0));
      batch.Step(actions.data());
      for (int i = 0; i < batch.num_envs(); ++i) {
        ended += batch.terminated()[i] || batch.truncated()[i];
      }
      for (float v : batch.obs()) REQUIRE(std::isfinite(v));
      for (float v : batch.priv()) REQUIRE(std::isfinite(v));
    }
    CHECK(ended >= batch.num_envs());  // every env reached an episode end and went on
  }
  // every task has its runtime; an entry without one names the ones that are built.
  CHECK(without_runtime.empty());
  const lemca::TaskEntry bare{lemca::GetTask("point-to-disk").info, lemca::kMscPpo, nullptr};
  CHECK_THROWS_WITH(bare.MakeEnv(),
                    "task 'point-to-disk' has no simulation runtime yet (built: point-to-disk, "
                    "cartpole-swingup, cup-catch, finger-spin, clutter-nav)");
}
