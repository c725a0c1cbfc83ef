// Files as other tools see them: h5py (numpy, pandas when installed), h5dump, h5inspect.py.
#include <array>
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>

#include "engine/io/artifacts.h"
#include "tests/engine/io/io_test_util.h"

namespace lemca::io {
namespace {

using lemca::testing::TempDir;

constexpr const char* kPython = "/usr/bin/python3";

struct Run {
  int status = -1;
  std::string output;  // stdout and stderr
};

Run Shell(const std::string& command) {
  Run run;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) run.output.append(buf.data(), n);
  run.status = ::pclose(pipe);
  return run;
}

// the tools CI installs (scripts/install-deps.sh); a missing one fails the test, naming the
// package, rather than letting it pass untested.
void RequireH5py() {
  static const bool have = Shell(std::string(kPython) + " -c 'import h5py'").status == 0;
  if (!have) FAIL(kPython << " cannot import h5py: install the Debian package python3-h5py");
}

void RequireH5dump() {
  static const bool have = Shell("command -v h5dump").status == 0;
  if (!have) FAIL("h5dump is not on PATH: install the Debian package hdf5-tools");
}

// writes one of each artifact into dir with known values.
void WriteSamples(const TempDir& dir) {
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
  m.task_metrics = {{"success_rate", 0.85}, {"inv_cpt90", 0.0123}};
  m.per_seed = {{0, 430.0, 11.0, 0.08, 120}, {1, 432.5, 14.0, 0.0808, 96}};
  Feedback f;
  f.variable_names = {"dist", "speed"};
  f.learned_switching = true;
  f.episodes = 1000;
  f.steps_to_first_reward_mean = 37.5;
  f.never_rewarded_fraction = 0.125;
  f.modes.resize(2);
  f.modes[0] = {.name = "approach",
                .steps = 625,
                .occupancy = 0.125,
                .dwell_mean = 31.25,
                .switches_per_episode = 1.0,
                .reward_rate = 0.0,
                .cost_share = 1.0,
                .reward_lost = 3,
                .delta_disagreement = 0.0625,
                .quantiles = {0.5, 0.25, 0.75, 0.5, 1.5, 1.0},
                .rewarded_range = {}};
  f.modes[1] = {.name = "inside",
                .steps = 4375,
                .occupancy = 0.875,
                .dwell_mean = 4375.0 / 1000,
                .reward_rate = 1.0,
                .cost_share = 0.0,
                .quantiles = {0.0, 0.0, 0.125, 0.0625, 0.25, 0.125},
                .rewarded_range = {0.0, 0.0, 0.25, 0.125}};
  m.feedback = f;
  WriteMetrics(dir / "metrics.h5", m);

  RolloutsInfo info;
  info.task = "point-to-disk";
  info.mode_names = {"approach", "inside"};
  info.action_dim = 2;
  info.privileged_dim = 3;
  info.obs_width = 4;
  std::vector<EpisodeRecord> episodes(3);
  for (int64_t i = 0; i < 3; ++i) {
    EpisodeRecord& e = episodes[static_cast<size_t>(i)];
    e.index = i;
    e.seed = 40 + i;
    for (int t = 0; t < 10; ++t) {
      e.actions.insert(e.actions.end(), {0.5f * static_cast<float>(t), -1.0f});
      e.privileged.insert(e.privileged.end(), {1.0f, 0.0f, 0.25f});
      if (i == 0) e.observations.insert(e.observations.end(), {1, 2, 3, 4});
      e.rewards.push_back(t >= 8 ? 1.0f : 0.0f);
      e.modes.push_back(t >= 8 ? 1 : 0);
      e.costs.push_back(t >= 8 ? 0.0f : 0.0804f);
    }
    e.terminated = i == 1;
    e.truncated = i != 1;
    e.episode_return = 2.0;
  }
  WriteRollouts(dir / "rollouts.h5", info, episodes);

  TrainLog log;
  log.config_yaml = "budget: smoke\n";
  log.mode_names = {"approach", "inside"};
  for (int64_t i = 0; i < 4; ++i) {
    TrainRow row;
    row.iter = i;
    row.env_steps = 1024 * (i + 1);
    if (i % 2 == 0) row.J_eval = 10.0 * static_cast<double>(i);
    row.occupancy = {0.5, 0.5};
    log.rows.push_back(row);
  }
  WriteTrainLog(dir / "train.h5", log);

  ArchiveRow a;
  a.design_id = "g0-seed-monolith";
  a.J_mean = 450.0;
  a.feasible = true;
  a.valid = true;
  a.status = "ok";
  ArchiveRow b = a;
  b.generation = 1;
  b.design_id = "g1-d000";
  b.parent_id = "g0-seed-monolith";
  b.feasible = false;
  b.status = "failed: training diverged";
  WriteArchive(dir / "archive.h5", {a, b});

  Checkpoint c;
  c.buffers["/modes/approach/actor/params"] = {0.5f, -0.5f, 0.25f};
  c.int_lists["/modes/approach/actor/layer_sizes"] = {3, 64, 64, 4};
  c.integers["/optim/critic/step"] = 977;
  c.strings["/design_fingerprint"] = "abc123";
  WriteCheckpoint(dir / "checkpoint.h5", c);
}

// the checks h5py users rely on: SPEC §7 names, dtypes and values.
const char* kCheckScript = R"PY(
import sys, h5py, numpy as np
d = sys.argv[1]
with h5py.File(d + "/metrics.h5", "r") as f:
    assert f.attrs["format"] == "lemca-metrics" and f.attrs["format_version"] == 1
    s = f["/summary"]
    expect = {"J_mean": 431.25, "J_std": 12.5, "R_per_step_mean": 0.0804, "R_per_step_std": 0.001,
              "R_per_episode_mean": 40.2, "success_rate": 0.85, "inv_cpt90": 0.0123}
    for k, v in expect.items():
        assert s.attrs[k] == v, (k, s.attrs[k])
    assert s.attrs["episodes"] == 1000
    assert isinstance(s.attrs["cost_structure"], str) and s.attrs["cost_structure"] == "CostlyGPS"
    occ = f["/summary/mode_occupancy"]
    assert list(occ.attrs["mode_names"]) == ["approach", "inside"]
    assert occ[:].tolist() == [0.125, 0.875]
    ps = f["/per_seed"][:]
    assert ps.dtype.names == ("seed", "J_mean", "J_std", "R_per_step_mean", "best_iter"), ps.dtype
    assert ps["J_mean"].tolist() == [430.0, 432.5] and ps["best_iter"].tolist() == [120, 96]
    fb = f["/feedback"]
    assert list(fb.attrs["mode_names"]) == ["approach", "inside"]
    assert list(fb.attrs["variable_names"]) == ["dist", "speed"]
    assert fb.attrs["learned_switching"] == 1
    ep = fb["episodes"].attrs
    assert ep["count"] == 1000 and ep["steps_to_first_reward_mean"] == 37.5
    assert ep["never_rewarded_fraction"] == 0.125
    a = fb["modes/approach"].attrs
    assert a["index"] == 0 and a["steps"] == 625 and a["dwell_mean"] == 31.25
    assert a["reward_rate"] == 0.0 and a["cost_share"] == 1.0 and a["reward_lost"] == 3
    assert a["delta_disagreement"] == 0.0625 and a["switches_per_episode"] == 1.0
    q = fb["modes/approach/variable_quantiles"]
    assert q.shape == (3, 2) and q.dtype == np.float64
    assert q.attrs["quantiles"].tolist() == [0.1, 0.5, 0.9]
    assert q[:, 0].tolist() == [0.5, 0.75, 1.5]  # dist: q10 q50 q90
    assert fb["modes/inside"].attrs["occupancy"] == 0.875
    rr = fb["modes/inside/rewarded_range"]
    assert rr.shape == (2, 2) and rr.dtype == np.float64
    assert rr[:, 0].tolist() == [0.0, 0.25]  # dist: min, max over the rewarded steps
    assert "rewarded_range" not in fb["modes/approach"]  # not recorded for this mode
    import pandas as pd
    df = pd.DataFrame(f["/per_seed"][:])
    assert abs(df["J_mean"].mean() - 431.25) < 1e-12
with h5py.File(d + "/rollouts.h5", "r") as f:
    assert f.attrs["episodes"] == 3 and f.attrs["obs_width"] == 4
    assert list(f.attrs["mode_names"]) == ["approach", "inside"]
    e = f["/episode_1"]
    assert e["actions"].shape == (10, 2) and e["actions"].dtype == np.float32
    assert e["actions"][4].tolist() == [2.0, -1.0]
    assert e["rewards"].dtype == np.float32 and e["rewards"][:].sum() == 2.0
    assert e["modes"].dtype == np.int32 and e["modes"][:].tolist() == [0] * 8 + [1, 1]
    assert e["costs"].shape == (10,) and e["privileged"].shape == (10, 3)
    assert e["terminations"].dtype == np.bool_ and bool(e["terminations"][-1])
    assert not e["truncations"][:].any()
    assert e.attrs["seed"] == 41 and e.attrs["return"] == 2.0 and e.attrs["total_steps"] == 10
    assert "observations" in f["/episode_0"] and "observations" not in e
    assert f["/episode_0/observations"].shape == (10, 4)
with h5py.File(d + "/train.h5", "r") as f:
    it = f["/iterations"][:]
    for name in ("seed", "stage", "iter", "env_steps", "wall_s", "cpu_s", "J_eval", "R_per_step", "policy_loss",
                 "value_loss", "monitor_loss", "entropy", "approx_kl", "clip_frac", "monitor_acc",
                 "occ_approach", "occ_inside"):
        assert name in it.dtype.names, name
    assert it["iter"].tolist() == [0, 1, 2, 3] and it["env_steps"].dtype == np.int64
    assert it["J_eval"][2] == 20.0 and np.isnan(it["J_eval"][1])
    assert f.attrs["config_yaml"] == "budget: smoke\n"
with h5py.File(d + "/archive.h5", "r") as f:
    t = f["/designs"][:]
    assert [x.decode() for x in t["design_id"]] == ["g0-seed-monolith", "g1-d000"]
    assert t["parent_id"][1].decode() == "g0-seed-monolith"
    assert t["feasible"].dtype == np.bool_ and t["feasible"].tolist() == [True, False]
    assert t["status"][1].decode() == "failed: training diverged"
    assert t["parent_generation"].dtype == np.int64
# the CSV copies: strings are str, integers int, booleans bool, NaN where not measured.
df = pd.read_csv(d + "/archive.csv")
assert df[df.design_id == "g1-d000"].parent_id.tolist() == ["g0-seed-monolith"]
assert df.generation.dtype == np.int64 and df.feasible.dtype == np.bool_
assert df.status.tolist() == ["ok", "failed: training diverged"]
tr = pd.read_csv(d + "/train.csv")
assert tr.iter.tolist() == [0, 1, 2, 3] and np.isnan(tr.J_eval[1])
ev = pd.read_csv(d + "/train_eval.csv")
assert ev.env_steps.tolist() == [1024, 3072] and ev.J_eval.tolist() == [0.0, 20.0]
print("pandas ok")
with h5py.File(d + "/checkpoint.h5", "r") as f:
    p = f["/modes/approach/actor/params"]
    assert p.dtype == np.float32 and p[:].tolist() == [0.5, -0.5, 0.25]
    assert f["/modes/approach/actor"].attrs["layer_sizes"].tolist() == [3, 64, 64, 4]
    assert f["/optim/critic"].attrs["step"] == 977
    assert f.attrs["design_fingerprint"] == "abc123"
print("h5py ok")
)PY";

