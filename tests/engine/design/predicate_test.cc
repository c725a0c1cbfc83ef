#include "engine/design/predicate.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <ctime>

#include "engine/core/check.h"

using lemca::Predicate;
using lemca::PredicateError;

namespace {

const std::vector<std::string> kNames = {"x", "y", "r", "theta"};

// compiles `text` over x y r theta bound to `values`; REQUIREs success.
Predicate Compiled(const std::string& text, double* values) {
  Predicate p;
  PredicateError error;
  INFO(text);
  REQUIRE(p.Compile(text, kNames, values, &error));
  return p;
}

double Value(const std::string& text, double x, double y = 0, double r = 0, double theta = 0) {
  double values[4] = {x, y, r, theta};
  return Compiled(text, values).Eval();
}

// "offset: message" of a failed compile.
std::string Failure(const std::string& text) {
  double values[4] = {0, 0, 0, 0};
  Predicate p;
  PredicateError error;
  if (p.Compile(text, kNames, values, &error)) return "compiled";
  return std::to_string(error.offset) + ": " + error.message;
}

}  // namespace

TEST_CASE("predicate: operators follow C precedence", "[predicate]") {
  REQUIRE(Value("x < 1 && y > 2 || r == 3", 0, 0, 3) == 1);
  REQUIRE(Value("x < 1 && (y > 2 || r == 3)", 5, 0, 3) == 0);
  REQUIRE(Value("!(x < 1)", 2) == 1);
  REQUIRE(Value("!x", 0) == 1);
  REQUIRE(Value("!x < 1", 5) == 1);  // (!x) < 1
  REQUIRE(Value("x != 2 && x <= 3 && x >= 1", 2.5) == 1);
  REQUIRE(Value("x > 0 ? 10 : -10", -1) == -10);
  REQUIRE(Value("x > 0 ? y > 0 ? 1 : 2 : 3", 1, -1) == 2);
  REQUIRE(Value("-x^2", 3) == -9);
  REQUIRE(Value("2^3^2", 0) == 512);
  REQUIRE(Value("1 + 2 * 3 - 4 / 2", 0) == 5);
  REQUIRE(Value("+x - -y", 1, 2) == 3);
}

TEST_CASE("predicate: the function library", "[predicate]") {
  REQUIRE(Value("abs(x)", -2) == 2);
  REQUIRE(Value("sqrt(x)", 9) == 3);
  REQUIRE(Value("exp(log(x))", 2) == Approx(2));
  REQUIRE(Value("sin(pi / 2) + cos(0) + tan(0)", 0) == Approx(2));
  REQUIRE(Value("atan2(y, x)", 0, 1) == Approx(M_PI / 2));
  REQUIRE(Value("hypot(x, y)", 3, 4) == 5);
  REQUIRE(Value("clamp(x, -1, 1)", 7) == 1);
  REQUIRE(Value("clamp(x, -1, 1)", -7) == -1);
  REQUIRE(Value("clamp(x, -1, 1)", 0.5) == 0.5);
  REQUIRE(Value("min(x, y, r)", 3, 1, 2) == 1);
  REQUIRE(Value("max(x, y)", 3, 4) == 4);
}

TEST_CASE("predicate: holds means finite and non-zero", "[predicate]") {
  double values[4] = {0, 0, 0, 0};
  const Predicate div = Compiled("1 / r", values);
  REQUIRE(std::isinf(div.Eval()));
  REQUIRE_FALSE(div.Holds());
  const Predicate root = Compiled("sqrt(x)", values);
  values[0] = -1;
  REQUIRE(std::isnan(root.Eval()));
  REQUIRE_FALSE(root.Holds());
  values[0] = 4;
  REQUIRE(root.Holds());  // the variables are read through the bound buffer
  REQUIRE_FALSE(Compiled("x - 4", values).Holds());
}

