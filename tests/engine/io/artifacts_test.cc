// The typed artifacts: metrics, rollouts, train log, checkpoint, archive.
#include "engine/io/artifacts.h"

#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>

#include "engine/core/atomic_file.h"
#include "engine/core/rng.h"
#include "engine/io/table.h"
#include "tests/engine/io/io_test_util.h"

namespace lemca::io {
namespace {

using lemca::testing::CountFiles;
using lemca::testing::ErrorOf;
using lemca::testing::TempDir;

MetricsSummary SampleMetrics() {
  MetricsSummary m;
  m.task = "point-to-disk";
  m.cost_structure = "CostlyGPS";
  m.J_mean = 431.25;
  m.J_std = 12.5;
  m.R_per_step_mean = 0.0804;
  m.R_per_step_std = 0.001;
  m.R_per_episode_mean = 40.2;
  m.episodes = 1000;
  m.mode_names = {"approach", "inside"};
  m.mode_occupancy = {0.125, 0.875};
  m.J_oracle_ratio = 0.93;
  m.per_seed = {{0, 430.0, 11.0, 0.08, 120}, {1, 432.5, 14.0, 0.0808, 96}};
  return m;
}

TEST_CASE("metrics.h5 round-trips the summary, optional fields and per-seed rows", "[io]") {
  TempDir dir("metrics");
  const auto path = dir / "metrics.h5";
  const MetricsSummary m = SampleMetrics();
  WriteMetrics(path, m);
  const MetricsSummary r = ReadMetrics(path);
  CHECK(r.task == m.task);
  CHECK(r.cost_structure == "CostlyGPS");
  CHECK(r.J_mean == 431.25);
  CHECK(r.J_std == 12.5);
  CHECK(r.R_per_step_mean == 0.0804);
  CHECK(r.R_per_step_std == 0.001);
  CHECK(r.R_per_episode_mean == 40.2);
  CHECK(r.episodes == 1000);
  CHECK(r.mode_names == m.mode_names);
  CHECK(r.mode_occupancy == m.mode_occupancy);
  CHECK(r.J_oracle_ratio == 0.93);
  CHECK(r.task_metrics.empty());
  REQUIRE(r.per_seed.size() == 2);
  CHECK(r.per_seed[1].seed == 1);
  CHECK(r.per_seed[1].J_mean == 432.5);
  CHECK(r.per_seed[1].best_iter == 96);

  // clutter-nav's extra attributes.
  MetricsSummary nav = m;
  nav.J_oracle_ratio.reset();
  nav.task_metrics = {{"success_rate", 0.85}, {"inv_cpt90", 0.0123}};
  nav.per_seed.clear();
  WriteMetrics(path, nav);
  const MetricsSummary n = ReadMetrics(path);
  CHECK_FALSE(n.J_oracle_ratio.has_value());
  CHECK(n.task_metrics ==
        std::map<std::string, double>{{"inv_cpt90", 0.0123}, {"success_rate", 0.85}});
  // a task metric may not shadow a standard attribute.
  MetricsSummary clash = nav;
  clash.task_metrics["J_mean"] = 1.0;
  CHECK_THROWS_WITH(WriteMetrics(path, clash),
                    Catch::Contains("task metric 'J_mean' would overwrite /summary/J_mean"));
  CHECK(n.per_seed.empty());

  MetricsSummary bad = m;
  bad.mode_occupancy.push_back(0.0);
  CHECK(ErrorOf([&] { WriteMetrics(path, bad); }) ==
        path.string() + ": metrics have 2 mode names but 3 occupancy values");
}

TEST_CASE("readers refuse another artifact's file with the verbatim message", "[io]") {
  TempDir dir("cross");
  const auto path = dir / "metrics.h5";
  WriteMetrics(path, SampleMetrics());
  CHECK(ErrorOf([&] { ReadTrainLog(path); }) ==
        path.string() +
            ": not a lemca train (format 'lemca-metrics' version 1; expected 'lemca-train' "
            "version 1)");
  CHECK(ErrorOf([&] { ReadCheckpoint(path); }) ==
        path.string() +
            ": not a lemca checkpoint (format 'lemca-metrics' version 1; expected "
            "'lemca-checkpoint' version 1)");
}

RolloutsInfo SampleInfo() {
  RolloutsInfo info;
  info.task = "point-to-disk";
  info.design_id = "g1-d003";
  info.cost_structure = "CheapGPS";
  info.mode_names = {"approach", "inside", "brake"};
  info.action_dim = 2;
  info.privileged_dim = 3;
  info.obs_width = 8;
  return info;
}

// an episode of `steps` steps filled from a seeded stream.
EpisodeRecord SampleEpisode(const RolloutsInfo& info, int64_t index, int64_t steps,
                            bool observations) {
  Rng rng(17, static_cast<uint64_t>(index));
  EpisodeRecord e;
  e.index = index;
  e.seed = 1000 + index;
  auto fill = [&](std::vector<float>* v, int64_t n) {
    v->resize(static_cast<size_t>(n));
    for (float& x : *v) x = static_cast<float>(rng.Normal());
  };
  fill(&e.actions, steps * info.action_dim);
  fill(&e.rewards, steps);
  fill(&e.costs, steps);
  fill(&e.privileged, steps * info.privileged_dim);
  if (observations) fill(&e.observations, steps * info.obs_width);
  for (int64_t t = 0; t < steps; ++t) e.modes.push_back(static_cast<int32_t>(t % 3));
  e.terminated = index % 2 == 1;
  e.truncated = !e.terminated;
  for (float r : e.rewards) e.episode_return += r;
  for (float c : e.costs) e.total_cost += c;
  return e;
}

TEST_CASE("rollouts.h5 round-trips episodes, with observations only where kept", "[io]") {
  TempDir dir("rollouts");
  const auto path = dir / "rollouts.h5";
  const RolloutsInfo info = SampleInfo();
  std::vector<EpisodeRecord> episodes;
  for (int64_t i = 0; i < 12; ++i) episodes.push_back(SampleEpisode(info, i, 50 + i, i < 3));
  WriteRollouts(path, info, episodes);

  const RolloutsReader reader(path);
  CHECK(reader.count() == 12);
  CHECK(reader.info().mode_names == info.mode_names);
  CHECK(reader.info().obs_width == 8);
  CHECK(reader.info().design_id == "g1-d003");
  CHECK(reader.indices().back() == 11);
  for (const int64_t i : {0, 2, 3, 10, 11}) {
    const EpisodeRecord e = reader.Read(i);
    const EpisodeRecord& w = episodes[static_cast<size_t>(i)];
    CHECK(e.index == i);
    CHECK(e.seed == w.seed);
    CHECK(e.actions == w.actions);
    CHECK(e.rewards == w.rewards);
    CHECK(e.modes == w.modes);
    CHECK(e.costs == w.costs);
    CHECK(e.privileged == w.privileged);
    CHECK(e.observations == w.observations);
    CHECK(e.terminated == w.terminated);
    CHECK(e.truncated == w.truncated);
    CHECK(e.episode_return == w.episode_return);
    CHECK(e.total_cost == w.total_cost);
  }
  CHECK(reader.Read(2).observations.size() == 52 * 8);
  CHECK(reader.Read(3).observations.empty());
  CHECK(ErrorOf([&] { reader.Read(12); }) == path.string() + ": no episode 12 (the file holds 12)");
}

TEST_CASE("rollouts with inconsistent buffers are refused before anything is written", "[io]") {
  TempDir dir("badrollouts");
  const auto path = dir / "rollouts.h5";
  const RolloutsInfo info = SampleInfo();
  EpisodeRecord e = SampleEpisode(info, 4, 10, true);
  e.actions.pop_back();
  CHECK(ErrorOf([&] { WriteRollouts(path, info, {e}); }) ==
        path.string() + ": episode 4: actions holds 19 values, expected 10 x 2");
  e = SampleEpisode(info, 4, 10, false);
  e.modes[3] = 3;
  CHECK(ErrorOf([&] { WriteRollouts(path, info, {e}); }) ==
        path.string() + ": episode 4: mode index 3 outside [0, 3)");
  CHECK(ErrorOf([&] { WriteRollouts(path, info, {SampleEpisode(info, 5, 0, false)}); }) ==
        path.string() + ": episode 5: has no steps");
  CHECK(ErrorOf([&] {
          WriteRollouts(path, info, {e, e});
        }) == path.string() + ": episode index 4 is negative or repeated");
  CHECK(CountFiles(dir.path()) == 0);
}

TEST_CASE("train.h5 round-trips iterations with NaN for unevaluated ones", "[io]") {
  TempDir dir("train");
  const auto path = dir / "train.h5";
  TrainLog log;
  log.config_yaml = "budget: smoke\nseeds: 2\n";
  log.design_fingerprint = "fp-1234";
  log.mode_names = {"approach", "inside"};
  for (int64_t i = 0; i < 40; ++i) {
    TrainRow row;
    row.seed = i / 20;
    row.stage = 1 + (i % 20) / 8;
    row.iter = i % 20;
    row.env_steps = 4096 * (i % 20 + 1);
    row.wall_s = 0.5 * static_cast<double>(i);
    row.cpu_s = 0.9 * static_cast<double>(i);
    if (i % 5 == 0) row.J_eval = 100.0 + static_cast<double>(i);
    row.policy_loss = -0.01 * static_cast<double>(i);
    row.entropy = 1.5;
    row.occupancy = {0.25, 0.75};
    log.rows.push_back(row);
  }
  log.rows[3].occupancy.clear();  // unknown occupancy reads back as NaN
  WriteTrainLog(path, log);
  const TrainLog r = ReadTrainLog(path);
  CHECK(r.config_yaml == log.config_yaml);
  CHECK(r.design_fingerprint == "fp-1234");
  CHECK(r.mode_names == log.mode_names);
  REQUIRE(r.rows.size() == 40);
  CHECK(r.rows[25].seed == 1);
  CHECK(r.rows[25].stage == 1);
  CHECK(r.rows[39].stage == 3);
  CHECK(r.rows[39].env_steps == 4096 * 20);
  CHECK(r.rows[5].J_eval == 105.0);
  CHECK(r.rows[5].cpu_s == 0.9 * 5.0);
  CHECK(std::isnan(r.rows[6].J_eval));
  CHECK(std::isnan(r.rows[6].value_loss));
  CHECK(r.rows[7].policy_loss == -0.07);
  CHECK(r.rows[7].occupancy == std::vector<double>{0.25, 0.75});
  CHECK(std::isnan(r.rows[3].occupancy[1]));

  log.rows[1].occupancy = {1.0};
  CHECK(ErrorOf([&] { WriteTrainLog(path, log); }) ==
        path.string() + ": train row 1 has 1 occupancy values for 2 modes");
}

TEST_CASE("train.h5 has one /evaluations row per evaluation, and CSV copies beside it", "[io]") {
  TempDir dir("train_eval");
  const auto path = dir / "train.h5";
  TrainLog log;
  log.mode_names = {"approach", "inside"};
  for (int64_t i = 0; i < 6; ++i) {
    TrainRow row;
    row.seed = 7 + i / 3;
    row.stage = 1;
    row.iter = i % 3;
    row.env_steps = 1000 * (i % 3);
    row.wall_s = 0.25 * static_cast<double>(i);
    if (i % 3 != 1) row.J_eval = 10.5 * static_cast<double>(i);
    if (i % 3 != 1) row.R_eval = 0.125;
    row.policy_loss = i == 4 ? kNaN : 0.1 * static_cast<double>(i);
    row.occupancy = {0.25, 0.75};
    log.rows.push_back(row);
  }
  WriteTrainLog(path, log);
  const h5::File file = h5::File::Open(path, kTrainFormat);
  const h5::Table evals = h5::ReadTable(file, "/evaluations");
  CHECK(evals.names() == std::vector<std::string>{"seed", "stage", "iter", "env_steps", "wall_s",
                                                  "cpu_s", "J_eval", "R_eval", "occ_drift"});
  CHECK(evals.Ints("seed") == std::vector<int64_t>{7, 7, 8, 8});
  CHECK(evals.Ints("iter") == std::vector<int64_t>{0, 2, 0, 2});
  CHECK(evals.Doubles("J_eval") == std::vector<double>{0.0, 21.0, 31.5, 52.5});

  // the text copies: every row of /iterations, the evaluations alone; NaN is an empty cell.
  const std::string csv = lemca::ReadFile(dir / "train.csv");
  CHECK(csv.substr(0, csv.find('\n')) ==
        "seed,stage,iter,env_steps,wall_s,cpu_s,J_eval,R_per_step,policy_loss,value_loss,"
        "monitor_loss,entropy,approx_kl,clip_frac,monitor_acc,monitor_recall,monitor_precision,"
        "R_eval,occ_drift,occ_approach,occ_inside");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 7);
  CHECK_THAT(csv, Catch::Contains("\n7,1,1,1000,0.25,,,,0.1,,,,,,,,,,,0.25,0.75\n"));
  CHECK_THAT(csv, Catch::Contains("\n8,1,1,1000,1,,,,,,,,,,,,,,,0.25,0.75\n"));
  CHECK(lemca::ReadFile(dir / "train_eval.csv") ==
        "seed,stage,iter,env_steps,wall_s,cpu_s,J_eval,R_eval,occ_drift\n"
        "7,1,0,0,0,,0,0.125,\n7,1,2,2000,0.5,,21,0.125,\n8,1,0,0,0.75,,31.5,0.125,\n"
        "8,1,2,2000,1.25,,52.5,0.125,\n");

