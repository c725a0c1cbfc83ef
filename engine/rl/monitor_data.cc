#include "engine/rl/monitor_data.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace lemca::rl {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <typename T>
void DropFront(std::vector<T>* v, size_t n) {
  v->erase(v->begin(), v->begin() + static_cast<std::ptrdiff_t>(n));
}

// the monitor input row of batch row r.
void InputRow(const MscPolicy& policy, const Rollout& b, int64_t r, float* row) {
  const float* action =
      b.monitor_actions.empty() ? nullptr : b.monitor_actions.data() + r * b.act_dim;
  const float* mpriv = b.monitor_priv.empty() ? nullptr : b.monitor_priv.data() + r * b.priv_dim;
  policy.MonitorRow(b.obs.data() + r * b.obs_dim, action, mpriv, row);
}

}  // namespace

void MonitorData::Append(const MscPolicy& policy, const Rollout& batch,
                         const std::vector<float>& batch_targets) {
  in_dim = policy.monitor_in_dim();
  num_modes = policy.shape().num_modes;
  for (int64_t r = 0; r < batch.rows(); ++r) {
    if (batch.delta_next[r] < 0) continue;
    const size_t at = x.size();
    x.resize(at + in_dim);
    InputRow(policy, batch, r, x.data() + at);
    targets.insert(targets.end(), batch_targets.begin() + r * num_modes,
                   batch_targets.begin() + (r + 1) * num_modes);
    modes.push_back(batch.modes[r]);
    labels.push_back(batch.delta_next[r]);
  }
}

void MonitorData::KeepLast(int64_t max_rows) {
  const int64_t drop = rows() - max_rows;
  if (drop <= 0) return;
  DropFront(&x, static_cast<size_t>(drop) * in_dim);
  DropFront(&targets, static_cast<size_t>(drop) * num_modes);
  DropFront(&modes, static_cast<size_t>(drop));
  DropFront(&labels, static_cast<size_t>(drop));
}

std::vector<int32_t> DrawMonitorRows(const MonitorData& data, int64_t n, Rng* rng) {
  const int64_t rows = data.rows();
  std::vector<int32_t> out;
  if (rows == 0) return out;
  // the rows of each (σ, label) class, in a fixed (sorted) class order.
  std::map<std::pair<int32_t, int32_t>, std::vector<int32_t>> classes;
  for (int64_t r = 0; r < rows; ++r) {
    classes[{data.modes[r], data.labels[r]}].push_back(static_cast<int32_t>(r));
  }
  std::vector<const std::vector<int32_t>*> order;
  for (const auto& [key, members] : classes) order.push_back(&members);
  out.reserve(n);
  for (int64_t i = 0; i < n; ++i) {
    if (i % 2 == 0) {
      out.push_back(static_cast<int32_t>(rng->Below(static_cast<uint64_t>(rows))));
    } else {
      const auto& members = *order[rng->Below(order.size())];
      out.push_back(members[rng->Below(members.size())]);
    }
  }
  return out;
}

double TransitionQuality::recall() const {
  return support > 0 ? static_cast<double>(hits) / support : kNaN;
}

double TransitionQuality::precision() const {
  return predicted > 0 ? static_cast<double>(hits) / predicted : kNaN;
}

double SwitchQuality::min_recall() const {
  double v = kNaN;
  for (const auto& t : transitions) {
    if (t.support > 0 && !(t.recall() >= v)) v = t.recall();
  }
  return v;
}

double SwitchQuality::min_precision() const {
  double v = kNaN;
  for (const auto& t : transitions) {
    if (t.predicted > 0 && !(t.precision() >= v)) v = t.precision();
  }
  return v;
}

SwitchQuality MeasureSwitching(const MscPolicy& policy, const Rollout& b) {
  const int nm = policy.shape().num_modes;
  std::vector<int32_t> predicted(b.rows());
  policy.NextModes(b.obs.data(), b.monitor_actions.empty() ? nullptr : b.monitor_actions.data(),
                   b.monitor_priv.empty() ? nullptr : b.monitor_priv.data(), b.modes.data(),
                   static_cast<int>(b.rows()), predicted.data());
  // counts[σ][τ]: support, predictions and hits of σ -> τ.
  std::vector<TransitionQuality> counts(static_cast<size_t>(nm) * nm);
  int64_t hits = 0, total = 0;
  for (int64_t i = 0; i < b.rows(); ++i) {
    const int32_t label = b.delta_next[i];
    if (label < 0) continue;
    const int32_t from = b.modes[i], pick = predicted[i];
    ++total;
    hits += pick == label;
    ++counts[static_cast<size_t>(from) * nm + label].support;
    ++counts[static_cast<size_t>(from) * nm + pick].predicted;
    if (pick == label) ++counts[static_cast<size_t>(from) * nm + label].hits;
  }
  SwitchQuality q;
  q.accuracy = total > 0 ? static_cast<double>(hits) / total : kNaN;
  for (int from = 0; from < nm; ++from) {
    for (int to = 0; to < nm; ++to) {
      TransitionQuality t = counts[static_cast<size_t>(from) * nm + to];
      if (from == to || (t.support == 0 && t.predicted == 0)) continue;
      t.from = from;
      t.to = to;
      q.transitions.push_back(t);
    }
  }
  return q;
}

}  // namespace lemca::rl
