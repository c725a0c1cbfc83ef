// The mode state machine of a design (δ and ν of the paper's FSM): which mode an episode
// starts in and which mode follows each step, from the design's predicates over the task's
// interpretable-state variables. Called every env step, so it is compiled once and cheap.
#pragma once

#include <string>
#include <vector>

#include "engine/design/design.h"
#include "engine/design/predicate.h"

namespace lemca {

class TaskInfo;

class ModeMachine {
 public:
  // Compiles every predicate of `design` over task.variables(). Throws lemca::Error
  // ("path:line:col: ...") for an unknown mode name or a predicate that does not compile;
  // a design that passed ValidateDesign never throws.
  ModeMachine(const Design& design, const TaskInfo& task);

  // Copies recompile the predicates against the copy's own variable buffer, so each thread
  // (each TBB chunk) can own one: evaluation writes the buffer and is not thread-safe.
  ModeMachine(const ModeMachine& other);
  ModeMachine& operator=(const ModeMachine& other);
  ModeMachine(ModeMachine&&) noexcept = default;
  ModeMachine& operator=(ModeMachine&&) noexcept = default;
  ~ModeMachine() = default;
  ModeMachine Clone() const { return *this; }

  int num_modes() const { return static_cast<int>(mode_names_.size()); }
  int num_variables() const { return static_cast<int>(variable_names_.size()); }
  const std::vector<std::string>& mode_names() const { return mode_names_; }
  const std::vector<std::string>& variable_names() const { return variable_names_; }

  // The mode of the first initial rule that holds on `vars` (num_variables() values in
  // TaskInfo::variables() order); throws lemca::Error naming the state when none holds.
  int Initial(const double* vars) const;
  // Like Initial, but -1 when no rule holds.
  int TryInitial(const double* vars) const;

  // The target of the first transition out of `mode` whose predicate holds on `vars`, else
  // `mode`. A non-finite predicate value counts as false.
  int Next(int mode, const double* vars) const;

 private:
  struct Rule {
    int target = 0;
    int predicate = -1;  // index into predicates_; -1 = always
  };

  void Compile(const std::string& path, const std::vector<Mark>& marks);
  void Load(const double* vars) const;

  std::vector<std::string> mode_names_;
  std::vector<std::string> variable_names_;
  std::vector<std::string> texts_;              // predicate texts, index = Rule::predicate
  std::vector<std::vector<Rule>> transitions_;  // (num_modes) ordered rules out of each mode
  std::vector<Rule> initial_;
  mutable std::vector<double> buffer_;  // (num_variables) the predicates' inputs
  std::vector<Predicate> predicates_;
};

}  // namespace lemca
