#include "engine/design/probes.h"

#include <algorithm>
#include <cctype>
#include <cfenv>
#include <cmath>
#include <cstdio>
#include <set>

#include "engine/core/rng.h"
#include "engine/core/yaml_io.h"
#include "engine/design/mode_machine.h"
#include "engine/design/predicate.h"
#include "engine/design/task_info.h"

namespace lemca {

namespace {

constexpr uint64_t kProbeSeed = 0x9e0be5eedULL;  // fixed: validation is deterministic
constexpr int kRandomProbes = 2048;
constexpr size_t kMaxGrid = 2048;
constexpr size_t kMaxInteresting = 96;  // values per variable
constexpr int kFlags = FE_DIVBYZERO | FE_INVALID | FE_OVERFLOW;

// the numeric literals of a predicate ("r < 0.01 && x > -2" gives 0.01 and 2).
void CollectLiterals(const std::string& text, std::vector<double>* out) {
  const auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  const auto name_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  };
  size_t i = 0;
  while (i < text.size()) {
    const bool starts =
        digit(text[i]) || (text[i] == '.' && i + 1 < text.size() && digit(text[i + 1]));
    if (!starts || (i > 0 && name_char(text[i - 1]))) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j < text.size() && (digit(text[j]) || text[j] == '.')) ++j;
    if (j < text.size() && (text[j] == 'e' || text[j] == 'E')) {
      size_t k = j + 1;
      if (k < text.size() && (text[k] == '+' || text[k] == '-')) ++k;
      if (k < text.size() && digit(text[k])) {
        j = k;
        while (j < text.size() && digit(text[j])) ++j;
      }
    }
    double value = 0.0;
    if (ScanNumber(text.substr(i, j - i), &value) == NumberText::kNumber) out->push_back(value);
    i = j;
  }
}

// endpoints, midpoint, 0, and each literal (either sign) with its close neighbours, in range.
std::vector<double> InterestingValues(const VariableSpec& v, const std::vector<double>& literals) {
  std::vector<double> values = {v.lo, v.hi, 0.5 * (v.lo + v.hi)};
  if (v.lo < 0.0 && v.hi > 0.0) values.push_back(0.0);
  for (double c : literals) {
    for (double t : {c, -c}) {
      const double step = t == 0.0 ? 1e-9 : std::abs(t) * 1e-6;
      for (double u : {t, t - step, t + step}) {
        if (u >= v.lo && u <= v.hi) values.push_back(u);
      }
    }
  }
  std::vector<double> unique;
  for (double x : values) {
    if (unique.size() >= kMaxInteresting) break;
    if (std::find(unique.begin(), unique.end(), x) == unique.end()) unique.push_back(x);
  }
  return unique;
}

// evenly spaced levels of every variable (plus 0), as many as keep the product small.
void AppendGrid(const std::vector<VariableSpec>& vars, std::vector<double>* out) {
  for (int n = 9; n >= 2; --n) {
    std::vector<std::vector<double>> levels;
    size_t product = 1;
    for (const VariableSpec& v : vars) {
      std::vector<double> l;
      for (int i = 0; i < n; ++i) l.push_back(v.lo + (v.hi - v.lo) * i / (n - 1));
      if (v.lo < 0.0 && v.hi > 0.0) l.push_back(0.0);
      if (v.lo == v.hi) l = {v.lo};
      product *= l.size();
      levels.push_back(std::move(l));
      if (product > kMaxGrid) break;
    }
    if (product > kMaxGrid) continue;
    std::vector<size_t> index(vars.size(), 0);
    for (size_t p = 0; p < product; ++p) {
      for (size_t k = 0; k < vars.size(); ++k) out->push_back(levels[k][index[k]]);
      for (size_t k = 0; k < vars.size() && ++index[k] == levels[k].size(); ++k) index[k] = 0;
    }
    return;
  }
}

std::string Describe(const std::vector<VariableSpec>& vars, const double* state) {
  std::string out;
  for (size_t i = 0; i < vars.size(); ++i) {
    char number[32];
    std::snprintf(number, sizeof(number), "%.6g", state[i]);
    if (i > 0) out += ", ";
    out += vars[i].name + "=" + number;
  }
  return out;
}

std::string Reason(int flags, double value) {
  if (flags & FE_DIVBYZERO) return "division by zero or log(0)";
  if (flags & FE_INVALID) return "invalid operation (such as sqrt(-1), log(-1) or 0/0)";
  if (flags & FE_OVERFLOW) return "overflow to infinity";
  return std::string("value is ") + (std::isnan(value) ? "nan" : "infinite");
}

}  // namespace

