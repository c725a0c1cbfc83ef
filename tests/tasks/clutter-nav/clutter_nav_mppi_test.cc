// clutter-nav driven by MPPI (engine/planners through tasks/clutter-nav): episodes reach the
// goal, results do not depend on the thread count, the mppi synthesizer writes and reloads
// controller.yaml and names bad planner fields, and the success / cpt90 metrics.
#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <regex>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/design/design_yaml.h"
#include "engine/design/validate.h"
#include "engine/planners/mppi_controller.h"
#include "engine/planners/mppi_synthesizer.h"
#include "jobs/synthesis.h"
#include "tasks/clutter-nav/clutter_nav_env.h"
#include "tasks/clutter-nav/clutter_nav_eval.h"
#include "tasks/task_registry.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using namespace lemca;

namespace {

constexpr const char* kMonolith = R"(task: clutter-nav
name: test-monolith
modes:
  only:
    sensors:
      - {type: Radar, R0: 10, max_range: 10, fov: 6.283185307179586}
    planner: {n_samples: 256, n_iters: 2, horizon: 2, period: 2}
)";

constexpr const char* kTwoModes = R"(task: clutter-nav
name: test-two-modes
modes:
  far:
    sensors:
      - {type: Radar, R0: 8, max_range: 10, fov: 2.0944}
    planner: {n_samples: 256, n_iters: 1, horizon: 3, period: 4}
  near:
    sensors:
      - {type: Radar, R0: 10, max_range: 10, fov: 6.283185307179586}
    planner: {n_samples: 256, n_iters: 2, horizon: 2, period: 1}
transitions:
  - {from: far, to: near, when: "goal_dist < 6 || min_range < 3"}
  - {from: near, to: far, when: "goal_dist >= 6 && min_range >= 4"}
initial:
  - {mode: far}
)";

Design Load(const std::string& text, const std::string& path = "test.yaml") {
  Design d = ParseDesign(text, path);
  const TaskInfo& info = GetTaskInfo("clutter-nav");
  const auto problems = ValidateDesign(d, info);
  if (!problems.empty()) throw Error(problems.front().ToString());
  ApplyDefaults(&d, info);
  return d;
}

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("lemca_nav_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct Run {
  std::vector<nav::NavEpisode> episodes;
  std::vector<nav::NavTrace> traces;
  int64_t rollout_steps = 0;
};

Run Episodes(const nav::ClutterNavEnv& task, const Design& design, int envs, uint64_t seed,
             int chunk = 64) {
  const TaskInfo& info = GetTaskInfo("clutter-nav");
  BatchConfig config;
  config.num_envs = envs;
  config.seed = seed;
  config.training = false;
  config.chunk_size = chunk;
  BatchEnv env(task, info, design, config);
  planners::MppiController controller(task, design, planners::DesignSettings(info, design), seed);
  Run run;
  run.episodes = nav::RunNavEpisodes(&env, &controller, &run.traces);
  run.rollout_steps = controller.rollout_steps();
  return run;
}

}  // namespace

TEST_CASE("mppi drives the nav robot to its goal in an open world", "[tasks][nav][mppi]") {
  nav::WorldConfig open;
  open.static_min = open.static_max = 0;
  open.dynamic_min = open.dynamic_max = 0;
  const nav::ClutterNavEnv task(open);
  const Run run = Episodes(task, Load(kMonolith), 8, 3);
  const nav::NavMetrics m = nav::Summarize(run.episodes);
  CHECK(m.success_rate == 1.0);
  // 10-15 m at 3-4 m/s, turning first; now and then it circles the goal for a while (lambda =
  // 10 is wide against the cost spread within a metre of it).
  std::vector<int> steps;
  for (const nav::NavEpisode& e : run.episodes) steps.push_back(e.steps);
  std::sort(steps.begin(), steps.end());
  CHECK(steps[steps.size() / 2] < 130);
  for (const nav::NavEpisode& e : run.episodes) {
    CHECK(e.collision_steps == 0);
    CHECK(e.closest_goal_dist <= e.final_goal_dist);
    CHECK(e.closest_goal_dist <= 0.25);
    CHECK(e.cost / e.steps ==
          Approx(GetTaskInfo("clutter-nav").ModeCost(Load(kMonolith).modes[0], "Default")));
  }
  CHECK(run.traces[0].pose.size() == 3 * size_t(run.episodes[0].steps));
  CHECK(run.rollout_steps > 0);
}

