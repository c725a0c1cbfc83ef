// The per-design result read back from metrics.h5 (jobs/tree.h): one record from the
// evaluation to the designers, and the digest that fingerprints it.
#include "jobs/tree.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "engine/io/artifacts.h"
#include "tests/jobs/run_util.h"

namespace lemca::jobs {
namespace {

using testing::ScratchDir;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// a record with every optional part: oracle ratio, task metrics, per-seed rows, feedback.
io::MetricsSummary FullRecord() {
  io::MetricsSummary m;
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
  m.task_metrics = {{"success_rate", 0.85}, {"inv_cpt90", 0.0123}};
  m.per_seed = {{0, 430.0, 11.0, 0.08, 120}, {1, 432.5, 14.0, 0.0808, 96}};
  io::Feedback f;
  f.variable_names = {"dist", "speed"};
  f.learned_switching = true;
  f.episodes = 1000;
  f.steps_to_first_reward_mean = 12.5;
  f.never_rewarded_fraction = 0.25;
  io::ModeFeedback a;
  a.name = "approach";
  a.steps = 62500;
  a.occupancy = 0.125;
  a.dwell_mean = 25.0;
  a.switches_per_episode = 1.0;
  a.reward_rate = 0.1;
  a.cost_share = 1.0;
  a.reward_lost = 2;
  a.delta_disagreement = 0.03;
  a.quantiles = {0.5, 0.1, 0.8, 0.2, 1.4, 0.3};
  io::ModeFeedback b;
  b.name = "inside";
  b.steps = 437500;
  b.occupancy = 0.875;
  b.dwell_mean = kNaN;
  b.reward_rate = 0.9;
  b.delta_disagreement = kNaN;
  b.quantiles = {0.0, 0.0, 0.1, 0.05, 0.2, 0.1};
  b.rewarded_range = {0.0, 0.0, 0.01, 0.04};
  f.modes = {a, b};
  m.feedback = f;
  return m;
}

// the digest of FullRecord as main wrote it before the record was one (c. 8543609): every
// stage fingerprint of an existing run hashes this text, so a change reruns every run.
constexpr const char* kFullRecordDigest =
    "J_mean=431.25\n"
    "J_std=12.5\n"
    "R_per_step=0.0804\n"
    "R_per_step_std=0.001\n"
    "R_per_episode=40.2\n"
    "episodes=1000\n"
    "cost_structure=CostlyGPS\n"
    "occupancy:approach=0.125\n"
    "occupancy:inside=0.875\n"
    "J_oracle_ratio=0.93\n"
    "inv_cpt90=0.0123\n"
    "success_rate=0.85\n"
    "feedback:steps_to_first_reward=12.5\n"
    "feedback:never_rewarded=0.25\n"
    "feedback:approach:dwell_mean=25\n"
    "feedback:approach:switches_per_episode=1\n"
    "feedback:approach:reward_rate=0.1\n"
    "feedback:approach:cost_share=1\n"
    "feedback:approach:reward_lost=2\n"
    "feedback:approach:delta_disagreement=0.03\n"
    "feedback:approach:quantile:0=0.5\n"
    "feedback:approach:quantile:1=0.1\n"
    "feedback:approach:quantile:2=0.8\n"
    "feedback:approach:quantile:3=0.2\n"
    "feedback:approach:quantile:4=1.4\n"
    "feedback:approach:quantile:5=0.3\n"
    "feedback:inside:dwell_mean=nan\n"
    "feedback:inside:switches_per_episode=0\n"
    "feedback:inside:reward_rate=0.9\n"
    "feedback:inside:cost_share=0\n"
    "feedback:inside:reward_lost=0\n"
    "feedback:inside:delta_disagreement=nan\n"
    "feedback:inside:quantile:0=0\n"
    "feedback:inside:quantile:1=0\n"
    "feedback:inside:quantile:2=0.1\n"
    "feedback:inside:quantile:3=0.05\n"
    "feedback:inside:quantile:4=0.2\n"
    "feedback:inside:quantile:5=0.1\n"
    "feedback:inside:rewarded:0=0\n"
    "feedback:inside:rewarded:1=0\n"
    "feedback:inside:rewarded:2=0.01\n"
    "feedback:inside:rewarded:3=0.04\n";

TEST_CASE("the metrics digest of a known record is the text existing fingerprints hash",
          "[fast][tree]") {
  const fs::path dir = ScratchDir("metrics_digest");
  io::WriteMetrics(dir / "metrics.h5", FullRecord());
  CHECK(MetricsDigest(dir / "metrics.h5") == kFullRecordDigest);

  // a file written before /feedback, without an oracle or task metrics, digests without them.
  io::MetricsSummary old = FullRecord();
  old.feedback.reset();
  old.J_oracle_ratio.reset();
  old.task_metrics.clear();
  io::WriteMetrics(dir / "old.h5", old);
  CHECK(MetricsDigest(dir / "old.h5") ==
        "J_mean=431.25\nJ_std=12.5\nR_per_step=0.0804\nR_per_step_std=0.001\n"
        "R_per_episode=40.2\nepisodes=1000\ncost_structure=CostlyGPS\n"
        "occupancy:approach=0.125\noccupancy:inside=0.875\n");
}

TEST_CASE("a design's metrics round-trip through metrics.h5 as one record", "[fast][tree]") {
  const fs::path dir = ScratchDir("metrics_record");
  const io::MetricsSummary m = FullRecord();
  io::WriteMetrics(dir / "metrics.h5", m);
  const io::MetricsSummary r = io::ReadMetrics(dir / "metrics.h5");
  // every measured value the digest lists, and what it leaves out.
  CHECK(io::MetricsDigest(r) == io::MetricsDigest(m));
  CHECK(io::MetricsDigest(r) == kFullRecordDigest);
  CHECK(r.task == "point-to-disk");
  CHECK(r.per_seed == m.per_seed);
  REQUIRE(r.feedback.has_value());
  CHECK(r.feedback->episodes == 1000);
  CHECK(r.feedback->learned_switching);
  CHECK(r.feedback->variable_names == m.feedback->variable_names);
  REQUIRE(r.feedback->modes.size() == 2);
  CHECK(r.feedback->modes[1].steps == 437500);
  CHECK(r.feedback->modes[1].occupancy == 0.875);
  // a changed value changes the digest.
  io::MetricsSummary other = m;
  other.R_per_step_std = 0.002;
  CHECK(io::MetricsDigest(other) != io::MetricsDigest(m));
  other = m;
  other.feedback->modes[0].reward_lost = 3;
  CHECK(io::MetricsDigest(other) != io::MetricsDigest(m));
}

TEST_CASE("an early-stopping decision round-trips through metrics.h5 and is digested",
          "[fast][tree]") {
  const fs::path dir = ScratchDir("metrics_sequential");
  io::MetricsSummary m = FullRecord();
  m.episodes = 300;
  m.sequential =
      io::SequentialRecord{0.95,
                           100,
                           1000,
                           0.0025,
                           "infeasible",
                           {{"success", 200, 300, 0.8, 0.58, 0.74},
                            {"collision_rate_within_target", 280, 300, 0.9, 0.88, 0.96}}};
  io::WriteMetrics(dir / "metrics.h5", m);
  const io::MetricsSummary r = io::ReadMetrics(dir / "metrics.h5");
  REQUIRE(r.sequential.has_value());
  CHECK(*r.sequential == *m.sequential);
  CHECK(io::MetricsDigest(r) == io::MetricsDigest(m));
  // the decision's lines follow the record's; without one the digest is the pinned text.
  const std::string digest = io::MetricsDigest(r);
  CHECK_THAT(digest, Catch::Contains("sequential.verdict=infeasible\n") &&
                         Catch::Contains("sequential.success.hi=0.74\n") &&
                         Catch::Contains("sequential.max_episodes=1000\n"));
  io::MetricsSummary without = r;
  without.sequential.reset();
  without.episodes = 1000;
  CHECK(io::MetricsDigest(without) == kFullRecordDigest);
  io::WriteMetrics(dir / "plain.h5", FullRecord());
  CHECK_FALSE(io::ReadMetrics(dir / "plain.h5").sequential.has_value());
}

}  // namespace
}  // namespace lemca::jobs
