// The task registry: stable names, lookups, the "did you mean" error, task folders.
#include "tasks/task_registry.h"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>

#include "engine/core/check.h"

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
