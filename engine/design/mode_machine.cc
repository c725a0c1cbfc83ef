#include "engine/design/mode_machine.h"

#include <algorithm>
#include <cstring>

#include "engine/core/check.h"
#include "engine/core/spellcheck.h"
#include "engine/core/yaml_io.h"
#include "engine/design/task_info.h"

namespace lemca {

ModeMachine::ModeMachine(const Design& design, const TaskInfo& task) {
  for (const Mode& mode : design.modes) mode_names_.push_back(mode.name);
  for (const VariableSpec& v : task.variables()) variable_names_.push_back(v.name);
  const auto index = [&](const std::string& name, Mark mark) {
    const int i = design.ModeIndex(name);
    if (i < 0) throw Error(Located(design.path, mark, UnknownName("mode", name, mode_names_)));
    return i;
  };

  // every predicate gets one slot; rules refer to slots by index.
  std::vector<Mark> marks;
  transitions_.resize(mode_names_.size());
  for (const Transition& t : design.transitions) {
    const int from = index(t.from, t.from_mark);
    transitions_[from].push_back(Rule{index(t.to, t.to_mark), static_cast<int>(texts_.size())});
    texts_.push_back(t.when);
    marks.push_back(t.when_mark);
  }
  for (const InitialRule& rule : design.initial) {
    Rule r{index(rule.mode, rule.mode_mark), -1};
    if (!rule.when.empty()) {
      r.predicate = static_cast<int>(texts_.size());
      texts_.push_back(rule.when);
      marks.push_back(rule.when_mark);
    }
    initial_.push_back(r);
  }
  Compile(design.path, marks);
}

ModeMachine::ModeMachine(const ModeMachine& other)
    : mode_names_(other.mode_names_),
      variable_names_(other.variable_names_),
      texts_(other.texts_),
      transitions_(other.transitions_),
      initial_(other.initial_) {
  Compile("", std::vector<Mark>(texts_.size()));
}

ModeMachine& ModeMachine::operator=(const ModeMachine& other) {
  if (this != &other) *this = ModeMachine(other);
  return *this;
}

void ModeMachine::Compile(const std::string& path, const std::vector<Mark>& marks) {
  buffer_.assign(variable_names_.size(), 0.0);
  predicates_.clear();
  predicates_.reserve(texts_.size());
  for (size_t i = 0; i < texts_.size(); ++i) {
    predicates_.push_back(
        CompilePredicate(texts_[i], variable_names_, buffer_.data(), path, marks[i]));
  }
}

void ModeMachine::Load(const double* vars) const {
  std::memcpy(buffer_.data(), vars, buffer_.size() * sizeof(double));
}

int ModeMachine::TryInitial(const double* vars) const {
  Load(vars);
  for (const Rule& rule : initial_) {
    if (rule.predicate < 0 || predicates_[rule.predicate].Holds()) return rule.target;
  }
  return -1;
}

int ModeMachine::Initial(const double* vars) const {
  const int mode = TryInitial(vars);
  if (mode >= 0) return mode;
  std::string state;
  for (size_t i = 0; i < variable_names_.size(); ++i) {
    if (i > 0) state += ", ";
    state += variable_names_[i] + "=" + FormatNumber(vars[i]);
  }
  throw Error("no initial rule holds at the state " + state);
}

int ModeMachine::Next(int mode, const double* vars) const {
  if (mode < 0 || mode >= num_modes()) {
    throw Error("mode index " + std::to_string(mode) + " is outside [0, " +
                std::to_string(num_modes() - 1) + "]");
  }
  const std::vector<Rule>& rules = transitions_[mode];
  if (rules.empty()) return mode;
  Load(vars);
  for (const Rule& rule : rules) {
    if (predicates_[rule.predicate].Holds()) return rule.target;
  }
  return mode;
}

}  // namespace lemca
