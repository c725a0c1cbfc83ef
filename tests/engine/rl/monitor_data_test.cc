// Stage II's dataset and the switching measures: rare transitions are drawn often enough,
// the oldest rows go first, precision and recall per transition count what they say, and the
// checkpoint choice by the design objective.
#include "engine/rl/monitor_data.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "engine/rl/budget.h"
#include "engine/rl/selection.h"
#include "tasks/task_registry.h"

namespace lemca::rl {
namespace {

Budget SmallBudget() { return LoadBudget(TaskDir("point-to-disk"), "smoke"); }

// a batch of `n` rows in mode 0 of a privileged-monitor policy, δ labels given.
Rollout Batch(const MscPolicy& policy, const std::vector<int32_t>& labels) {
  Rollout r;
  r.steps = 1;
  r.envs = static_cast<int>(labels.size());
  r.obs_dim = policy.net_obs_dim();
  r.act_dim = policy.shape().act_dim;
  r.priv_dim = policy.shape().priv_dim;
  Rng rng(3, 4);
  r.obs.assign(r.rows() * r.obs_dim, 0.0f);
  r.monitor_priv.resize(r.rows() * r.priv_dim);
  for (auto& v : r.monitor_priv) v = static_cast<float>(rng.Normal());
  r.modes.assign(r.rows(), 0);
  r.delta_next = labels;
  r.next_modes = labels;
  return r;
}

TEST_CASE("a rare transition is drawn about a quarter of the time, old rows are dropped",
          "[rl][monitors]") {
  const MscPolicy policy({2, 2, 2, 3, MonitorInput::kPrivileged}, SmallBudget(), 1);
  std::vector<int32_t> labels(1000, 0);
  for (int i = 0; i < 10; ++i) labels[i * 100] = 1;  // 1 % of the rows switch
  const Rollout b = Batch(policy, labels);
  std::vector<float> targets(b.rows() * 2, 0.0f);
  for (int64_t i = 0; i < b.rows(); ++i) targets[i * 2 + labels[i]] = 1.0f;
  MonitorData data;
  data.Append(policy, b, targets);
  REQUIRE(data.rows() == 1000);
  CHECK(data.in_dim == 3);
  // rows are the monitor's inputs: here the privileged row.
  CHECK(data.x[3 * 7 + 1] == b.monitor_priv[3 * 7 + 1]);

  Rng rng(9);
  const std::vector<int32_t> rows = DrawMonitorRows(data, 20000, &rng);
  int rare = 0;
  for (int32_t r : rows) rare += data.labels[r] == 1;
  // half uniform (1 %), half by class (50 %).
  CHECK(rare / 20000.0 == Approx(0.255).margin(0.02));
  Rng again(9);
  CHECK(DrawMonitorRows(data, 20000, &again) == rows);

  // episode ends carry no label and are left out; the cap keeps the newest rows.
  std::vector<int32_t> ended(10, 1);
  ended[4] = -1;
  data.Append(policy, Batch(policy, ended), std::vector<float>(20, 0.5f));
  CHECK(data.rows() == 1009);
  data.KeepLast(9);
  CHECK(data.rows() == 9);
  CHECK(data.labels == std::vector<int32_t>(9, 1));
  CHECK(data.x.size() == 27);
}

TEST_CASE("switching quality counts precision and recall per transition", "[rl][monitors]") {
  const MscPolicy policy({2, 2, 2, 3, MonitorInput::kPrivileged}, SmallBudget(), 2);
  std::vector<int32_t> labels(400);
  for (size_t i = 0; i < labels.size(); ++i) labels[i] = (i % 3 == 0) ? 1 : 0;
  labels[5] = -1;
  const Rollout b = Batch(policy, labels);
  std::vector<int32_t> picked(b.rows());
  policy.NextModes(b.obs.data(), nullptr, b.monitor_priv.data(), b.modes.data(),
                   static_cast<int>(b.rows()), picked.data());
  int64_t support = 0, predicted = 0, hits = 0, agree = 0, total = 0;
  for (int64_t i = 0; i < b.rows(); ++i) {
    if (labels[i] < 0) continue;
    ++total;
    agree += picked[i] == labels[i];
    support += labels[i] == 1;
    predicted += picked[i] == 1;
    hits += labels[i] == 1 && picked[i] == 1;
  }
  const SwitchQuality q = MeasureSwitching(policy, b);
  CHECK(q.accuracy == Approx(static_cast<double>(agree) / total));
  REQUIRE(q.transitions.size() == 1);  // 0 -> 1: the only pair with support
  const TransitionQuality& t = q.transitions[0];
  CHECK(t.from == 0);
  CHECK(t.to == 1);
  CHECK(t.support == support);
  CHECK(t.predicted == predicted);
  CHECK(t.hits == hits);
  CHECK(q.min_recall() == Approx(static_cast<double>(hits) / support));
  if (predicted > 0) {
    CHECK(q.min_precision() == Approx(static_cast<double>(hits) / predicted));
  } else {
    CHECK(std::isnan(q.min_precision()));
  }
}

TEST_CASE("with a target the feasible and cheaper checkpoint wins, else the higher return",
          "[rl][selection]") {
  const Score cheap_feasible{310, 0.02}, dear_feasible{450, 0.08}, cheap_short{290, 0.01};
  CHECK(Better(cheap_feasible, dear_feasible, 300.0));
  CHECK_FALSE(Better(dear_feasible, cheap_feasible, 300.0));
  CHECK(Better(dear_feasible, cheap_feasible, std::nullopt));
  CHECK(Better(cheap_feasible, cheap_short, 300.0));       // feasibility first
  CHECK(Better(Score{295, 0.5}, cheap_short, 300.0));      // both short: higher J
  CHECK(Better(Score{320, 0.02}, cheap_feasible, 300.0));  // same cost: higher J
}

}  // namespace
}  // namespace lemca::rl