TEST_CASE("h5py reads the SPEC §7 names, dtypes and values", "[io][external][slow]") {
  RequireH5py();
  TempDir dir("h5py");
  WriteSamples(dir);
  const auto script = dir / "check.py";
  std::ofstream(script) << kCheckScript;
  const Run run = Shell(std::string(kPython) + " " + script.string() + " " + dir.path().string());
  INFO(run.output);
  CHECK(run.status == 0);
  CHECK_THAT(run.output, Catch::Contains("pandas ok") && Catch::Contains("h5py ok"));
}

TEST_CASE("h5dump -H and h5inspect.py show every file's layout", "[io][external][slow]") {
  RequireH5dump();
  TempDir dir("dump");
  WriteSamples(dir);
  const Run metrics = Shell("h5dump -H " + (dir / "metrics.h5").string());
  INFO(metrics.output);
  CHECK(metrics.status == 0);
  CHECK_THAT(metrics.output, Catch::Contains("GROUP \"summary\""));
  CHECK_THAT(metrics.output, Catch::Contains("ATTRIBUTE \"J_mean\""));
  CHECK_THAT(metrics.output, Catch::Contains("DATASET \"mode_occupancy\""));
  for (const char* name : {"rollouts.h5", "train.h5", "archive.h5", "checkpoint.h5"}) {
    const Run run = Shell("h5dump -H " + (dir / name).string());
    INFO(name << ": " << run.output);
    CHECK(run.status == 0);
    CHECK_THAT(run.output, Catch::Contains("ATTRIBUTE \"format\""));
  }
  CHECK_THAT(Shell("h5dump -H " + (dir / "rollouts.h5").string()).output,
             Catch::Contains("DATASET \"actions\""));

  RequireH5py();
  const std::string inspect = std::string(kPython) + " " LEMCA_SOURCE_DIR "/scripts/h5inspect.py ";
  const Run summary = Shell(inspect + (dir / "metrics.h5").string());
  INFO(summary.output);
  CHECK(summary.status == 0);
  CHECK_THAT(summary.output, Catch::Contains("'lemca-metrics' version 1"));
  CHECK_THAT(summary.output, Catch::Contains("J_mean               431.25"));
  CHECK_THAT(summary.output, Catch::Contains("inside             0.8750"));
  const Run rollouts = Shell(inspect + (dir / "rollouts.h5").string());
  CHECK(rollouts.status == 0);
  CHECK_THAT(rollouts.output, Catch::Contains("actions  (10, 2) f4"));
  CHECK_THAT(rollouts.output, Catch::Contains("... 1 more episode_* (use --all)"));
  // table cells in full: ids longer than a column's header are not cut
  const Run archive = Shell(inspect + (dir / "archive.h5").string());
  CHECK(archive.status == 0);
  CHECK_THAT(archive.output,
             Catch::Contains(" g0-seed-monolith ") && Catch::Contains("failed: training diverged"));
  const Run bad = Shell(inspect + (dir / "missing.h5").string());
  CHECK(bad.status != 0);
  CHECK_THAT(bad.output, Catch::Contains("missing.h5: cannot open"));
}

}  // namespace
}  // namespace lemca::io
