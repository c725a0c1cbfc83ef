// Schema and domain checks of a design against its task; the probe checks are in probes.cc.
#include "engine/design/validate.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <set>

#include "engine/core/check.h"
#include "engine/core/spellcheck.h"
#include "engine/core/text.h"
#include "engine/core/yaml_io.h"
#include "engine/design/design_yaml.h"
#include "engine/design/limits.h"
#include "engine/design/predicate.h"
#include "engine/design/probes.h"
#include "engine/design/task_info.h"

namespace lemca {

namespace {

using text::Join;

// an omitted optional parameter takes its ParamSpec default.
void FillDefault(const ParamSpec& spec, SensorSpec* sensor) {
  if (spec.required || sensor->numbers.count(spec.name) || sensor->lists.count(spec.name) ||
      sensor->strings.count(spec.name)) {
    return;
  }
  switch (spec.kind) {
    case ParamSpec::Kind::kReal:
    case ParamSpec::Kind::kInt:
      sensor->numbers[spec.name] = spec.default_number;
      break;
    case ParamSpec::Kind::kRealList:
      sensor->lists[spec.name] = spec.default_list;
      break;
    case ParamSpec::Kind::kString:
      sensor->strings[spec.name] = spec.default_string;
      break;
  }
}

// every omitted optional parameter of a sensor of a known type.
void FillDefaults(const TaskInfo& task, SensorSpec* sensor) {
  for (const SensorType& type : task.sensor_types()) {
    if (type.type != sensor->type) continue;
    for (const ParamSpec& spec : type.params) FillDefault(spec, sensor);
  }
}

// every omitted optional parameter of a mode's sensors and planner.
void FillModeDefaults(const TaskInfo& task, Mode* mode) {
  for (SensorSpec& sensor : mode->sensors) FillDefaults(task, &sensor);
  if (!mode->planner) return;
  for (const ParamSpec& spec : task.planner_params()) {
    if (!spec.required && !mode->planner->numbers.count(spec.name)) {
      mode->planner->numbers[spec.name] = spec.default_number;
    }
  }
}

// the parameters of one sensor or planner, whatever their source.
struct Params {
  const std::map<std::string, double>* numbers = nullptr;
  const std::map<std::string, std::vector<double>>* lists = nullptr;
  const std::map<std::string, std::string>* strings = nullptr;
  const std::map<std::string, Mark>* marks = nullptr;
  Mark mark;
};

class Checker {
 public:
  Checker(const Design& d, const TaskInfo& task, std::vector<Diagnostic>* out)
      : d_(d), task_(task), out_(out) {}

  void Add(Mark mark, std::string message) {
    out_->push_back(Diagnostic{d_.path, mark, std::move(message)});
  }

  // true when the mode machine can be built (unique mode names that resolve, predicates that
  // compile), so the probe checks can run whatever else is wrong.
  bool Run() {
    CheckModes();
    const size_t before = out_->size();
    CheckTransitions();
    CheckInitial();
    CheckPredicates();
    // a design over a limit is not probed: its cost is the problem, not its predicates.
    return unique_names_ && !over_limits_ && out_->size() == before;
  }

 private:
  void CheckModes() {
    if (d_.modes.empty()) Add(MarkOf("modes"), "modes: at least one mode is required");
    if (d_.modes.size() > static_cast<size_t>(kMaxModes)) {
      Add(MarkOf("modes"), "modes: " + std::to_string(d_.modes.size()) +
                               " modes, more than the limit of " + std::to_string(kMaxModes) +
                               " (monitor heads grow with the square of the mode count)");
      over_limits_ = true;
    }
    std::set<std::string> seen;
    for (const Mode& mode : d_.modes) {
      const std::string what = "modes." + mode.name;
      mode_names_.push_back(mode.name);
      if (mode.sensors.size() > static_cast<size_t>(kMaxSensorsPerMode)) {
        Add(mode.mark, what + ": " + std::to_string(mode.sensors.size()) +
                           " sensors, more than the limit of " +
                           std::to_string(kMaxSensorsPerMode) + " per mode");
        over_limits_ = true;
      }
      if (!IsValidModeName(mode.name)) {
        Add(mode.mark, "modes: mode name '" + mode.name +
                           "' must start with a letter or '_' and contain only letters, "
                           "digits, '_' and '-' (at most 64 characters)");
      }
      if (!seen.insert(mode.name).second) {
        Add(mode.mark, what + ": duplicate mode name");
        unique_names_ = false;
      }
      const size_t before = out_->size();
      for (size_t i = 0; i < mode.sensors.size(); ++i) {
        CheckSensor(mode.sensors[i], what + ".sensors[" + std::to_string(i) + "]");
      }
      CheckPlanner(mode, what);
      if (out_->size() > before) continue;
      // mode-level rules of the task see the mode complete, as ModeCost will.
      Mode complete = mode;
      FillModeDefaults(task_, &complete);
      Report(mode.mark, what + ": ", [&] { return task_.CheckMode(complete); });
    }
  }

