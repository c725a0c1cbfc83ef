// The synthesize job as its task's synthesizer kind declares it: config and inputs come from
// the kind's options, with the keys the records of earlier runs hold, whichever spelling the
// run config used.
#include <catch2/catch.hpp>
#include <filesystem>
#include <map>
#include <string>

#include "engine/core/yaml_io.h"
#include "jobs/run_config.h"
#include "jobs/stages/stage.h"
#include "tasks/task_registry.h"

namespace lemca::jobs {
namespace {

namespace fs = std::filesystem;

// a run.yaml as SaveRunConfig wrote it before the synthesizer blocks (point-to-disk smoke).
const char* kFrozenBefore =
    R"(# frozen run config: the settings every stage of this run was computed with.
task: point-to-disk
cost_structure: CostlyGPS
target: 300
designer: offline
variant: ga+log
budget: smoke
synthesis: {seeds: 0, monitor_input: task}
generations: 1
seed: 7
ga: {population: 20, offspring: 2, tournament: 5, inspirations: 3, explore: 0.2, validation_retries: 1}
evaluation: {episodes: 16, seed: 12345}
seeds: [seeds/sector3.yaml, seeds/sector10_sigma0.2.yaml, seeds/gps_0.01.yaml]
executor:
  kind: local
  max_parallel: 0
  slurm:
    partition: ""
    cpus_per_task: 1
    mem: 1G
    time: "00:10:00"
    extra: []
)";

JobSpec SynthesizeSpec(const RunConfig& config) {
  MemoryFileSystem fs;
  StageContext ctx;
  ctx.tree = RunTree("/runs/r");
  ctx.config = &config;
  ctx.task = &GetTaskInfo(config.task);
  ctx.design = "sector3";
  ctx.fs = &fs;
  return GetStage("synthesize").Spec(ctx);
}

std::map<std::string, std::string> ConfigOf(const JobSpec& spec) {
  return {spec.config.begin(), spec.config.end()};
}

TEST_CASE("the synthesize job's config and inputs are its synthesizer kind's, as before",
          "[fast]") {
  const RunConfig smoke = LoadRunConfig(GetTask("point-to-disk").run_file("smoke"));
  const JobSpec spec = SynthesizeSpec(smoke);
  // the keys and values the synthesize records of runs before the blocks hold.
  CHECK(ConfigOf(spec) == std::map<std::string, std::string>{{"budget", "smoke"},
                                                             {"synthesis.seeds", "0"},
                                                             {"seed", "7"},
                                                             {"monitor_input", "task"},
                                                             {"cost_structure", "CostlyGPS"},
                                                             {"select_target", "300"}});
  const fs::path budget = fs::path(TaskDir("point-to-disk")) / "budgets" / "smoke.yaml";
  CHECK(spec.inputs ==
        std::vector<fs::path>{"/runs/r/gen_000/designs/sector3/design.yaml", budget});

  // a run frozen before the blocks continues: the same settings, the same job.
  const RunConfig frozen = ParseRunConfig(kFrozenBefore, "/runs/r/run.yaml");
  CHECK(DiffRunConfigs(frozen, smoke).empty());
  CHECK(ConfigOf(SynthesizeSpec(frozen)) == ConfigOf(spec));
  CHECK(SynthesizeSpec(frozen).inputs == spec.inputs);

  // mppi: no training budget, none of msc-ppo's keys.
  const RunConfig nav = LoadRunConfig(GetTask("clutter-nav").run_file("smoke"));
  const JobSpec planner = SynthesizeSpec(nav);
  CHECK(planner.inputs.size() == 1);
  CHECK(ConfigOf(planner).count("budget") == 0);
  CHECK(ConfigOf(planner).count("seed") == 1);
}

}  // namespace
}  // namespace lemca::jobs
