#include "jobs/search/feedback_moves.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <vector>

#include "engine/core/yaml_io.h"
#include "jobs/search/mutation_params.h"

namespace lemca::jobs::detail {
namespace {

const char* kQuantileNames[3] = {"q10", "q50", "q90"};

const VariableSpec* FindVar(const TaskInfo& task, const std::string& name) {
  for (const VariableSpec& v : task.variables()) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

bool IsNameChar(char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'; }

// the variable named last before `offset` in `text` (a whole word), or "".
std::string VariableBefore(const TaskInfo& task, const std::string& text, size_t offset) {
  std::string best;
  size_t best_at = 0;
  for (const VariableSpec& v : task.variables()) {
    for (size_t at = text.find(v.name); at != std::string::npos && at < offset;
         at = text.find(v.name, at + 1)) {
      const size_t end = at + v.name.size();
      const bool word =
          (at == 0 || !IsNameChar(text[at - 1])) && (end >= text.size() || !IsNameChar(text[end]));
      if (word && (best.empty() || at >= best_at)) {
        best = v.name;
        best_at = at;
      }
    }
  }
  return best;
}

std::string Percent(double v) { return FormatNumber(RoundSignificant(100.0 * v, 2)) + " %"; }

// x rounded up to 2 significant digits (x > 0): a threshold that keeps x on its lower side.
double CeilSignificant(double x) {
  const double scale = std::pow(10.0, 1.0 - std::floor(std::log10(x)));
  return std::ceil(x * scale - 1e-9) / scale;
}

// the reward edge of a distance-like variable in mode m: its largest value where reward was
// earned in the mode (the states a rewarded step reached), rounded up, when that lies inside
// the variable's range and below the mode's q90 (reward is earned in an inner part of the
// mode); else NaN.
double RewardEdge(const io::ModeFeedback& m, const VariableSpec& v, int column) {
  if (v.lo < 0.0 || !m.has_rewarded_range()) return std::nan("");
  const double top = m.Rewarded(1, column);
  if (!(top > v.lo) || !(top < m.Quantile(2, column))) return std::nan("");
  const double edge = CeilSignificant(top);
  return edge < v.hi ? edge : std::nan("");
}

}  // namespace

const io::ModeFeedback* MeasuredMode(const MutationContext& c, const std::string& mode) {
  if (c.feedback == nullptr) return nullptr;
  const io::ModeFeedback* m = c.feedback->Mode(mode);
  if (m == nullptr || !m->has_quantiles() || m->steps == 0) return nullptr;
  return m;
}

bool MeasuredSplit(const MutationContext& c, const std::string& mode, std::string* var,
                   std::string* op, double* t, std::string* source) {
  const io::ModeFeedback* m = MeasuredMode(c, mode);
  if (m == nullptr) return false;
  // the task's variables with a spread in this mode; those the task card names in a hint
  // weigh 6, distance-like ones (range from 0) 2, the others 1.
  std::set<std::string> hinted;
  for (const ThresholdHint& h : ThresholdHints(*c.task)) hinted.insert(h.variable);
  std::vector<const VariableSpec*> usable;
  std::vector<int> columns;
  std::vector<double> weights;
  for (const VariableSpec& v : c.task->variables()) {
    const int i = c.feedback->VariableIndex(v.name);
    if (i < 0 || !(m->Quantile(0, i) < m->Quantile(2, i))) continue;
    usable.push_back(&v);
    columns.push_back(i);
    weights.push_back(hinted.count(v.name) ? 6.0 : v.lo >= 0.0 ? 2.0 : 1.0);
  }
  if (usable.empty()) return false;
  // half the time, when reward accrues in an inner part of the mode: split at its edge, so
  // the new mode covers every rewarded state (and may sense less there).
  std::vector<double> edges, edge_weights;
  bool any_edge = false;
  for (size_t k = 0; k < usable.size(); ++k) {
    edges.push_back(RewardEdge(*m, *usable[k], columns[k]));
    const bool has_edge = !std::isnan(edges.back());
    edge_weights.push_back(has_edge ? weights[k] : 0.0);
    any_edge = any_edge || has_edge;
  }
  if (any_edge && c.rng->Uniform() < kRewardEdgeShare) {
    const size_t k = static_cast<size_t>(PickWeighted(edge_weights, c.rng));
    *var = usable[k]->name;
    *op = "<";
    *t = edges[k];
    *source = "the reward edge of " + *var + " in '" + mode + "': rewarded up to " + *var + " = " +
              FormatNumber(RoundSignificant(m->Rewarded(1, columns[k])));
    return true;
  }
  const size_t pick = static_cast<size_t>(PickWeighted(weights, c.rng));
  const VariableSpec& v = *usable[pick];
  // distance-like: the near side (q10, q50) 4 times in 5.
  const int q =
      v.lo >= 0.0 ? PickWeighted({0.4, 0.4, 0.2}, c.rng) : static_cast<int>(c.rng->Below(3));
  const double value = RoundSignificant(m->Quantile(q, columns[pick]));
  const std::string side = q == 0                                  ? "<"
                           : q == 2                                ? ">"
                           : v.lo >= 0.0 || c.rng->Uniform() < 0.5 ? "<"
                                                                   : ">";
  // a threshold at the range's edge splits nothing.
  if (!(value > v.lo && value < v.hi)) return false;
  *var = v.name;
  *op = side;
  *t = value;
  *source =
      "the measured " + std::string(kQuantileNames[q]) + " of " + v.name + " in '" + mode + "'";
  return true;
}

bool MeasuredThreshold(const MutationContext& c, const std::string& mode,
                       const std::string& predicate, size_t offset, double old, double* next,
                       std::string* source) {
  const io::ModeFeedback* m = MeasuredMode(c, mode);
  if (m == nullptr) return false;
  const std::string name = VariableBefore(*c.task, predicate, offset);
  const VariableSpec* v = name.empty() ? nullptr : FindVar(*c.task, name);
  const int i = name.empty() ? -1 : c.feedback->VariableIndex(name);
  if (v == nullptr || i < 0) return false;
  // a quantile, or (a fourth of the time, where there is one) the reward edge.
  const double edge = RewardEdge(*m, *v, i);
  const int q = static_cast<int>(c.rng->Below(std::isnan(edge) ? 3 : 4));
  // |x| < t style predicates compare a magnitude: take the quantile's magnitude then.
  const bool magnitude = predicate.rfind("abs(", offset) != std::string::npos;
  double value = q == 3 ? edge : m->Quantile(q, i);
  if (magnitude) value = std::fabs(value);
  if (q < 3) value = RoundSignificant(value);
  if (!std::isfinite(value) || value == old || value == 0.0 || value <= v->lo || value >= v->hi) {
    return false;
  }
  *next = value;
  *source = q == 3 ? "the reward edge of " + name + " in '" + mode + "'"
                   : "the measured " + std::string(kQuantileNames[q]) + " of " + name + " in '" +
                         mode + "'";
  return true;
}

int CheapenTarget(const Design& d, const MutationContext& c) {
  if (c.feedback == nullptr || d.modes.size() < 2) return -1;
  int best = -1;
  double best_score = 0.0;
  for (size_t i = 0; i < d.modes.size(); ++i) {
    if (d.modes[i].sensors.empty()) continue;
    const io::ModeFeedback* m = c.feedback->Mode(d.modes[i].name);
    if (m == nullptr || m->steps == 0 || !(m->reward_rate > 0.0)) continue;
    // the reward per step of the other modes, weighted by their steps.
    double reward = 0.0, steps = 0.0;
    for (const io::ModeFeedback& o : c.feedback->modes) {
      if (o.name == m->name || o.steps == 0 || !std::isfinite(o.reward_rate)) continue;
      reward += o.occupancy * o.reward_rate;
      steps += o.occupancy;
    }
    const double rest_rate = steps > 0.0 ? reward / steps : 0.0;
    if (m->reward_rate < 1.25 * rest_rate) continue;
    if (m->cost_share < std::max(m->occupancy, 0.25)) continue;
    const double score = m->cost_share * m->reward_rate;
    if (score > best_score) {
      best_score = score;
      best = static_cast<int>(i);
    }
  }
  return best;
}

std::string Cheapen(Design* d, const MutationContext& c) {
  const int mi = CheapenTarget(*d, c);
  if (mi < 0) return "";
  Mode& mode = d->modes[mi];
  const io::ModeFeedback& fb = *c.feedback->Mode(mode.name);
  const std::string why = "cheapen: mode '" + mode.name + "' earns " +
                          FormatNumber(RoundSignificant(fb.reward_rate)) + " reward/step at " +
                          Percent(fb.cost_share) + " of the cost: ";
  const double base = CostOf(*c.task, mode, c.cost_structure);
  bool others_sense = false;
  for (const Mode& m : d->modes) others_sense |= &m != &mode && !m.sensors.empty();

  // blind, a quarter of the time, when another mode still senses.
  if (others_sense && c.rng->Uniform() < 0.25) {
    mode.sensors.clear();
    return why + "made blind";
  }
  // a cheaper parameter of one of its sensors.
  for (int attempt = 0; attempt < 16; ++attempt) {
    Mode m = mode;
    const size_t si = c.rng->Below(m.sensors.size());
    const SensorType* type = TypeOf(*c.task, m.sensors[si].type);
    if (type == nullptr || type->params.empty()) continue;
    const ParamSpec& spec = type->params[c.rng->Below(type->params.size())];
    const std::string change = PerturbParam(spec, &m.sensors[si], c.rng);
    if (change.empty()) continue;
    const double cost = CostOf(*c.task, m, c.cost_structure);
    if (std::isfinite(cost) && cost < base) {
      mode.sensors = m.sensors;
      return why + m.sensors[si].type + " " + change;
    }
  }
  // one sensor fewer.
  if (mode.sensors.size() > 1) {
    const size_t si = c.rng->Below(mode.sensors.size());
    const std::string type = mode.sensors[si].type;
    mode.sensors.erase(mode.sensors.begin() + static_cast<long>(si));
    return why + "drops its " + type;
  }
  if (!others_sense) return "";
  mode.sensors.clear();
  return why + "made blind";
}

}  // namespace lemca::jobs::detail
