// Run configs: strict parsing with file:line:col errors, the frozen run.yaml and the refusal
// of a later, different config.
#include "jobs/run_config.h"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "jobs/generation.h"
#include "jobs/scheduler/file_system.h"
#include "jobs/search/selection.h"
#include "jobs/stages/stage.h"
#include "tasks/task_registry.h"

namespace lemca::jobs {
namespace {

const std::string kMinimal = "task: point-to-disk\ntarget: 300\nbudget: smoke\n";

std::string Slurp(const fs::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("lemca_run_config_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("the shipped run configs parse", "[config]") {
  const fs::path runs = fs::path(TaskDir("point-to-disk")) / "runs";
  const RunConfig smoke = LoadRunConfig(runs / "smoke.yaml");
  CHECK(SynthesizerSetting(smoke, "budget") == "smoke");
  CHECK(smoke.designer == "offline");
  CHECK(smoke.seeds.size() == 3);
  CHECK(SeedFiles(smoke).front().filename() == "sector3.yaml");
  // the default: the paper's designer-loop hyperparameters, CostlyGPS, target 300.
  const std::string text = ReadFile(runs / "default.yaml");
  CHECK(text.find("budget: cpu") != std::string::npos);
  if (fs::exists(fs::path(TaskDir("point-to-disk")) / "budgets" / "cpu.yaml")) {
    const RunConfig def = LoadRunConfig(runs / "default.yaml");
    CHECK(def.cost_structure == "CostlyGPS");
    CHECK(def.target == 300);
    CHECK(def.designer == "auto");
    CHECK(def.ga.population == 20);
    CHECK(def.ga.offspring == 3);
    CHECK(def.ga.tournament == 5);
    CHECK(def.ga.inspirations == 3);
    CHECK(def.ga.explore == 0.2);
    CHECK(def.ga.validation_retries == 1);
    CHECK(SeedFiles(def).size() == 10);
  }
}

TEST_CASE("run config defaults and canonical round trip", "[config]") {
  const RunConfig c = ParseRunConfig(kMinimal, "run.yaml");
  CHECK(c.cost_structure == "CostlyGPS");  // the task's first cost structure
  CHECK(c.variant == "ga+log");
  CHECK(c.executor.kind == "local");
  const RunConfig back = ParseRunConfig(SaveRunConfig(c), "frozen.yaml");
  CHECK(FlattenRunConfig(back) == FlattenRunConfig(c));
}

TEST_CASE("run config errors name the file and line and column and cause", "[config]") {
  CHECK_THROWS_WITH(ParseRunConfig(kMinimal + "varaint: ga\n", "r.yaml"),
                    "r.yaml:4:1: unknown key 'varaint' (did you mean 'variant'?); known: task, "
                    "target, cost_structure, designer, variant, msc-ppo, mppi, generations, "
                    "seed, ga, evaluation, seeds, executor, budget, synthesis");
  CHECK_THROWS_WITH(
      ParseRunConfig(kMinimal + "variant: ga+logg\n", "r.yaml"),
      Catch::StartsWith("r.yaml:4:10: variant: unknown value 'ga+logg' (did you mean 'ga+log'?)"));
  CHECK_THROWS_WITH(ParseRunConfig("task: point-to-disk\n", "r.yaml"),
                    "r.yaml:1:1: missing required key 'target'");
  CHECK_THROWS_WITH(
      ParseRunConfig(kMinimal + "cost_structure: CostlyGSP\n", "r.yaml"),
      Catch::StartsWith(
          "r.yaml:4:17: cost_structure: unknown value 'CostlyGSP' (did you mean 'CostlyGPS'?)"));
  CHECK_THROWS_WITH(ParseRunConfig(kMinimal + "ga: {offspring: 30}\n", "r.yaml"),
                    "r.yaml:4:17: ga.offspring (30) must not exceed ga.population (20)");
  CHECK_THROWS_WITH(ParseRunConfig(kMinimal + "ga: {explore: 1.5}\n", "r.yaml"),
                    Catch::StartsWith("r.yaml:4:15: ga.explore:"));
  CHECK_THROWS_WITH(ParseRunConfig("task: point-to-disk\ntarget: 300\nbudget: fast\n", "r.yaml"),
                    Catch::StartsWith("r.yaml:3:9: budget: unknown budget 'fast'"));
  CHECK_THROWS_WITH(ParseRunConfig(kMinimal + "seeds: [seeds/nope.yaml]\n", "r.yaml"),
                    Catch::StartsWith("r.yaml:4:9: seeds: no seed design 'seeds/nope.yaml'"));
  CHECK_THROWS_WITH(ParseRunConfig("", "r.yaml"), "r.yaml: empty run config");
}

TEST_CASE("the synthesizer's block is parsed by its kind, strictly, and the older spelling reads",
          "[fast]") {
  const std::string base = "task: point-to-disk\ntarget: 300\n";
  // the block and the spelling before it are the same settings.
  const RunConfig block = ParseRunConfig(
      base + "msc-ppo: {budget: smoke, seeds: 2, monitor_input: observation}\n", "r.yaml");
  const RunConfig old = ParseRunConfig(
      base + "budget: smoke\nsynthesis: {seeds: 2, monitor_input: observation}\n", "old.yaml");
  CHECK(DiffRunConfigs(old, block).empty());
  CHECK(FlattenRunConfig(block, false) == FlattenRunConfig(old, false));
  CHECK(SynthesizerSetting(block, "seeds") == "2");
  CHECK(SynthesizerSetting(block, "horizon") == std::nullopt);
  CHECK(SynthesizerOptionsOf(block)->trainings() == 2);
  // the synthesize job's config keeps the keys earlier runs' records hold.
  CHECK(SynthesizerOptionsOf(block)->JobConfig(300.0) ==
        std::vector<std::pair<std::string, std::string>>{{"budget", "smoke"},
                                                         {"synthesis.seeds", "2"},
                                                         {"monitor_input", "observation"},
                                                         {"select_target", "300"}});
  // run.yaml holds the block, which reads back as the same settings.
  const std::string saved = SaveRunConfig(old);
  CHECK_THAT(saved,
             Catch::Contains("\nmsc-ppo: {budget: smoke, seeds: 2, monitor_input: observation}\n"));
  CHECK(saved.find("synthesis") == std::string::npos);
  CHECK(DiffRunConfigs(ParseRunConfig(saved, "run.yaml"), old).empty());

  // the kind's messages name file:line:col and the setting.
  CHECK_THROWS_WITH(ParseRunConfig(base + "msc-ppo: {budgett: smoke}\n", "r.yaml"),
                    Catch::StartsWith("r.yaml:3:11: msc-ppo: unknown key 'budgett' (did you "
                                      "mean 'budget'?)"));
  CHECK_THROWS_WITH(ParseRunConfig(base + "msc-ppo: {seeds: 65}\n", "r.yaml"),
                    Catch::StartsWith("r.yaml:3:18: msc-ppo.seeds:"));
  CHECK_THROWS_WITH(ParseRunConfig(base + "msc-ppo: {budget: fast}\n", "r.yaml"),
                    Catch::StartsWith("r.yaml:3:19: msc-ppo.budget: unknown budget 'fast'"));
  CHECK_THROWS_WITH(ParseRunConfig(base + "msc-ppo:\n  monitor_input: lidar\n", "r.yaml"),
                    Catch::StartsWith("r.yaml:4:18: msc-ppo.monitor_input: unknown value 'lidar'"));
  CHECK_THROWS_WITH(ParseRunConfig(base + "msc-ppo: [smoke]\n", "r.yaml"),
                    Catch::StartsWith("r.yaml:3:10: msc-ppo: expected a mapping"));
  // one setting both ways, and another kind's block.
  CHECK_THROWS_WITH(ParseRunConfig(base + "budget: smoke\nmsc-ppo: {budget: cpu}\n", "r.yaml"),
                    Catch::StartsWith("r.yaml:3:9: budget: given twice, here and as "
                                      "msc-ppo.budget"));
  CHECK_THROWS_WITH(ParseRunConfig(base + "mppi: {}\n", "r.yaml"),
                    Catch::StartsWith("r.yaml:3:7: mppi: task point-to-disk is synthesized by "
                                      "msc-ppo, whose options block is `msc-ppo:`"));

  // mppi's block has no settings yet: any key is refused.
  const std::string nav = "task: clutter-nav\ntarget: 30\n";
  const RunConfig n = ParseRunConfig(nav + "mppi: {}\n", "n.yaml");
  CHECK_THAT(SaveRunConfig(n), Catch::Contains("\nmppi: {}\n"));
  CHECK(SynthesizerOptionsOf(n)->trainings() == 0);
  CHECK_THROWS_WITH(ParseRunConfig(nav + "mppi: {horizon: 3}\n", "n.yaml"),
                    Catch::StartsWith("n.yaml:3:8: mppi: unknown key 'horizon'"));
  CHECK_THROWS_WITH(ParseRunConfig(nav + "msc-ppo: {budget: cpu}\n", "n.yaml"),
                    Catch::StartsWith("n.yaml:3:10: msc-ppo: task clutter-nav is synthesized by "
                                      "mppi"));
  // a run.yaml frozen before the blocks held msc-ppo's settings for every task: it reads.
  CHECK_NOTHROW(ParseRunConfig(
      nav + "budget: \"cpu\"\nsynthesis: {seeds: 0, monitor_input: task}\n", "frozen.yaml"));
}

TEST_CASE("evaluation.stop_early parses, round-trips and names bad values", "[config]") {
  const RunConfig off = ParseRunConfig(kMinimal, "run.yaml");
  CHECK_FALSE(off.stop_early.has_value());
  CHECK(StopEarlyText(off) == "off");
  const RunConfig on = ParseRunConfig(
      kMinimal + "evaluation: {episodes: 1000, stop_early: {confidence: 0.99, look: 50}}\n",
      "run.yaml");
  REQUIRE(on.stop_early.has_value());
  CHECK(on.stop_early->confidence == 0.99);
  CHECK(on.stop_early->look == 50);
  const RunConfig back = ParseRunConfig(SaveRunConfig(on), "frozen.yaml");
  CHECK(FlattenRunConfig(back) == FlattenRunConfig(on));
  CHECK(StopEarlyText(back) == "{confidence: 0.99, look: 50}");
  const auto bad = [&](const std::string& stop) {
    return ParseRunConfig(kMinimal + "evaluation:\n  episodes: 200\n  stop_early: " + stop + "\n",
                          "r.yaml");
  };
  CHECK_THROWS_WITH(bad("{confidence: 1.5, look: 100}"),
                    Catch::StartsWith("r.yaml:6:28: evaluation.stop_early.confidence:"));
  CHECK_THROWS_WITH(bad("{confidence: 0.2, look: 100}"),
                    Catch::StartsWith("r.yaml:6:28: evaluation.stop_early.confidence:"));
  CHECK_THROWS_WITH(bad("{confidence: 0.95, look: 0}"),
                    Catch::StartsWith("r.yaml:6:40: evaluation.stop_early.look:"));
  CHECK_THROWS_WITH(
      bad("{confidence: 0.95, look: 500}"),
      Catch::StartsWith("r.yaml:6:40: evaluation.stop_early.look:") && Catch::Contains("200"));
  CHECK_THROWS_WITH(bad("{look: 100}"), Catch::Contains("missing required key 'confidence'"));
}

TEST_CASE("config values past the documented caps are refused when the config is loaded",
          "[config]") {
  // an evaluation larger than engine/design/limits.h allows would fail every design.
  CHECK_THROWS_WITH(
      ParseRunConfig(kMinimal + "evaluation: {episodes: 100000}\n", "r.yaml"),
      Catch::StartsWith("r.yaml:4:24: evaluation.episodes:") && Catch::Contains("16384"));
  CHECK(ParseRunConfig(kMinimal + "evaluation: {episodes: 16384}\n", "r.yaml").eval_episodes ==
        16384);
  // 8388 episodes of 1000 steps fit 2^23 steps; 8389 do not.
  const std::string cup = "task: cup-catch\ntarget: 300\nbudget: smoke\n";
  CHECK(ParseRunConfig(cup + "evaluation: {episodes: 8388}\n", "r.yaml").eval_episodes == 8388);
  CHECK_THROWS_WITH(ParseRunConfig(cup + "evaluation: {episodes: 8389}\n", "r.yaml"),
                    "r.yaml:4:24: evaluation.episodes: 8389 episodes of 1000 steps (task "
                    "cup-catch) are 8389000 steps, more than the limit of 8388608 per "
                    "evaluation; use at most 8388 episodes");
  // a budget file with a value out of its domain: refused at load, naming both files.
  const fs::path dir = TempDir("bad_budget");
  fs::copy(fs::path(LEMCA_SOURCE_DIR) / "tasks" / "point-to-disk", dir / "point-to-disk",
           fs::copy_options::recursive);
  {
    const fs::path smoke = dir / "point-to-disk" / "budgets" / "smoke.yaml";
    std::string text = Slurp(smoke);
    text.replace(text.find("envs: 256"), 9, "envs: -4");
    std::ofstream(smoke) << text;
  }
  ::setenv("LEMCA_TASKS_DIR", dir.c_str(), 1);
  const std::string message = [&] {
    try {
      ParseRunConfig(kMinimal, "r.yaml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  }();
  ::unsetenv("LEMCA_TASKS_DIR");
  CHECK_THAT(message, Catch::StartsWith("r.yaml:3:9: budget: ") &&
                          Catch::Contains("smoke.yaml:3:") && Catch::Contains("envs"));
  fs::remove_all(dir);
}

TEST_CASE("a seed design must lie inside the task folder, symlinks followed", "[config]") {
  for (const std::string bad : {"../../../../etc/passwd", "seeds/../../cup-catch/seeds/A.yaml"}) {
    CHECK_THROWS_WITH(
        ParseRunConfig(kMinimal + "seeds: [" + bad + "]\n", "r.yaml"),
        "r.yaml:4:9: seeds: '" + bad + "' leaves the task folder ('..'); name a file inside it");
  }
  CHECK_THROWS_WITH(ParseRunConfig(kMinimal + "seeds: [/etc/passwd]\n", "r.yaml"),
                    "r.yaml:4:9: seeds: '/etc/passwd' is an absolute path; name a file inside "
                    "the task folder");
  // a symlink in a copy of the tasks folder that leads out of it: named, then refused, also
  // when the seeds folder is listed (seeds: []).
  const fs::path dir = TempDir("seed_symlink");
  fs::copy(fs::path(LEMCA_SOURCE_DIR) / "tasks" / "point-to-disk", dir / "point-to-disk",
           fs::copy_options::recursive);
  { std::ofstream(dir / "secret.yaml") << "password: hunter2\n"; }
  fs::create_symlink(dir / "secret.yaml", dir / "point-to-disk" / "seeds" / "evil.yaml");
  ::setenv("LEMCA_TASKS_DIR", dir.c_str(), 1);
  CHECK_THROWS_WITH(ParseRunConfig(kMinimal + "seeds: [seeds/evil.yaml]\n", "r.yaml"),
                    "r.yaml:4:9: seeds: 'seeds/evil.yaml' is a symlink that leads out of the "
                    "task folder");
  const RunConfig all = ParseRunConfig(kMinimal, "r.yaml");
  CHECK_THROWS_WITH(SeedFiles(all), (dir / "point-to-disk" / "seeds" / "evil.yaml").string() +
                                        ": seed design is a symlink that leads out of the task "
                                        "folder");
  ::unsetenv("LEMCA_TASKS_DIR");
  fs::remove_all(dir);
}

TEST_CASE("the first config is frozen and a different one is refused with the differing keys",
          "[config]") {
  const fs::path dir = TempDir("freeze");
  const fs::path first = dir / "first.yaml", second = dir / "second.yaml",
                 third = dir / "third.yaml";
  WriteFileAtomic(first, kMinimal);
  WriteFileAtomic(second, "task: point-to-disk\ntarget: 200\nbudget: smoke\nseed: 9\n");
  WriteFileAtomic(third, kMinimal + "executor: {kind: slurm}\n");
  RealFileSystem fs;
  const RunTree tree(dir / "run");

  const RunConfig frozen = ResolveRunConfig(&fs, tree, first);
  REQUIRE(fs.IsFile(tree.run_yaml()));
  CHECK(frozen.target == 300);
  // the same run without --config continues with the frozen one.
  CHECK(ResolveRunConfig(&fs, tree, std::nullopt).target == 300);
  // another config: refused, naming each differing key.
  try {
    ResolveRunConfig(&fs, tree, second);
    FAIL("a different config was accepted");
  } catch (const Error& e) {
    CHECK(std::string(e.what()) ==
          tree.run_yaml().string() + ": this run was started with another config; " +
              second.string() +
              " differs in:\n  target: 300 (frozen) != 200 (given)\n  seed: 1 "
              "(frozen) != 9 (given)\nuse a new --run folder for the new config, or drop "
              "--config to continue the run");
  }
  // executor settings are not frozen.
  CHECK(ResolveRunConfig(&fs, tree, third).executor.kind == "slurm");
  fs::remove_all(dir);
}

TEST_CASE("the RF-DMC run configs parse: RayScan, the paper's targets, one training per core",
          "[config]") {
  const std::vector<std::pair<std::string, double>> tasks = {
      {"cartpole-swingup", 650}, {"cup-catch", 700}, {"finger-spin", 750}};
  for (const auto& [task, target] : tasks) {
    CAPTURE(task);
    const RunConfig c = LoadRunConfig(GetTask(task).run_file("default"));
    CHECK(c.task == task);
    CHECK(c.cost_structure == "RayScan");
    CHECK(c.target == target);
    CHECK(SynthesizerSetting(c, "budget") == "cpu");
    CHECK(SeedFiles(c).size() == 11);
    // 0 = as many one-thread trainings as cores (tasks/rf-dmc/README.md, "1 -> 2 threads").
    CHECK(c.executor.kind == "local");
    CHECK(c.executor.max_parallel == 0);
  }
}

TEST_CASE("the clutter-nav run configs parse and rank designs on 1/cpt90", "[config]") {
  const fs::path runs = fs::path(TaskDir("clutter-nav")) / "runs";
  const RunConfig smoke = LoadRunConfig(runs / "smoke.yaml");
  CHECK(smoke.task == "clutter-nav");
  CHECK(smoke.target == 30);
  CHECK(SeedFiles(smoke).size() == 3);
  const RunConfig def = LoadRunConfig(runs / "default.yaml");  // no training budget needed
  CHECK(SeedFiles(def).size() == 25);
  CHECK(def.eval_episodes == 1000);
  // a candidate's J is 1/cpt90 (the target's quantity), its constraint the success rate.
  DesignResult r;
  r.id = "d";
  r.status = "ok";
  r.metrics = io::MetricsSummary{};
  r.metrics->J_mean = 0.85;
  r.metrics->R_per_step_mean = 3.0;
  r.metrics->task_metrics = {{"success_rate", 0.85}, {"inv_cpt90", 42.0}};
  const Candidate c = ToCandidate(r);
  CHECK(c.J == 42.0);
  REQUIRE(c.success_rate.has_value());
  CHECK(*c.success_rate == 0.85);
  CHECK(Feasible(c, 40.0));
  CHECK_FALSE(Feasible(c, 50.0));
  r.metrics->task_metrics["success_rate"] = 0.7;
  CHECK_FALSE(Feasible(ToCandidate(r), 30.0));
}

TEST_CASE("every run config a task ships loads, the experiment grids included", "[config]") {
  std::set<std::pair<std::string, double>> grid;  // (cost structure, target) of point-to-disk
  std::set<double> nav_targets;
  int configs = 0;
  for (const char* task : {"point-to-disk", "clutter-nav"}) {
    for (const auto& e : fs::recursive_directory_iterator(fs::path(TaskDir(task)) / "runs")) {
      if (e.path().extension() != ".yaml") continue;
      INFO(e.path().string());
      const RunConfig c = LoadRunConfig(e.path());
      ++configs;
      CHECK(c.task == task);
      if (e.path().parent_path().filename() == "grid") {
        CHECK(c.generations == 8);
        grid.insert({c.cost_structure, c.target});
      }
      if (std::string(task) == "clutter-nav") nav_targets.insert(c.target);
    }
  }
  CHECK(configs >= 10);
  // the paper's grid: both cost structures x J_target 200, 300, 450.
  CHECK(grid == std::set<std::pair<std::string, double>>{{"CheapGPS", 200},
                                                         {"CheapGPS", 300},
                                                         {"CheapGPS", 450},
                                                         {"CostlyGPS", 200},
                                                         {"CostlyGPS", 300},
                                                         {"CostlyGPS", 450}});
  CHECK(nav_targets == std::set<double>{30, 40, 50});
}

}  // namespace lemca::jobs
