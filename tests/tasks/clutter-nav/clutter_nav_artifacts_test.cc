// clutter-nav evaluation artifacts (tasks/clutter-nav/clutter_nav_artifacts.h): metrics.h5
// carries success_rate and inv_cpt90, rollouts.h5 every episode and the tracked obstacles,
// and scripts/plot_nav_episode.py draws a PNG per tracked episode from it.
#include "tasks/clutter-nav/clutter_nav_artifacts.h"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>

#include "engine/design/design_yaml.h"
#include "engine/design/validate.h"
#include "engine/io/artifacts.h"
#include "engine/planners/mppi_controller.h"
#include "engine/planners/mppi_synthesizer.h"
#include "jobs/synthesis.h"
#include "tasks/task_registry.h"

namespace fs = std::filesystem;
using namespace lemca;

TEST_CASE("nav evaluation writes metrics.h5 and a plottable rollouts.h5",
          "[tasks][nav][eval][slow]") {
  const TaskInfo& info = GetTaskInfo("clutter-nav");
  Design design =
      LoadDesignFile(fs::path(LEMCA_SOURCE_DIR) / "tasks/clutter-nav/seeds/q04_cost2.688.yaml");
  ApplyDefaults(&design, info);
  const nav::ClutterNavEnv task;
  planners::MppiController controller(task, design, planners::DesignSettings(info, design), 1);
  nav::NavEvalOptions options;
  options.episodes = 6;
  options.track = 2;
  options.seed = 5;
  const nav::NavEvaluation eval = nav::EvaluateNav(task, info, design, &controller, options);
  REQUIRE(eval.episodes.size() == 6);
  CHECK(eval.occupancy == std::vector<double>{1.0});

  const fs::path dir = fs::temp_directory_path() / ("lemca_nav_eval_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  nav::WriteNavArtifacts(dir, design, options, eval);
  const io::MetricsSummary m = io::ReadMetrics(dir / "metrics.h5");
  CHECK(m.task == "clutter-nav");
  CHECK(m.episodes == 6);
  REQUIRE(m.task_metrics.count("success_rate"));
  REQUIRE(m.task_metrics.count("inv_cpt90"));
  CHECK(m.task_metrics.at("success_rate") == eval.metrics.success_rate);
  CHECK(m.task_metrics.at("inv_cpt90") == eval.metrics.inv_cpt90);
  CHECK(m.R_per_step_mean == Approx(info.ModeCost(design.modes[0], "Default")));

  const io::h5::File file = io::h5::File::Open(dir / "rollouts.h5", nav::kNavRolloutsFormat);
  for (int i = 0; i < 6; ++i) {
    const io::h5::Group g = file.OpenGroup("/episode_" + std::to_string(i));
    const int64_t steps = g.GetInt("steps");
    CHECK(steps == eval.episodes[i].steps);
    io::h5::Dims shape;
    g.Read<float>("pose", &shape);
    CHECK(shape == io::h5::Dims{steps, 3});
    CHECK(g.Read<int32_t>("modes").size() == size_t(steps));
    CHECK(g.Read<uint8_t>("collided").size() == size_t(steps));
    int collided = 0;
    for (uint8_t c : g.Read<uint8_t>("collided")) collided += c;
    CHECK(collided == g.GetInt("collision_steps"));
    CHECK(g.Has("obstacles") == (i < 2));
  }

  // the plotting script draws the two tracked episodes.
  const std::string command = "/usr/bin/python3 " LEMCA_SOURCE_DIR "/scripts/plot_nav_episode.py " +
                              (dir / "rollouts.h5").string() + " " + (dir / "png").string() +
                              " > /dev/null";
  REQUIRE(std::system(command.c_str()) == 0);
  CHECK(fs::file_size(dir / "png/episode_0.png") > 10000);
  CHECK(fs::file_size(dir / "png/episode_1.png") > 10000);
  CHECK_FALSE(fs::exists(dir / "png/episode_2.png"));
  fs::remove_all(dir);
}

TEST_CASE("lemca synthesize and evaluate run a clutter-nav design", "[tasks][nav][eval][slow]") {
  const fs::path dir = fs::temp_directory_path() / ("lemca_nav_jobs_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  SynthesisOptions synth;
  jobs::SynthesizeDesign(fs::path(LEMCA_SOURCE_DIR) / "tasks/clutter-nav/seeds/q04_cost2.688.yaml",
                         synth, dir);
  REQUIRE(fs::exists(dir / "controller.yaml"));
  eval::EvaluationOptions options;
  options.episodes = 4;
  const io::MetricsSummary r = jobs::EvaluateDesign(dir, options);
  CHECK(r.episodes == 4);
  CHECK(r.R_per_step_mean == Approx(2.6875));
  const io::MetricsSummary m = io::ReadMetrics(dir / "metrics.h5");
  REQUIRE(m.task_metrics.count("success_rate"));
  CHECK(m.task_metrics.at("success_rate") == Approx(r.J_mean));  // reward 1 on success only
  REQUIRE(m.task_metrics.count("inv_cpt90"));
  // the plotting script reads the generic rollouts too (path, no obstacles).
  const std::string command = "/usr/bin/python3 " LEMCA_SOURCE_DIR "/scripts/plot_nav_episode.py " +
                              (dir / "rollouts.h5").string() + " " + (dir / "png").string() +
                              " 0 > /dev/null";
  REQUIRE(std::system(command.c_str()) == 0);
  CHECK(fs::file_size(dir / "png/episode_0.png") > 10000);
  fs::remove_all(dir);
}