TEST_CASE("nav episodes under mppi do not depend on the thread count", "[tasks][nav][mppi]") {
  const nav::ClutterNavEnv task;
  const Design design = Load(kTwoModes);
  Run one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = Episodes(task, design, 6, 17, 64);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = Episodes(task, design, 6, 17, 1);
  }
  REQUIRE(one.episodes.size() == two.episodes.size());
  for (size_t e = 0; e < one.episodes.size(); ++e) {
    CHECK(one.episodes[e].steps == two.episodes[e].steps);
    CHECK(one.episodes[e].collision_steps == two.episodes[e].collision_steps);
    CHECK(one.episodes[e].success == two.episodes[e].success);
    CHECK(one.traces[e].commands == two.traces[e].commands);
    CHECK(one.traces[e].modes == two.traces[e].modes);
  }
  CHECK(one.rollout_steps == two.rollout_steps);
  // both modes are visited: the compass and the detections switch them.
  int near = 0, far = 0;
  for (const nav::NavTrace& t : one.traces) {
    for (int32_t m : t.modes) (m == 1 ? near : far)++;
  }
  CHECK(near > 0);
  CHECK(far > 0);
  // another seed gives other worlds.
  const Run other = Episodes(task, design, 6, 18);
  CHECK(other.traces[0].pose != one.traces[0].pose);
}

TEST_CASE("the mppi synthesizer writes controller.yaml and loads it back", "[tasks][nav][mppi]") {
  const nav::ClutterNavEnv task;
  const TaskHandle handle{&GetTaskInfo("clutter-nav"), &task, TaskDir("clutter-nav")};
  const planners::MppiSynthesizer synth;
  CHECK(synth.kind() == "mppi");
  CHECK(synth.outputs() == std::vector<std::string>{"controller.yaml"});
  const fs::path dir = TempDir("synth");
  const Design design = Load(kTwoModes);
  SynthesisOptions options;
  options.seed = 42;
  synth.Synthesize(handle, design, options, dir);
  REQUIRE(fs::exists(dir / "controller.yaml"));
  CHECK_FALSE(fs::exists(dir / "design.yaml"));  // only its outputs(): the caller writes it
  const LoadedController loaded = synth.Load(handle, design, dir);
  const auto* mppi = dynamic_cast<const planners::MppiController*>(loaded.controller.get());
  REQUIRE(mppi != nullptr);
  CHECK_FALSE(mppi->switches_modes());
  CHECK(mppi->seed() == 42);
  REQUIRE(mppi->settings().size() == 2);
  CHECK(mppi->settings()[0].n_samples == 256);
  CHECK(mppi->settings()[0].horizon == 3.0);
  CHECK(mppi->settings()[0].period == 4);
  CHECK(mppi->settings()[1].n_iters == 2);

  // a controller.yaml that no longer matches design.yaml, a foreign file, a missing one.
  std::string text = ReadFile(dir / "controller.yaml");
  const std::string changed = std::regex_replace(text, std::regex("period: 4"), "period: 5");
  WriteFileAtomic(dir / "controller.yaml", changed);
  CHECK_THROWS_WITH(synth.Load(handle, design, dir),
                    Contains("controller.yaml:") && Contains("differs from mode 'far'"));
  WriteFileAtomic(dir / "controller.yaml", "format: something-else\n");
  CHECK_THROWS_WITH(synth.Load(handle, design, dir), Contains("controller.yaml"));
  fs::remove(dir / "controller.yaml");
  CHECK_THROWS_WITH(synth.Load(handle, design, dir), Contains("missing"));
  fs::remove_all(dir);
}

