#include "jobs/search/mutation_params.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/yaml_io.h"
#include "jobs/search/mutations.h"

namespace lemca::jobs::detail {
namespace {

using Kind = ParamSpec::Kind;

double Clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

// a neighbour in an explicit list of allowed values.
double NeighbourOf(const std::vector<double>& allowed, double v, Rng* rng) {
  std::vector<double> sorted = allowed;
  std::sort(sorted.begin(), sorted.end());
  size_t i = 0;
  while (i + 1 < sorted.size() && sorted[i] < v) ++i;
  if (sorted.size() == 1) return sorted[0];
  if (i == 0) return sorted[1];
  if (i + 1 == sorted.size() && sorted[i] <= v) return sorted[i - 1];
  return rng->Uniform() < 0.5 ? sorted[i - 1] : sorted[std::min(i + 1, sorted.size() - 1)];
}

// a wide positive domain (1e-6 .. 0.5, 1 .. 360) moves in log space.
bool LogScale(const ParamSpec& s) { return s.lo > 0 && s.hi / s.lo > 50; }

double DrawInDomain(const ParamSpec& s, Rng* rng) {
  if (!s.allowed.empty()) return s.allowed[rng->Below(s.allowed.size())];
  double v = LogScale(s) ? std::exp(rng->Uniform(std::log(s.lo), std::log(s.hi)))
                         : rng->Uniform(s.lo, s.hi);
  if (s.kind == Kind::kInt) return Clamp(std::round(v), std::ceil(s.lo), std::floor(s.hi));
  return Clamp(RoundSignificant(v), s.lo, s.hi);
}

// a list edge inside (lo, hi]: log-uniform over two decades below hi when lo is 0.
double DrawEdge(const ParamSpec& s, Rng* rng) {
  if (s.lo <= 0.0) return RoundSignificant(s.hi * std::pow(10.0, -2.0 * rng->Uniform()));
  return RoundSignificant(rng->Uniform(s.lo, s.hi));
}

std::vector<double> Normalised(std::vector<double> v, const ParamSpec& s) {
  std::vector<double> out;
  std::sort(v.begin(), v.end());
  for (double x : v) {
    if (!(x > s.lo || (s.lo != 0.0 && x == s.lo)) || x > s.hi) continue;
    if (out.empty() || x > out.back()) out.push_back(x);
  }
  return out;
}

}  // namespace

const SensorType* TypeOf(const TaskInfo& task, const std::string& type) {
  for (const SensorType& t : task.sensor_types()) {
    if (t.type == type) return &t;
  }
  return nullptr;
}

double CostOf(const TaskInfo& task, const Mode& mode, const std::string& cost_structure) {
  try {
    return task.ModeCost(mode, cost_structure);
  } catch (const std::exception&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

double NumberOf(const ParamSpec& spec, const SensorSpec& sensor) {
  auto it = sensor.numbers.find(spec.name);
  return it == sensor.numbers.end() ? spec.default_number : it->second;
}

std::vector<double> ListOf(const ParamSpec& spec, const SensorSpec& sensor) {
  auto it = sensor.lists.find(spec.name);
  return it == sensor.lists.end() ? spec.default_list : it->second;
}

std::string ListText(const std::vector<double>& values) {
  std::string s = "[";
  for (size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + FormatNumber(values[i]);
  return s + "]";
}

int PickWeighted(const std::vector<double>& weights, Rng* rng) {
  double total = 0.0;
  for (double w : weights) total += w;
  double u = rng->Uniform() * total;
  for (size_t i = 0; i < weights.size(); ++i) {
    if (weights[i] <= 0.0) continue;
    if (u < weights[i]) return static_cast<int>(i);
    u -= weights[i];
  }
  for (size_t i = weights.size(); i-- > 0;) {
    if (weights[i] > 0.0) return static_cast<int>(i);
  }
  return 0;
}

std::string PerturbParam(const ParamSpec& s, SensorSpec* sensor, Rng* rng) {
  if (s.kind == Kind::kRealList) return PerturbList(s, sensor, rng);
  if (s.kind == Kind::kString) {
    if (s.choices.size() < 2) return "";
    auto it = sensor->strings.find(s.name);
    const std::string old = it == sensor->strings.end() ? s.default_string : it->second;
    std::string next = old;
    while (next == old) next = s.choices[rng->Below(s.choices.size())];
    sensor->strings[s.name] = next;
    return s.name + " " + old + " -> " + next;
  }
  const double old = NumberOf(s, *sensor);
  double next = old;
  if (!s.allowed.empty()) {
    next = NeighbourOf(s.allowed, old, rng);
  } else if (s.kind == Kind::kInt) {
    const double lo = std::ceil(s.lo), hi = std::floor(s.hi);
    if (hi <= lo) return "";
    if (LogScale(s)) {
      next = std::round(old * std::exp(rng->Normal(0.0, 0.6)));
    } else {
      next = old + (rng->Uniform() < 0.5 ? -1.0 : 1.0) * (1.0 + static_cast<double>(rng->Below(2)));
    }
    next = Clamp(next, lo, hi);
    if (next == old) next = Clamp(old + (old < hi ? 1.0 : -1.0), lo, hi);
  } else {
    const double span = s.hi - s.lo;
    if (span <= 0.0) return "";
    if (LogScale(s)) {
      next = old * std::exp(rng->Normal(0.0, 0.8));
    } else if (s.lo >= 0.0 && old != s.lo && rng->Uniform() < 0.2) {
      next = s.lo;  // a noise-like parameter set back to its clean end
    } else {
      next = old + rng->Normal(0.0, 0.2 * span);
    }
    next = Clamp(RoundSignificant(next), s.lo, s.hi);
  }
  if (next == old) return "";
  sensor->numbers[s.name] = next;
  return s.name + " " + FormatNumber(old) + " -> " + FormatNumber(next);
}

std::string PerturbList(const ParamSpec& s, SensorSpec* sensor, Rng* rng) {
  const std::vector<double> old = ListOf(s, *sensor);
  std::vector<double> next = old;
  const double u = rng->Uniform();
  if (next.empty() || u < 0.4) {
    next.push_back(DrawEdge(s, rng));  // add an edge
  } else if (u < 0.7) {
    next.erase(next.begin() + static_cast<long>(rng->Below(next.size())));  // remove one
  } else {
    double& e = next[rng->Below(next.size())];  // move one
    e = RoundSignificant(e * std::exp(rng->Normal(0.0, 0.4)));
  }
  next = Normalised(next, s);
  if (next == old) return "";
  sensor->lists[s.name] = next;
  return s.name + " " + ListText(old) + " -> " + ListText(next);
}

bool AddListEdge(const ParamSpec& s, SensorSpec* sensor, double value) {
  std::vector<double> list = ListOf(s, *sensor);
  if (!(value > s.lo && value <= s.hi)) return false;
  if (std::find(list.begin(), list.end(), value) != list.end()) return false;
  list.push_back(value);
  sensor->lists[s.name] = Normalised(list, s);
  return true;
}

SensorSpec RandomSensor(const SensorType& type, Rng* rng) {
  SensorSpec sensor;
  sensor.type = type.type;
  for (const ParamSpec& s : type.params) {
    const bool keep_default = !s.required && rng->Uniform() < 0.5;
    switch (s.kind) {
      case Kind::kString:
        sensor.strings[s.name] = keep_default || s.choices.empty()
                                     ? s.default_string
                                     : s.choices[rng->Below(s.choices.size())];
        break;
      case Kind::kRealList: {
        std::vector<double> list = s.default_list;
        if (!keep_default) {
          const int n = 1 + static_cast<int>(rng->Below(3));
          for (int i = 0; i < n; ++i) list.push_back(DrawEdge(s, rng));
        }
        sensor.lists[s.name] = Normalised(list, s);
        break;
      }
      default:
        sensor.numbers[s.name] = keep_default ? s.default_number : DrawInDomain(s, rng);
    }
  }
  return sensor;
}

}  // namespace lemca::jobs::detail