TEST_CASE("predicate: names are checked with a suggestion", "[predicate]") {
  REQUIRE(Failure("rr < 0.01") ==
          "0: unknown variable 'rr' (did you mean 'r'?); known: x, y, r, theta, pi");
  REQUIRE(Failure("r < 1 && tehta > 0") ==
          "9: unknown variable 'tehta' (did you mean 'theta'?); known: x, y, r, theta, pi");
  REQUIRE(
      Failure("floor(x) > 1") ==
      "0: unknown function 'floor'; known: abs, sqrt, exp, log, sin, cos, tan, atan2, min, max, "
      "hypot, clamp");
  REQUIRE(
      Failure("atan3(y, x)") ==
      "0: unknown function 'atan3' (did you mean 'atan2'?); known: abs, sqrt, exp, log, sin, cos, "
      "tan, atan2, min, max, hypot, clamp");
  REQUIRE(Failure("sum(x, y) > 1") ==
          "0: unknown function 'sum'; known: abs, sqrt, exp, log, sin, cos, tan, atan2, min, max, "
          "hypot, clamp");
  REQUIRE(Failure("_pi > 3") ==
          "0: unknown variable '_pi' (did you mean 'pi'?); known: x, y, r, theta, pi");
  REQUIRE(Failure("r(1)") == "0: 'r' is a variable, not a function");
  REQUIRE(Failure("sqrt + 1") == "0: 'sqrt' is a function; call it as sqrt(...)");
}

TEST_CASE("predicate: only pure expressions", "[predicate]") {
  REQUIRE(Failure("x = 3") == "2: '=' is not allowed (compare with '==')");
  REQUIRE(Failure("x == 3 = 4") == "7: '=' is not allowed (compare with '==')");
  REQUIRE(Failure("x, y") == "1: ',' is only allowed between function arguments");
  REQUIRE(Failure("\"abc\"") == "0: strings are not allowed in predicates");
  REQUIRE(Failure("valueof('x')") ==
          "0: unknown function 'valueof'; known: abs, sqrt, exp, log, "
          "sin, cos, tan, atan2, min, max, hypot, clamp");
  REQUIRE(Failure("x & y") == "2: use '&&', not '&'");
  REQUIRE(Failure("x | y") == "2: use '||', not '|'");
  REQUIRE(Failure("x # y") == "2: unexpected character '#'");
  REQUIRE(Failure("x < 1; system(1)") == "5: unexpected character ';'");
  REQUIRE(Failure("x < \xcf\x80") == "4: unexpected byte 0xcf");
  REQUIRE(Failure("x < 1e400") == "4: number '1e400' is out of range");
  REQUIRE(Failure("x < 1.2.3") == "4: malformed number '1.2.3'");
}

TEST_CASE("predicate: grammar errors come from muParser with a position", "[predicate]") {
  REQUIRE(Failure("") == "0: predicate is empty");
  REQUIRE(Failure("x <") == "3: unexpected end of predicate");
  REQUIRE(Failure("(x < 1") == "6: missing ')'");
  REQUIRE(Failure("x < 1)") == "5: unexpected ')'");
  REQUIRE(Failure("sqrt(x, y)") == "9: too many arguments for 'sqrt'");
  REQUIRE(Failure("atan2(x)") == "7: too few arguments for 'atan2'");
  REQUIRE(Failure("x y") == "2: unexpected variable 'y'");
  REQUIRE(Failure("x < 1 : 2") == "7: ':' without a matching '?'");
  REQUIRE(Failure("x ? 1") == "2: '?' without a matching ':'");
  REQUIRE(Failure("!!x") == "2: unexpected operator '!'");
}

TEST_CASE("predicate: a 100 kB predicate is refused at once", "[predicate]") {
  std::string huge;
  for (int i = 0; i < 24999; ++i) huge += "x + ";
  huge += "10>0";  // 100000 characters
  const std::clock_t start = std::clock();
  REQUIRE(Failure(huge) == "0: predicate is 100000 characters; the limit is 4096");
  REQUIRE(static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC < 0.1);  // processor s
  // within the limit, deep nesting still compiles quickly.
  const std::string nested = std::string(2000, '(') + "x" + std::string(2000, ')') + " < 1";
  REQUIRE(Failure(nested) == "compiled");
}

TEST_CASE("predicate: CompilePredicate throws at the offending column", "[predicate]") {
  double values[4] = {0, 0, 0, 0};
  try {
    lemca::CompilePredicate("r < 0.01 && rr", kNames, values, "d.yaml", lemca::Mark{13, 42});
    FAIL("no throw");
  } catch (const lemca::Error& e) {
    REQUIRE(std::string(e.what()) ==
            "d.yaml:13:54: predicate: unknown variable 'rr' (did you mean 'r'?); known: x, y, r, "
            "theta, pi");
  }
}
