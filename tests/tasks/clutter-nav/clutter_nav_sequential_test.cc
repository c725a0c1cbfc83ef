// clutter-nav evaluations that stop early (engine/eval/sequential.h through eval::Evaluate):
// a clearly feasible design stops once its lower bounds clear the bars, a clearly infeasible
// one at its first look, and without a rule every episode runs.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "engine/design/design_yaml.h"
#include "engine/design/validate.h"
#include "engine/eval/evaluate.h"
#include "engine/planners/mppi_synthesizer.h"
#include "tasks/clutter-nav/clutter_nav_env.h"
#include "tasks/task_registry.h"

namespace fs = std::filesystem;
using namespace lemca;

namespace {

io::MetricsSummary EvaluateSeed(const nav::ClutterNavEnv& env, const std::string& seed_file,
                                const eval::EvaluationOptions& options, const std::string& name) {
  const TaskEntry& entry = GetTask("clutter-nav");
  const TaskHandle handle = HandleOf(entry, env);
  Design design =
      LoadDesignFile(fs::path(LEMCA_SOURCE_DIR) / "tasks/clutter-nav/seeds" / seed_file);
  ApplyDefaults(&design, *entry.info);
  const fs::path dir =
      fs::temp_directory_path() / ("lemca_nav_seq_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const planners::MppiSynthesizer synth;
  synth.Synthesize(handle, design, {}, dir);
  LoadedController controller = synth.Load(handle, design, dir);
  const io::MetricsSummary m = eval::Evaluate(handle, &controller, dir, options, std::nullopt);
  CHECK(io::ReadMetrics(dir / "metrics.h5").sequential == m.sequential);
  fs::remove_all(dir);
  return m;
}

}  // namespace

TEST_CASE("a nav evaluation stops once feasibility is settled", "[tasks][nav][eval]") {
  eval::EvaluationOptions options;
  options.episodes = 200;
  options.seed = 3;
  options.stop = eval::StopRule{0.95, 20};
  options.target = 30;

  // an open world: no episode collides, and 79 of the first 80 reach the goal (q04 re-plans
  // every 8 steps). alpha = 0.05 / (10 looks x 2 tests); n of n has the lower bound
  // (alpha / 2)^(1 / n), above 0.9 from n = 80 (0.895 at 60).
  nav::WorldConfig open;
  open.static_min = open.static_max = 0;
  open.dynamic_min = open.dynamic_max = 0;
  const io::MetricsSummary easy =
      EvaluateSeed(nav::ClutterNavEnv(open), "q04_cost2.688.yaml", options, "easy");
  REQUIRE(easy.sequential.has_value());
  CHECK(easy.episodes == 80);
  CHECK(easy.sequential->verdict == "feasible");
  CHECK(easy.sequential->max_episodes == 200);
  CHECK(easy.sequential->alpha == Approx(0.0025));
  REQUIRE(easy.sequential->tests.size() == 2);
  for (const io::ProportionBound& t : easy.sequential->tests) {
    CHECK(t.n == 80);
    CHECK(t.lo > t.bar);
  }
  CHECK(easy.sequential->tests[0].hits == 79);
  CHECK(easy.sequential->tests[1].hits == 80);
  CHECK(easy.sequential->tests[1].lo == Approx(std::pow(0.00125, 1.0 / 80)).epsilon(1e-9));
  CHECK(easy.task_metrics.at("success_rate") == Approx(79.0 / 80));

  // the cheapest seed in the paper's worlds collides in far more than 10 % of its episodes
  // beyond 1/30 of their steps: infeasible at the first look.
  const nav::ClutterNavEnv paper;
  const io::MetricsSummary bad = EvaluateSeed(paper, "q00_cost0.25.yaml", options, "bad");
  REQUIRE(bad.sequential.has_value());
  CHECK(bad.episodes == 20);
  CHECK(bad.sequential->verdict == "infeasible");
  CHECK(bad.sequential->tests[1].hi < 0.9);
  CHECK(bad.task_metrics.at("inv_cpt90") < 30);

  // no rule: every episode, no decision recorded.
  options.stop.reset();
  options.episodes = 30;
  const io::MetricsSummary all = EvaluateSeed(paper, "q00_cost0.25.yaml", options, "all");
  CHECK(all.episodes == 30);
  CHECK_FALSE(all.sequential.has_value());

  // a rule out of range for the episode count is refused before anything runs.
  options.stop = eval::StopRule{0.95, 31};
  CHECK_THROWS_WITH(EvaluateSeed(paper, "q00_cost0.25.yaml", options, "range"),
                    Catch::Contains("look must be in [1, 30]"));
}