  // runs a task's check; its message (or a lemca::Error it throws) becomes a diagnostic.
  template <typename F>
  void Report(Mark mark, const std::string& prefix, F check) {
    std::string problem;
    try {
      problem = check();
    } catch (const Error& e) {
      problem = e.what();
    }
    if (!problem.empty()) Add(mark, prefix + problem);
  }

  void CheckSensor(const SensorSpec& sensor, const std::string& what) {
    std::vector<std::string> types;
    const SensorType* type = nullptr;
    for (const SensorType& t : task_.sensor_types()) {
      types.push_back(t.type);
      if (t.type == sensor.type) type = &t;
    }
    if (type == nullptr) {
      Add(sensor.mark, what + ": " + UnknownName("sensor type", sensor.type, types));
      return;
    }
    const Params params{&sensor.numbers, &sensor.lists, &sensor.strings, &sensor.marks,
                        sensor.mark};
    if (!CheckParams(params, type->params, what + ": " + sensor.type + ": ")) return;
    // cross-parameter checks see the parameters complete, as ModeCost will.
    SensorSpec complete = sensor;
    FillDefaults(task_, &complete);
    Report(sensor.mark, what + ": " + sensor.type + ": ",
           [&] { return task_.CheckSensor(complete); });
  }

  void CheckPlanner(const Mode& mode, const std::string& what) {
    const std::vector<ParamSpec>& specs = task_.planner_params();
    if (specs.empty()) {
      if (mode.planner) {
        Add(mode.planner->mark,
            what + ".planner: task " + std::string(task_.name()) + " has no planner");
      }
      return;
    }
    if (!mode.planner) {
      Add(mode.mark, what + ": planner is required for task " + std::string(task_.name()));
      return;
    }
    const Params params{&mode.planner->numbers, nullptr, nullptr, &mode.planner->marks,
                        mode.planner->mark};
    CheckParams(params, specs, what + ".planner: ");
  }