std::vector<double> ProbeStates(const TaskInfo& task, const Design& d) {
  const std::vector<VariableSpec>& vars = task.variables();
  std::vector<double> states;
  if (vars.empty()) return states;
  AppendGrid(vars, &states);

  std::vector<double> literals;
  for (const Transition& t : d.transitions) CollectLiterals(t.when, &literals);
  for (const InitialRule& r : d.initial) CollectLiterals(r.when, &literals);
  std::vector<std::vector<double>> interesting;
  for (const VariableSpec& v : vars) interesting.push_back(InterestingValues(v, literals));

  // half uniform draws, half interesting values, per coordinate.
  Rng rng(kProbeSeed, 0);
  for (int p = 0; p < kRandomProbes; ++p) {
    for (size_t k = 0; k < vars.size(); ++k) {
      if (rng.Uniform() < 0.5) {
        states.push_back(rng.Uniform(vars[k].lo, vars[k].hi));
      } else {
        states.push_back(interesting[k][rng.Below(interesting[k].size())]);
      }
    }
  }
  return states;
}

void CheckOnProbes(const Design& d, const TaskInfo& task, std::vector<Diagnostic>* out) {
  const std::vector<VariableSpec>& vars = task.variables();
  std::vector<std::string> names;
  for (const VariableSpec& v : vars) names.push_back(v.name);

  // each predicate on its own, to say which one misbehaves.
  struct Entry {
    Predicate predicate;
    Mark mark;
    std::string what;
    bool reported = false;
  };
  std::vector<double> buffer(std::max<size_t>(names.size(), 1), 0.0);
  std::vector<Entry> entries;
  for (size_t i = 0; i < d.transitions.size(); ++i) {
    const Transition& t = d.transitions[i];
    entries.push_back({CompilePredicate(t.when, names, buffer.data(), d.path, t.when_mark),
                       t.when_mark, "transitions[" + std::to_string(i) + "].when"});
  }
  for (size_t i = 0; i < d.initial.size(); ++i) {
    const InitialRule& r = d.initial[i];
    if (r.when.empty()) continue;
    entries.push_back({CompilePredicate(r.when, names, buffer.data(), d.path, r.when_mark),
                       r.when_mark, "initial[" + std::to_string(i) + "].when"});
  }
  const ModeMachine machine(d, task);

  const std::vector<double> states = ProbeStates(task, d);
  const size_t width = vars.size();
  const size_t count = width == 0 ? 1 : states.size() / width;
  std::set<int> initial_modes;
  std::vector<std::set<int>> edges(d.modes.size());
  bool coverage_reported = false;
  for (size_t p = 0; p < count; ++p) {
    const double* state = width == 0 ? buffer.data() : states.data() + p * width;
    std::copy(state, state + width, buffer.begin());
    for (Entry& e : entries) {
      if (e.reported) continue;
      std::feclearexcept(kFlags);
      const double value = e.predicate.Eval();
      const int flags = std::fetestexcept(kFlags);
      if (flags != 0 || !std::isfinite(value)) {
        out->push_back({d.path, e.mark,
                        e.what + ": " + Reason(flags, value) + " at the probe state " +
                            Describe(vars, state)});
        e.reported = true;
      }
    }
    const int initial = machine.TryInitial(state);
    if (initial >= 0) {
      initial_modes.insert(initial);
    } else if (!coverage_reported) {
      const auto it = d.marks.find("initial");
      out->push_back({d.path, it == d.marks.end() ? Mark{} : it->second,
                      "initial: no rule holds at the probe state " + Describe(vars, state) +
                          "; end the rules with one without 'when'"});
      coverage_reported = true;
    }
    for (int m = 0; m < machine.num_modes(); ++m) {
      const int next = machine.Next(m, state);
      if (next != m) edges[m].insert(next);
    }
  }
  std::feclearexcept(kFlags);

  // reachable = closure of the initial modes under the transitions that fired.
  std::vector<bool> reachable(d.modes.size(), false);
  std::vector<int> stack(initial_modes.begin(), initial_modes.end());
  for (int m : stack) reachable[m] = true;
  while (!stack.empty()) {
    const int m = stack.back();
    stack.pop_back();
    for (int next : edges[m]) {
      if (!reachable[next]) {
        reachable[next] = true;
        stack.push_back(next);
      }
    }
  }
  for (size_t m = 0; m < d.modes.size(); ++m) {
    if (reachable[m]) continue;
    out->push_back({d.path, d.modes[m].mark,
                    "modes." + d.modes[m].name +
                        ": mode can never be entered: no initial rule selects it and no "
                        "transition from a reachable mode into it holds on any probe state"});
  }
}

}  // namespace lemca