  // a log with no evaluation yet has an empty /evaluations table
  for (TrainRow& row : log.rows) row.J_eval = kNaN;
  WriteTrainLog(path, log);
  CHECK(h5::ReadTable(h5::File::Open(path, kTrainFormat), "/evaluations").rows() == 0);
  CHECK(lemca::ReadFile(dir / "train_eval.csv") ==
        "seed,stage,iter,env_steps,wall_s,cpu_s,J_eval,R_eval,occ_drift\n");
}

TEST_CASE("checkpoint.h5 round-trips buffers and attributes by path", "[io]") {
  TempDir dir("checkpoint");
  const auto path = dir / "checkpoint.h5";
  Checkpoint c;
  std::vector<float> actor(3 * 64 + 64 + 64 * 4 + 4);
  for (size_t i = 0; i < actor.size(); ++i) actor[i] = 0.001f * static_cast<float>(i);
  c.buffers["/modes/approach/actor/params"] = actor;
  c.buffers["/modes/inside/actor/params"] = {1, 2, 3};
  c.buffers["/modes/approach/monitor/params"] = {4, 5};
  c.buffers["/critic/params"] = std::vector<float>(1000, 0.5f);
  c.buffers["/optim/critic/m"] = std::vector<float>(1000, 0.0f);
  c.buffers["/optim/critic/v"] = std::vector<float>(1000, 1e-8f);
  c.double_buffers["/normalizer/approach/mean"] = {0.1, 0.2, 0.3};
  c.double_buffers["/normalizer/approach/var"] = {1.0, 2.0, 3.0};
  c.numbers["/normalizer/approach/count"] = 123456789.0;
  c.integers["/optim/critic/step"] = 977;
  c.int_lists["/modes/approach/actor/layer_sizes"] = {3, 64, 64, 4};
  c.strings["/config_yaml"] = "lr: 3e-4\n";
  c.strings["/design_yaml"] = "task: point-to-disk\n";
  c.strings["/design_fingerprint"] = "abc123";
  c.integers["/seed"] = 7;
  c.integers["/stage"] = 3;
  c.integers["/iteration"] = 250;
  c.strings["/modes/approach/actor/params/activation"] = "silu";  // on a dataset
  WriteCheckpoint(path, c);

  const Checkpoint r = ReadCheckpoint(path);
  CHECK(r.buffers == c.buffers);
  CHECK(r.double_buffers == c.double_buffers);
  CHECK(r.numbers == c.numbers);
  CHECK(r.integers == c.integers);
  CHECK(r.int_lists == c.int_lists);
  CHECK(r.strings == c.strings);
  CHECK(r.source == path.string());
  CHECK(r.Integer("/optim/critic/step") == 977);
  CHECK(r.IntList("/modes/approach/actor/layer_sizes") == std::vector<int64_t>{3, 64, 64, 4});
  CHECK(ErrorOf([&] { r.Buffer("/modes/brake/actor/params"); }) ==
        path.string() + ": checkpoint has no buffer '/modes/brake/actor/params'");
  CHECK(ErrorOf([&] { r.Integer("/seed2"); }) ==
        path.string() + ": checkpoint has no integer '/seed2'");

  Checkpoint reserved;
  reserved.strings["/format"] = "mine";
  CHECK(ErrorOf([&] { WriteCheckpoint(path, reserved); }) ==
        path.string() + ": checkpoint key '/format' is a reserved root attribute");
  CHECK(ReadCheckpoint(path).Integer("/iteration") == 250);  // the old file stays
}

ArchiveRow Row(int64_t generation, const std::string& id, double j) {
  ArchiveRow row;
  row.generation = generation;
  row.design_id = id;
  row.parent_id = generation == 0 ? "" : "g0-seed-monolith";
  row.parent_generation = generation == 0 ? -1 : 0;
  row.J_mean = j;
  row.J_std = 1.0;
  row.R_per_step = 0.05;
  row.R_per_episode = 25.0;
  row.feasible = j > 400;
  row.valid = true;
  row.status = "ok";
  row.wall_s = 61.5;
  return row;
}

TEST_CASE("archive.h5 round-trips rows and appends idempotently", "[io]") {
  TempDir dir("archive");
  const auto path = dir / "run" / "archive.h5";
  ArchiveRow a = Row(0, "g0-seed-monolith", 450.0);
  a.extra["J_oracle_ratio"] = 0.97;
  ArchiveRow b = Row(0, "g0-seed-blind", 12.0);
  b.valid = false;
  b.status = "failed: undefined variable \"x\", in predicate 'r < x'";
  AppendArchive(path, {a, b});
  AppendArchive(path, {Row(1, "g1-d000", 470.0)});
  ArchiveRow again = Row(1, "g1-d000", 480.0);  // a rerun replaces its row
  again.extra["success_rate"] = 0.9;
  AppendArchive(path, {again});

  const std::vector<ArchiveRow> rows = ReadArchive(path);
  REQUIRE(rows.size() == 3);
  CHECK(rows[0].design_id == "g0-seed-monolith");
  CHECK(rows[0].parent_id.empty());
  CHECK(rows[0].feasible);
  CHECK(rows[0].extra == std::map<std::string, double>{{"J_oracle_ratio", 0.97}});
  CHECK(rows[1].status == b.status);
  CHECK_FALSE(rows[1].valid);
  CHECK_FALSE(rows[1].feasible);
  CHECK(rows[2].generation == 1);
  CHECK(rows[2].J_mean == 480.0);
  CHECK(rows[2].extra == std::map<std::string, double>{{"success_rate", 0.9}});
  CHECK(rows[0].parent_generation == -1);
  CHECK(rows[2].parent_generation == 0);
  // parent_generation is an integer column; the CSV copy reads without a decode step.
  const h5::Table table = h5::ReadTable(h5::File::Open(path, kArchiveFormat), "/designs");
  CHECK(table.Ints("parent_generation") == std::vector<int64_t>{-1, -1, 0});
  CHECK(lemca::ReadFile(dir / "run" / "archive.csv") ==
        "generation,design_id,parent_id,parent_generation,J_mean,J_std,R_per_step,"
        "R_per_episode,feasible,valid,status,wall_s,J_oracle_ratio,success_rate\n"
        "0,g0-seed-monolith,,-1,450,1,0.05,25,True,True,ok,61.5,0.97,\n"
        "0,g0-seed-blind,,-1,12,1,0.05,25,False,False,\"failed: undefined variable \"\"x\"\", in "
        "predicate 'r < x'\",61.5,,\n"
        "1,g1-d000,g0-seed-monolith,0,480,1,0.05,25,True,True,ok,61.5,,0.9\n");

  ArchiveRow clash = Row(2, "x", 1.0);
  clash.extra["status"] = 1.0;
  CHECK(ErrorOf([&] { AppendArchive(path, {clash}); }) ==
        path.string() + ": extra archive column 'status' collides with a fixed column");
  CHECK(ReadArchive(path).size() == 3);
}

TEST_CASE("concurrent archive appends from several processes lose no row", "[io][slow]") {
  TempDir dir("archive_procs");
  const auto path = dir / "archive.h5";
  std::vector<pid_t> children;
  for (int p = 0; p < 3; ++p) {
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      int code = 0;
      try {
        for (int k = 0; k < 4; ++k) {
          AppendArchive(path, {Row(p, "d" + std::to_string(p) + "-" + std::to_string(k), k)});
        }
      } catch (...) {
        code = 1;
      }
      ::_exit(code);
    }
    children.push_back(pid);
  }
  for (const pid_t pid : children) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 0));
  }
  CHECK(ReadArchive(path).size() == 12);
}

}  // namespace
}  // namespace lemca::io