  // unknown, missing, wrong-kind and out-of-domain parameters; true when all are fine.
  bool CheckParams(const Params& p, const std::vector<ParamSpec>& specs,
                   const std::string& prefix) {
    const size_t before = out_->size();
    std::vector<std::string> names;
    for (const ParamSpec& spec : specs) names.push_back(spec.name);
    const auto mark_of = [&](const std::string& name) {
      const auto it = p.marks->find(name);
      return it == p.marks->end() ? p.mark : it->second;
    };
    const auto unknown = [&](const std::string& name) {
      if (std::find(names.begin(), names.end(), name) == names.end()) {
        Add(mark_of(name), prefix + UnknownName("parameter", name, names));
      }
    };
    for (const auto& [name, v] : *p.numbers) unknown(name);
    if (p.lists)
      for (const auto& [name, v] : *p.lists) unknown(name);
    if (p.strings)
      for (const auto& [name, v] : *p.strings) unknown(name);

    for (const ParamSpec& spec : specs) {
      const std::string quoted = "'" + spec.name + "'";
      const Mark mark = mark_of(spec.name);
      const auto number = p.numbers->find(spec.name);
      const bool has_number = number != p.numbers->end();
      const bool has_list = p.lists && p.lists->count(spec.name) > 0;
      const bool has_string = p.strings && p.strings->count(spec.name) > 0;
      if (!has_number && !has_list && !has_string) {
        if (spec.required) Add(p.mark, prefix + "missing required parameter " + quoted);
        continue;
      }
      const std::string got = has_number ? FormatNumber(number->second)
                              : has_list ? std::string("a list")
                                         : "'" + p.strings->at(spec.name) + "'";
      switch (spec.kind) {
        case ParamSpec::Kind::kReal:
        case ParamSpec::Kind::kInt: {
          const bool integer = spec.kind == ParamSpec::Kind::kInt;
          if (!has_number || (integer && number->second != std::floor(number->second))) {
            Add(mark, prefix + quoted + " must be " + (integer ? "an integer" : "a number") +
                          ", got " + got);
          } else {
            CheckNumber(spec, number->second, quoted, mark, prefix);
          }
          break;
        }
        case ParamSpec::Kind::kRealList:
          if (!has_list) {
            Add(mark, prefix + quoted + " must be a list of numbers, got " + got);
          } else {
            const std::vector<double>& list = p.lists->at(spec.name);
            for (size_t i = 0; i < list.size(); ++i) {
              CheckNumber(spec, list[i], "'" + spec.name + "[" + std::to_string(i) + "]'", mark,
                          prefix);
            }
          }
          break;
        case ParamSpec::Kind::kString:
          if (!has_string) {
            Add(mark, prefix + quoted + " must be a string, got " + got);
          } else if (!spec.choices.empty()) {
            const std::string& value = p.strings->at(spec.name);
            if (std::find(spec.choices.begin(), spec.choices.end(), value) == spec.choices.end()) {
              Add(mark, prefix + quoted + " = '" + value + "' is not one of " + Join(spec.choices));
            }
          }
          break;
      }
    }
    return out_->size() == before;
  }

  // a numeric value against the domain: `allowed` when given, and [lo, hi] unless both are 0.
  void CheckNumber(const ParamSpec& spec, double value, const std::string& name, Mark mark,
                   const std::string& prefix) {
    if (!spec.allowed.empty()) {
      const bool found = std::any_of(spec.allowed.begin(), spec.allowed.end(), [&](double a) {
        return std::abs(a - value) <= 1e-12 * std::max(1.0, std::abs(a));
      });
      if (!found) {
        std::vector<std::string> allowed;
        for (double a : spec.allowed) allowed.push_back(FormatNumber(a));
        Add(mark, prefix + name + " = " + FormatNumber(value) + " is not one of " + Join(allowed));
        return;
      }
    }
    const bool bounded = spec.lo <= spec.hi && !(spec.lo == 0.0 && spec.hi == 0.0);
    if (bounded && (value < spec.lo || value > spec.hi)) {
      Add(mark, prefix + name + " = " + FormatNumber(value) + " is outside [" +
                    FormatNumber(spec.lo) + ", " + FormatNumber(spec.hi) + "]");
    }
  }

  void CheckTransitions() {
    for (size_t i = 0; i < d_.transitions.size(); ++i) {
      const Transition& t = d_.transitions[i];
      const std::string what = "transitions[" + std::to_string(i) + "]";
      if (d_.ModeIndex(t.from) < 0) {
        Add(t.from_mark, what + ".from: " + UnknownName("mode", t.from, mode_names_));
      }
      if (d_.ModeIndex(t.to) < 0) {
        Add(t.to_mark, what + ".to: " + UnknownName("mode", t.to, mode_names_));
      }
    }
  }

  void CheckInitial() {
    if (d_.initial.empty()) Add(MarkOf("initial"), "initial: at least one rule is required");
    for (size_t i = 0; i < d_.initial.size(); ++i) {
      const InitialRule& rule = d_.initial[i];
      const std::string what = "initial[" + std::to_string(i) + "]";
      if (d_.ModeIndex(rule.mode) < 0) {
        Add(rule.mode_mark, what + ".mode: " + UnknownName("mode", rule.mode, mode_names_));
      }
      if (rule.when.empty() && i + 1 < d_.initial.size()) {
        Add(rule.mark, what + ": only the last rule may omit 'when'");
      }
    }
  }