TEST_CASE("planner parameters out of domain or missing are named before anything is synthesized",
          "[tasks][nav][mppi]") {
  const fs::path dir = TempDir("bad");
  // the design is validated once, where a design file is synthesized (jobs/synthesis.h); the
  // synthesizer is handed a valid design.
  const auto synthesize = [&](const std::string& from, const std::string& to) {
    std::string text = kMonolith;
    text.replace(text.find(from), from.size(), to);
    WriteFileAtomic(dir / "bad.yaml", text);
    jobs::SynthesizeDesign(dir / "bad.yaml", {}, dir / "out");
  };
  CHECK_THROWS_WITH(synthesize("n_samples: 256", "n_samples: 300"),
                    Contains("bad.yaml:7:") && Contains("'n_samples'") && Contains("256"));
  CHECK_THROWS_WITH(synthesize("n_iters: 2", "n_iters: 9"),
                    Contains("bad.yaml:7:") && Contains("'n_iters'"));
  CHECK_THROWS_WITH(synthesize("horizon: 2", "horizon: 0.5"), Contains("'horizon'"));
  CHECK_THROWS_WITH(synthesize("n_samples: 256", "n_samples: 0"),
                    Contains("bad.yaml:7:") && Contains("'n_samples'"));
  CHECK_THROWS_WITH(synthesize("horizon: 2", "horizon: 0"),
                    Contains("bad.yaml:7:") && Contains("'horizon'"));
  CHECK_THROWS_WITH(synthesize("period: 2", "period: 1.5"),
                    Contains("'period'") && Contains("integer"));
  CHECK_THROWS_WITH(synthesize(", period: 2", ""), Contains("missing required parameter 'period'"));
  CHECK_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST_CASE("an mppi controller built with zero samples or horizon is refused",
          "[tasks][nav][mppi]") {
  const nav::ClutterNavEnv task;
  const Design design = Load(kMonolith);
  for (const planners::MppiSettings& s :
       {planners::MppiSettings{0, 1, 2.0, 1}, planners::MppiSettings{256, 1, 0.0, 1}}) {
    CHECK_THROWS_WITH(planners::MppiController(task, design, {s}, 1),
                      Contains("mode 'only'") && Contains("each must be positive"));
  }
}

TEST_CASE("nav metrics: success rate, cpt90 and 1/cpt90", "[tasks][nav][metrics]") {
  // numpy.percentile(range(10), 90) = 8.1
  CHECK(nav::Percentile90({0, 1, 2, 3, 4, 5, 6, 7, 8, 9}) == Approx(8.1));
  CHECK(nav::Percentile90({5}) == 5);
  CHECK(nav::Percentile90({}) == 0);
  std::vector<nav::NavEpisode> episodes;
  for (int i = 0; i < 10; ++i) {
    // collision rates 0, 0.01, ..., 0.09; successes 8 of 10.
    episodes.push_back({i < 8, 100, i, 100.0 * (i + 1)});
  }
  const nav::NavMetrics m = nav::Summarize(episodes);
  CHECK(m.episodes == 10);
  CHECK(m.success_rate == Approx(0.8));
  CHECK(m.cpt90 == Approx(0.081));
  CHECK(m.inv_cpt90 == Approx(1 / 0.081));
  CHECK(m.R_per_step_mean == Approx(5.5));
  CHECK(m.success_ci95_lo < 0.8);
  CHECK(m.success_ci95_hi > 0.8);
  CHECK(m.success_ci95_lo == Approx(0.490).margin(0.002));  // wilson, n = 10
  CHECK(m.Feasible(12.0));
  CHECK_FALSE(m.Feasible(13.0));
  // no collisions at all: 1/cpt90 is capped, not infinite.
  const nav::NavMetrics clean = nav::Summarize({{true, 50, 0, 1.0}});
  CHECK(clean.cpt90 == 0);
  CHECK(clean.inv_cpt90 == nav::kInvCpt90Cap);
}
