#include "jobs/search/mutations.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <regex>

#include "engine/core/check.h"
#include "engine/core/spellcheck.h"
#include "engine/core/yaml_io.h"
#include "jobs/search/feedback_moves.h"
#include "jobs/search/mutation_params.h"

namespace lemca::jobs {

using detail::CostOf;
using detail::PickWeighted;
using detail::TypeOf;

double RoundSignificant(double x, int digits) {
  if (x == 0.0 || !std::isfinite(x)) return x;
  const double scale = std::pow(10.0, digits - 1 - std::floor(std::log10(std::fabs(x))));
  return std::round(x * scale) / scale;
}

std::vector<Literal> FindLiterals(const std::string& p) {
  std::vector<Literal> out;
  size_t i = 0;
  while (i < p.size()) {
    const bool starts =
        std::isdigit(static_cast<unsigned char>(p[i])) ||
        (p[i] == '.' && i + 1 < p.size() && std::isdigit(static_cast<unsigned char>(p[i + 1])));
    const bool after_name = i > 0 && (std::isalnum(static_cast<unsigned char>(p[i - 1])) ||
                                      p[i - 1] == '_' || p[i - 1] == '.');
    if (!starts || after_name) {
      ++i;
      continue;
    }
    char* end = nullptr;
    const double v = std::strtod(p.c_str() + i, &end);
    const size_t len = static_cast<size_t>(end - (p.c_str() + i));
    out.push_back({i, len, v});
    i += len;
  }
  return out;
}

std::vector<ThresholdHint> ThresholdHints(const TaskInfo& task) {
  std::vector<ThresholdHint> hints;
  for (const VariableSpec& v : task.variables()) {
    const std::regex pattern("\\b" + v.name +
                             "\\s*(<=|>=|<|>)\\s*([0-9]*\\.?[0-9]+(?:[eE][-+]?[0-9]+)?)");
    for (std::sregex_iterator it(v.doc.begin(), v.doc.end(), pattern), end; it != end; ++it) {
      const double value = std::strtod((*it)[2].str().c_str(), nullptr);
      if (value <= v.lo || value >= v.hi) continue;
      hints.push_back({v.name, (*it)[1].str().substr(0, 1), value});
    }
  }
  return hints;
}

namespace {

const VariableSpec* FindVariable(const TaskInfo& task, const std::string& name) {
  for (const VariableSpec& v : task.variables()) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

std::string UniqueModeName(const Design& d, const std::string& base) {
  std::string name = base;
  for (int k = 2; d.ModeIndex(name) >= 0; ++k) name = base + "_" + std::to_string(k);
  return name;
}

// a random mode index, weighted towards modes that pay for sensing when `with_sensors`.
int PickMode(const Design& d, Rng* rng, bool with_sensors) {
  std::vector<double> w;
  for (const Mode& m : d.modes) w.push_back(!with_sensors || !m.sensors.empty() ? 1.0 : 0.0);
  double total = 0.0;
  for (double x : w) total += x;
  if (total == 0.0) return -1;
  return PickWeighted(w, rng);
}

// a variant of `mode` (parameters moved) whose cost moved in `direction` (-1 cheaper, +1
// richer, 0 any change); `what` gets the change. False when no draw went that way.
bool DirectedVariant(const Mode& mode, const MutationContext& c, Mode* out, std::string* what,
                     bool lists_only = false, const std::string& only_param = "") {
  const double base = CostOf(*c.task, mode, c.cost_structure);
  Mode neutral;
  std::string neutral_what;
  for (int attempt = 0; attempt < 16; ++attempt) {
    if (mode.sensors.empty()) return false;
    Mode m = mode;
    const size_t si = c.rng->Below(m.sensors.size());
    SensorSpec& sensor = m.sensors[si];
    const SensorType* type = TypeOf(*c.task, sensor.type);
    if (!type || type->params.empty()) continue;
    std::vector<const ParamSpec*> params;
    for (const ParamSpec& p : type->params) {
      if (lists_only && p.kind != ParamSpec::Kind::kRealList) continue;
      if (!only_param.empty() && p.name != only_param) continue;
      params.push_back(&p);
    }
    if (params.empty()) continue;
    const ParamSpec& spec = *params[c.rng->Below(params.size())];
    const std::string change = detail::PerturbParam(spec, &sensor, c.rng);
    if (change.empty()) continue;
    const double cost = CostOf(*c.task, m, c.cost_structure);
    if (!std::isfinite(cost)) continue;
    const std::string label =
        sensor.type + (mode.sensors.size() > 1 ? "#" + std::to_string(si) : "") + " " + change;
    const double delta = cost - base;
    if (c.direction == 0 || (c.direction < 0 && delta < 0) || (c.direction > 0 && delta > 0)) {
      *out = m;
      *what = label;
      return true;
    }
    if (delta == 0 && neutral_what.empty()) {
      neutral = m;
      neutral_what = label;
    }
  }
  if (neutral_what.empty()) return false;
  *out = neutral;
  *what = neutral_what;
  return true;
}

Transition MakeTransition(const std::string& from, const std::string& to, const std::string& when) {
  Transition t;
  t.from = from;
  t.to = to;
  t.when = when;
  return t;
}

InitialRule MakeRule(const std::string& mode, const std::string& when) {
  InitialRule r;
  r.mode = mode;
  r.when = when;
  return r;
}

std::string Negate(const std::string& op) {
  if (op == "<") return ">=";
  if (op == "<=") return ">";
  if (op == ">") return "<=";
  return "<";
}

std::string And(const std::string& a, const std::string& b) {
  if (a.empty()) return b;
  return "(" + a + ") && (" + b + ")";
}

// ---- the operators ---------------------------------------------------------------------

std::string Perturb(Design* d, const MutationContext& c) {
  const int mi = PickMode(*d, c.rng, true);
  if (mi < 0) return "";
  Mode m;
  std::string what;
  if (!DirectedVariant(d->modes[mi], c, &m, &what)) return "";
  d->modes[mi].sensors = m.sensors;
  return "perturb: mode '" + d->modes[mi].name + "' " + what;
}

// a threshold on an interpretable variable for splitting `mode`: a quantile of the variable
// measured in the mode, a (scaled) hint from the task card, or a draw over the variable's
// range (log-uniform for distance-like variables that start at 0). `source` says which.
void DrawSplit(const MutationContext& c, const std::string& mode, std::string* var,
               std::string* lhs, std::string* op, double* t, std::string* source) {
  if (detail::MeasuredMode(c, mode) && c.rng->Uniform() < detail::kMeasuredShare &&
      detail::MeasuredSplit(c, mode, var, op, t, source)) {
    *lhs = *var;
    return;
  }
  source->clear();
  const auto hints = ThresholdHints(*c.task);
  if (!hints.empty() && c.rng->Uniform() < 0.7) {
    const ThresholdHint& h = hints[c.rng->Below(hints.size())];
    static const double kScales[] = {0.5, 0.75, 1.0, 1.0, 1.0, 1.5};
    const VariableSpec* v = FindVariable(*c.task, h.variable);
    *var = h.variable;
    *lhs = h.variable;
    *op = h.op;
    *t = RoundSignificant(std::clamp(h.value * kScales[c.rng->Below(6)], v->lo, v->hi));
    return;
  }
  std::vector<double> w;
  for (const VariableSpec& v : c.task->variables()) w.push_back(v.lo >= 0.0 ? 2.0 : 1.0);
  const VariableSpec& v = c.task->variables()[PickWeighted(w, c.rng)];
  *var = v.name;
  *lhs = v.name;
  const double span = v.hi - v.lo;
  if (v.lo >= 0.0) {
    *op = c.rng->Uniform() < 0.7 ? "<" : ">";
    *t = v.lo + span * std::pow(10.0, -3.0 * c.rng->Uniform());
  } else if (v.lo == -v.hi && c.rng->Uniform() < 0.5) {
    *lhs = "abs(" + v.name + ")";
    *op = "<";
    *t = v.hi * std::pow(10.0, -2.0 * c.rng->Uniform());
  } else {
    *op = c.rng->Uniform() < 0.5 ? "<" : ">";
    *t = c.rng->Uniform(v.lo + 0.05 * span, v.hi - 0.05 * span);
  }
  *t = RoundSignificant(*t);
}

// the cheapest sensor that still sees a distance threshold t: one of the mode's sensors with a
// list parameter (band edges) covering t, the list set to [t] and every integer parameter
// (sector counts, history) at its cheapest of the domain's low end and its current value.
// A mode that senses this way can see its own exit, which a blind mode cannot (its monitor
// reads a zero observation). False when no sensor of the mode has such a list or the result
// is not cheaper than `mode`.
bool MinimalDetector(const Mode& mode, double t, const MutationContext& c, Mode* out,
                     std::string* what) {
  const double base = CostOf(*c.task, mode, c.cost_structure);
  bool found = false;
  double best = base;
  for (const SensorSpec& s : mode.sensors) {
    const SensorType* type = TypeOf(*c.task, s.type);
    if (!type) continue;
    SensorSpec probe = s;
    bool has_list = false;
    for (const ParamSpec& p : type->params) {
      if (p.kind != ParamSpec::Kind::kRealList || t <= p.lo || t > p.hi) continue;
      probe.lists[p.name] = {t};
      has_list = true;
    }
    if (!has_list) continue;
    Mode m;
    m.name = mode.name;
    for (const ParamSpec& p : type->params) {
      if (p.kind != ParamSpec::Kind::kInt) continue;
      SensorSpec low = probe;
      low.numbers[p.name] = p.allowed.empty() ? p.lo : p.allowed.front();
      m.sensors = {probe};
      const double current = CostOf(*c.task, m, c.cost_structure);
      m.sensors = {low};
      if (CostOf(*c.task, m, c.cost_structure) < current) probe = low;
    }
    m.sensors = {probe};
    const double cost = CostOf(*c.task, m, c.cost_structure);
    if (std::isfinite(cost) && cost < best) {
      best = cost;
      *out = m;
      *what = s.type + " reduced to a detector of " + FormatNumber(t);
      found = true;
    }
  }
  return found;
}

std::string Split(Design* d, const MutationContext& c) {
  if (c.task->variables().empty()) return "";
  const int mi = PickMode(*d, c.rng, true);
  if (mi < 0) return "";
  std::string var, lhs, op, source;
  double t = 0.0;
  DrawSplit(c, d->modes[mi].name, &var, &lhs, &op, &t, &source);
  const std::string cond = lhs + " " + op + " " + FormatNumber(t);
  const std::string exit = lhs + " " + Negate(op) + " " + FormatNumber(t);
  const Mode parent_mode = d->modes[mi];

  // the new mode's sensing: blind or a cheaper variant when cheaper is wanted, else richer.
  Mode fresh;
  fresh.name = UniqueModeName(*d, var + (op == "<" ? "_low" : "_high"));
  std::string sensing = "blind";
  Mode variant;
  std::string what;
  MutationContext directed = c;
  directed.direction = c.direction > 0 ? 1 : -1;
  // a region where cheaper sensing is wanted below a distance threshold most often keeps only
  // a detector of that threshold (so it sees when it leaves), else it is often made blind.
  const VariableSpec* split_var = FindVariable(*c.task, var);
  const bool distance = split_var && split_var->lo >= 0.0 && lhs == var && op == "<";
  if (distance && c.direction <= 0 && c.rng->Uniform() < 0.5 &&
      MinimalDetector(parent_mode, t, c, &variant, &what)) {
    fresh.sensors = variant.sensors;
    sensing = "a detector (" + what + ")";
  } else if (const bool blind = c.direction < 0 ? c.rng->Uniform() < 0.7
                                                : c.direction == 0 && c.rng->Uniform() < 0.5;
             !blind && DirectedVariant(parent_mode, directed, &variant, &what)) {
    fresh.sensors = variant.sensors;
    sensing = "copy of '" + parent_mode.name + "' with " + what;
  }

  // transitions: into the new mode after the mode's own, back out, and the mode's exits.
  std::vector<Transition> added = {MakeTransition(parent_mode.name, fresh.name, cond),
                                   MakeTransition(fresh.name, parent_mode.name, exit)};
  for (const Transition& tr : d->transitions) {
    if (tr.from == parent_mode.name && tr.to != fresh.name) {
      added.push_back(MakeTransition(fresh.name, tr.to, tr.when));
    }
  }
  d->transitions.insert(d->transitions.end(), added.begin(), added.end());
  // initial rules: a state that would start in the mode and meets the condition starts new.
  std::vector<InitialRule> initial;
  if (d->initial.empty()) d->initial.push_back(MakeRule(d->modes.front().name, ""));
  for (const InitialRule& rule : d->initial) {
    if (rule.mode == parent_mode.name)
      initial.push_back(MakeRule(fresh.name, And(rule.when, cond)));
    initial.push_back(rule);
  }
  d->initial = initial;
  d->modes.insert(d->modes.begin() + mi + 1, fresh);

  std::string desc = "split: mode '" + parent_mode.name + "' at " + cond +
                     (source.empty() ? "" : " (" + source + ")") + "; new mode '" + fresh.name +
                     "' is " + sensing;
  // make the switch observable: a distance-like threshold (its variable starts at 0 or
  // above) becomes an edge of the outer mode's list parameters (band edges) whose domain
  // covers it.
  if (split_var && split_var->lo >= 0.0 && lhs == var && c.rng->Uniform() < 0.9) {
    for (SensorSpec& s : d->modes[mi].sensors) {
      const SensorType* type = TypeOf(*c.task, s.type);
      if (!type) continue;
      for (const ParamSpec& p : type->params) {
        if (p.kind == ParamSpec::Kind::kRealList && detail::AddListEdge(p, &s, t)) {
          desc += "; " + s.type + " " + p.name + " of '" + parent_mode.name + "' gain edge " +
                  FormatNumber(t);
        }
      }
    }
  }
  return desc;
}

std::string Merge(Design* d, const MutationContext& c) {
  const int n = static_cast<int>(d->modes.size());
  if (n < 2) return "";
  const int bi = static_cast<int>(c.rng->Below(n));
  int ai = static_cast<int>(c.rng->Below(n - 1));
  if (ai >= bi) ++ai;
  const std::string a = d->modes[ai].name, b = d->modes[bi].name;
  // b's transitions and rules now belong to a; self-loops and repeats are dropped.
  std::vector<Transition> transitions;
  for (Transition tr : d->transitions) {
    if (tr.from == b) tr.from = a;
    if (tr.to == b) tr.to = a;
    if (tr.from == tr.to) continue;
    bool repeat = false;
    for (const Transition& kept : transitions) {
      repeat |= kept.from == tr.from && kept.to == tr.to && kept.when == tr.when;
    }
    if (!repeat) transitions.push_back(tr);
  }
  std::vector<InitialRule> initial;
  for (InitialRule rule : d->initial) {
    if (rule.mode == b) rule.mode = a;
    if (!initial.empty() && initial.back().mode == rule.mode && rule.when.empty()) {
      initial.back().when.clear();
    } else {
      initial.push_back(rule);
    }
    if (initial.back().when.empty()) break;  // nothing after a catch-all is ever used
  }
  d->modes.erase(d->modes.begin() + bi);
  d->transitions = transitions;
  d->initial = initial;
  if (d->modes.size() == 1) {
    d->transitions.clear();
    d->initial = {MakeRule(d->modes.front().name, "")};
  }
  return "merge: mode '" + b + "' into '" + a + "'";
}

std::string Threshold(Design* d, const MutationContext& c) {
  struct Site {
    std::string* text;
    Literal literal;
    std::string mode;  // where the condition is read: the transition's source, the rule's mode
  };
  std::vector<Site> sites;
  for (Transition& tr : d->transitions) {
    for (const Literal& l : FindLiterals(tr.when)) {
      if (l.value != 0.0) sites.push_back({&tr.when, l, tr.from});
    }
  }
  for (InitialRule& rule : d->initial) {
    for (const Literal& l : FindLiterals(rule.when)) {
      if (l.value != 0.0) sites.push_back({&rule.when, l, rule.mode});
    }
  }
  if (sites.empty()) return "";
  const Site site = sites[c.rng->Below(sites.size())];
  const double old = site.literal.value;
  // a measured quantile of the variable in the mode, else a log-normal step.
  double next = old;
  std::string source;
  if (!(detail::MeasuredMode(c, site.mode) && c.rng->Uniform() < detail::kMeasuredShare &&
        detail::MeasuredThreshold(c, site.mode, *site.text, site.literal.offset, old, &next,
                                  &source))) {
    source.clear();
    next = RoundSignificant(old * std::exp(c.rng->Normal(0.0, 0.35)));
  }
  if (next == old) return "";
  const std::string next_text = FormatNumber(next);
  // usually every occurrence moves together (complementary conditions stay complementary).
  const bool all = c.rng->Uniform() < 0.7;
  std::map<std::string*, std::vector<Literal>> edits;
  for (const Site& s : sites) {
    if ((all && s.literal.value == old) ||
        (s.text == site.text && s.literal.offset == site.literal.offset)) {
      edits[s.text].push_back(s.literal);
    }
  }
  for (auto& [text, literals] : edits) {
    for (auto it = literals.rbegin(); it != literals.rend(); ++it) {
      text->replace(it->offset, it->length, next_text);
    }
  }
  // band edges at the old threshold follow it.
  if (all) {
    for (Mode& m : d->modes) {
      for (SensorSpec& s : m.sensors) {
        for (auto& [name, list] : s.lists) {
          for (double& e : list) {
            if (e == old && next > 0.0 && next <= 1.0) e = next;
          }
          std::sort(list.begin(), list.end());
        }
      }
    }
  }
  return "threshold: " + FormatNumber(old) + " -> " + next_text +
         (source.empty() ? "" : " (" + source + ")") + (all ? " (every use)" : " (one use)");
}

std::string Swap(Design* d, const MutationContext& c) {
  const int n = static_cast<int>(d->modes.size());
  if (n < 2) return "";
  const int ai = static_cast<int>(c.rng->Below(n));
  int bi = static_cast<int>(c.rng->Below(n - 1));
  if (bi >= ai) ++bi;
  Mode& a = d->modes[ai];
  Mode& b = d->modes[bi];
  if (a.sensors.empty() || c.rng->Uniform() < 0.5) {
    std::swap(a.sensors, b.sensors);
    return "swap: sensors of '" + a.name + "' and '" + b.name + "'";
  }
  const SensorSpec& s = a.sensors[c.rng->Below(a.sensors.size())];
  for (SensorSpec& t : b.sensors) {
    if (t.type == s.type) {
      t = s;
      return "swap: '" + b.name + "' takes the " + s.type + " of '" + a.name + "'";
    }
  }
  b.sensors.push_back(s);
  return "swap: '" + b.name + "' adds the " + s.type + " of '" + a.name + "'";
}

std::string Crossover(Design* d, const MutationContext& c) {
  if (c.donors.empty()) return "";
  const Design& donor = *c.donors[c.rng->Below(c.donors.size())];
  if (donor.modes.empty()) return "";
  // graft: the donor's mode structure with the parent's sensing in its costliest mode.
  if (donor.modes.size() > 1 && d->modes.size() == 1 && c.rng->Uniform() < 0.5) {
    Design child = donor;
    int costliest = 0;
    double best = -1.0;
    for (size_t i = 0; i < child.modes.size(); ++i) {
      const double cost = CostOf(*c.task, child.modes[i], c.cost_structure);
      if (cost > best) best = cost, costliest = static_cast<int>(i);
    }
    child.modes[costliest].sensors = d->modes.front().sensors;
    child.name = d->name;
    child.rationale = d->rationale;
    *d = child;
    return "crossover: structure of '" + donor.name + "' with this design's sensing in mode '" +
           child.modes[costliest].name + "'";
  }
  // transplant: one mode takes the sensors of one of the donor's modes.
  const Mode& from = donor.modes[c.rng->Below(donor.modes.size())];
  Mode& to = d->modes[c.rng->Below(d->modes.size())];
  if (from.sensors.empty() && d->modes.size() == 1) return "";
  to.sensors = from.sensors;
  return "crossover: mode '" + to.name + "' takes the sensors of '" + donor.name + "' mode '" +
         from.name + "'";
}

std::string History(Design* d, const MutationContext& c) {
  const int mi = PickMode(*d, c.rng, true);
  if (mi < 0) return "";
  Mode m;
  std::string what;
  if (!DirectedVariant(d->modes[mi], c, &m, &what, false, "history")) return "";
  d->modes[mi].sensors = m.sensors;
  return "history: mode '" + d->modes[mi].name + "' " + what;
}

std::string Bands(Design* d, const MutationContext& c) {
  const int mi = PickMode(*d, c.rng, true);
  if (mi < 0) return "";
  Mode m;
  std::string what;
  if (!DirectedVariant(d->modes[mi], c, &m, &what, true)) return "";
  d->modes[mi].sensors = m.sensors;
  return "bands: mode '" + d->modes[mi].name + "' " + what;
}

std::string Sensor(Design* d, const MutationContext& c) {
  const auto& library = c.task->sensor_types();
  if (library.empty()) return "";
  Mode& mode = d->modes[c.rng->Below(d->modes.size())];
  const double base = CostOf(*c.task, mode, c.cost_structure);
  for (int attempt = 0; attempt < 12; ++attempt) {
    Mode m = mode;
    std::string what;
    const double u = c.rng->Uniform();
    if (m.sensors.empty() || (u < 0.2 && m.sensors.size() < 2)) {
      const SensorSpec s = detail::RandomSensor(library[c.rng->Below(library.size())], c.rng);
      m.sensors.push_back(s);
      what = "adds a " + s.type;
    } else if (u < 0.6) {
      const size_t i = c.rng->Below(m.sensors.size());
      const SensorType& type = library[c.rng->Below(library.size())];
      const std::string old = m.sensors[i].type;
      m.sensors[i] = detail::RandomSensor(type, c.rng);
      what = "replaces its " + old + " by a " + type.type;
    } else {
      if (d->modes.size() == 1 && m.sensors.size() == 1) continue;  // a blind monolith is useless
      const size_t i = c.rng->Below(m.sensors.size());
      what = "drops its " + m.sensors[i].type;
      m.sensors.erase(m.sensors.begin() + static_cast<long>(i));
    }
    const double cost = CostOf(*c.task, m, c.cost_structure);
    if (!std::isfinite(cost)) continue;
    const double delta = cost - base;
    if (c.direction == 0 || (c.direction < 0 && delta < 0) || (c.direction > 0 && delta > 0)) {
      mode.sensors = m.sensors;
      return "sensor: mode '" + mode.name + "' " + what;
    }
  }
  return "";
}

}  // namespace

const std::vector<MutationOp>& MutationOps() {
  static const std::vector<MutationOp> ops = {
      {"perturb", Perturb},         {"split", Split}, {"merge", Merge},
      {"threshold", Threshold},     {"swap", Swap},   {"crossover", Crossover},
      {"history", History},         {"bands", Bands}, {"sensor", Sensor},
      {"cheapen", detail::Cheapen},
  };
  return ops;
}

const MutationOp& FindMutation(std::string_view name) {
  std::vector<std::string> names;
  for (const MutationOp& op : MutationOps()) {
    if (op.name == name) return op;
    names.push_back(op.name);
  }
  throw Error(UnknownName("mutation", name, names));
}

std::vector<double> MutationWeights(const Design& parent, bool explore, bool has_donors,
                                    bool can_cheapen) {
  // perturb split merge threshold swap crossover history bands sensor (cheapen)
  std::vector<double> w;
  if (parent.modes.size() <= 1) {
    w = explore ? std::vector<double>{0.15, 0.35, 0, 0, 0, 0.15, 0.05, 0.1, 0.2}
                : std::vector<double>{0.25, 0.4, 0, 0, 0, 0.08, 0.07, 0.1, 0.1};
  } else {
    w = explore ? std::vector<double>{0.15, 0.15, 0.1, 0.12, 0.1, 0.18, 0.05, 0.05, 0.1}
                : std::vector<double>{0.25, 0.1, 0.07, 0.2, 0.06, 0.1, 0.06, 0.08, 0.08};
  }
  if (!has_donors) w[5] = 0.0;
  w.push_back(can_cheapen ? 0.2 : 0.0);
  return w;
}

}  // namespace lemca::jobs