  void CheckPredicates() {
    std::vector<std::string> names;
    for (const VariableSpec& v : task_.variables()) names.push_back(v.name);
    std::vector<double> values(names.size(), 0.0);
    const auto check = [&](const std::string& text, Mark mark, const std::string& what) {
      Predicate predicate;
      PredicateError error;
      if (!predicate.Compile(text, names, values.data(), &error)) {
        Add(OffsetMark(mark, error.offset), what + ": predicate: " + error.message);
      }
    };
    for (size_t i = 0; i < d_.transitions.size(); ++i) {
      const Transition& t = d_.transitions[i];
      check(t.when, t.when_mark, "transitions[" + std::to_string(i) + "].when");
    }
    for (size_t i = 0; i < d_.initial.size(); ++i) {
      const InitialRule& rule = d_.initial[i];
      if (!rule.when.empty()) {
        check(rule.when, rule.when_mark, "initial[" + std::to_string(i) + "].when");
      }
    }
  }

  Mark MarkOf(const std::string& key) const {
    const auto it = d_.marks.find(key);
    return it == d_.marks.end() ? Mark{} : it->second;
  }

  const Design& d_;
  const TaskInfo& task_;
  std::vector<Diagnostic>* out_;
  std::vector<std::string> mode_names_;
  bool unique_names_ = true;
  bool over_limits_ = false;
};

}  // namespace

std::string Diagnostic::ToString() const { return Located(path, mark, message); }

std::vector<Diagnostic> ValidateDesign(const Design& d, const TaskInfo& task) {
  std::vector<Diagnostic> out;
  if (Checker(d, task, &out).Run() && !d.modes.empty()) CheckOnProbes(d, task, &out);
  std::stable_sort(out.begin(), out.end(), [](const Diagnostic& a, const Diagnostic& b) {
    const int la = a.mark.line > 0 ? a.mark.line : INT_MAX;
    const int lb = b.mark.line > 0 ? b.mark.line : INT_MAX;
    return la != lb ? la < lb : a.mark.column < b.mark.column;
  });
  return out;
}

void ApplyDefaults(Design* d, const TaskInfo& task) {
  for (Mode& mode : d->modes) FillModeDefaults(task, &mode);
}

std::string Validation::Message() const {
  std::string out;
  for (const Diagnostic& diagnostic : diagnostics) {
    if (!out.empty()) out += "\n";
    out += diagnostic.ToString();
  }
  return out;
}

Validation ValidateDesignText(std::string_view text, const std::string& path,
                              const TaskLookup& lookup) {
  Validation v;
  try {
    v.design = ParseDesign(text, path);
  } catch (const Error& e) {
    v.diagnostics.push_back(Diagnostic{"", {}, e.what()});
    return v;
  } catch (const std::exception& e) {
    v.diagnostics.push_back(Diagnostic{path, {}, std::string("cannot parse: ") + e.what()});
    return v;
  }
  try {
    v.task = &lookup(v.design.task);
  } catch (const Error& e) {
    const auto it = v.design.marks.find("task");
    v.diagnostics.push_back(Diagnostic{path, it == v.design.marks.end() ? Mark{} : it->second,
                                       std::string("task: ") + e.what()});
    return v;
  }
  v.diagnostics = ValidateDesign(v.design, *v.task);
  if (v.ok()) ApplyDefaults(&v.design, *v.task);
  return v;
}

Validation ValidateDesignFile(const std::filesystem::path& path, const TaskLookup& lookup) {
  std::string text;
  try {
    text = ReadTextFile(path, YamlLimits{}.max_bytes);
  } catch (const Error& e) {
    Validation v;
    v.diagnostics.push_back(Diagnostic{"", {}, e.what()});
    return v;
  }
  return ValidateDesignText(text, path.string(), lookup);
}

Design LoadAndValidate(const std::filesystem::path& path, const TaskLookup& lookup,
                       const TaskInfo** task_out) {
  Validation v = ValidateDesignFile(path, lookup);
  if (!v.ok()) throw Error(v.Message());
  if (task_out != nullptr) *task_out = v.task;
  return std::move(v.design);
}

}  // namespace lemca
