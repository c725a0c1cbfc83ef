// Predicates of transitions and initial rules (SPEC §3): pure expressions over a task's
// interpretable-state variables, compiled once with muParser and evaluated every env step.
//
//   operators  && || ! ?: < <= > >= == != + - * / ^ (unary - + !), parentheses
//   functions  abs sqrt exp log sin cos tan atan2 min max hypot clamp(x, lo, hi)
//   constants  pi
//
// Nothing else: no assignment, no strings, no ',' outside a call, no user functions. A
// predicate holds when its value is finite and not zero.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/design/design.h"

namespace mu {
class Parser;
}

namespace lemca {

constexpr size_t kMaxPredicateLength = 4096;  // characters

// Why a predicate did not compile; offset is the 0-based character it points at.
struct PredicateError {
  std::string message;
  int offset = 0;
};

const std::vector<std::string>& PredicateFunctions();
const std::vector<std::string>& PredicateConstants();

// `mark` moved right by `offset` characters (a predicate is one line); {0, 0} stays unknown.
Mark OffsetMark(Mark mark, int offset);

class Predicate {
 public:
  Predicate();
  ~Predicate();
  Predicate(Predicate&&) noexcept;
  Predicate& operator=(Predicate&&) noexcept;

  // Compiles `text` over variables names[i], read from values[i] at every Eval (the buffer
  // must outlive this predicate). On failure returns false and fills *error.
  bool Compile(std::string_view text, const std::vector<std::string>& names, double* values,
               PredicateError* error);

  // The value on the current contents of the bound buffer (comparisons give 0 or 1).
  // muParser evaluation is not thread-safe per parser: one Predicate per thread.
  double Eval() const;
  bool Holds() const;

  const std::string& text() const { return text_; }

 private:
  std::unique_ptr<mu::Parser> parser_;
  std::string text_;
};

// Compile, or throw lemca::Error "path:line:col: predicate: <message>" at the offending
// character (mark = the predicate's first character).
Predicate CompilePredicate(std::string_view text, const std::vector<std::string>& names,
                           double* values, const std::string& path, Mark mark);

}  // namespace lemca
