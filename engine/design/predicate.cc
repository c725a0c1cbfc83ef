#include "engine/design/predicate.h"

#include <muParser.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>

#include "engine/core/check.h"
#include "engine/core/spellcheck.h"
#include "engine/core/yaml_io.h"

namespace lemca {

namespace {

// the whole function library; muParser's own built-ins are cleared first.
double Abs(double v) { return std::fabs(v); }
double Sqrt(double v) { return std::sqrt(v); }
double Exp(double v) { return std::exp(v); }
double Log(double v) { return std::log(v); }
double Sin(double v) { return std::sin(v); }
double Cos(double v) { return std::cos(v); }
double Tan(double v) { return std::tan(v); }
double Atan2(double y, double x) { return std::atan2(y, x); }
double Hypot(double x, double y) { return std::hypot(x, y); }
double Clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }
double Not(double v) { return std::isnan(v) ? v : (v == 0.0 ? 1.0 : 0.0); }
double Min(const double* v, int n) {
  double m = v[0];
  for (int i = 1; i < n; ++i) m = v[i] < m ? v[i] : m;
  return m;
}
double Max(const double* v, int n) {
  double m = v[0];
  for (int i = 1; i < n; ++i) m = v[i] > m ? v[i] : m;
  return m;
}

bool IsNameStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool IsNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool IsDigit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

bool Contains(const std::vector<std::string>& list, const std::string& s) {
  return std::find(list.begin(), list.end(), s) != list.end();
}

// the lexical pass: only the characters, names and operators of the language, with a
// message a designer can act on; muParser then checks the grammar.
bool Scan(std::string_view text, const std::vector<std::string>& names, PredicateError* error) {
  const auto fail = [&](size_t at, std::string message) {
    error->message = std::move(message);
    error->offset = static_cast<int>(at);
    return false;
  };
  const size_t n = text.size();
  int depth = 0;
  size_t i = 0;
  while (i < n) {
    const char c = text[i];
    const char next = i + 1 < n ? text[i + 1] : '\0';
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      ++i;
    } else if (IsDigit(c) || (c == '.' && IsDigit(next))) {
      size_t j = i;
      while (j < n && (IsDigit(text[j]) || text[j] == '.')) ++j;
      if (j < n && (text[j] == 'e' || text[j] == 'E')) {
        size_t k = j + 1;
        if (k < n && (text[k] == '+' || text[k] == '-')) ++k;
        if (k < n && IsDigit(text[k])) {
          j = k;
          while (j < n && IsDigit(text[j])) ++j;
        }
      }
      const std::string literal(text.substr(i, j - i));
      double value = 0.0;
      const NumberText kind = ScanNumber(literal, &value);
      if (kind == NumberText::kOutOfRange) {
        return fail(i, "number '" + literal + "' is out of range");
      }
      if (kind != NumberText::kNumber) return fail(i, "malformed number '" + literal + "'");
      i = j;
    } else if (IsNameStart(c)) {
      size_t j = i;
      while (j < n && IsNameChar(text[j])) ++j;
      const std::string name(text.substr(i, j - i));
      size_t k = j;
      while (k < n && (text[k] == ' ' || text[k] == '\t')) ++k;
      const bool called = k < n && text[k] == '(';
      if (called && !Contains(PredicateFunctions(), name)) {
        if (Contains(names, name)) return fail(i, "'" + name + "' is a variable, not a function");
        return fail(i, UnknownName("function", name, PredicateFunctions()));
      }
      if (!called && !Contains(names, name) && !Contains(PredicateConstants(), name)) {
        if (Contains(PredicateFunctions(), name)) {
          return fail(i, "'" + name + "' is a function; call it as " + name + "(...)");
        }
        std::vector<std::string> known = names;
        known.insert(known.end(), PredicateConstants().begin(), PredicateConstants().end());
        return fail(i, UnknownName("variable", name, known));
      }
      i = j;
    } else if (c == '=') {
      if (next != '=') return fail(i, "'=' is not allowed (compare with '==')");
      i += 2;
    } else if ((c == '<' || c == '>' || c == '!') && next == '=') {
      i += 2;
    } else if (c == '&' || c == '|') {
      if (next != c) return fail(i, std::string("use '") + c + c + "', not '" + c + "'");
      i += 2;
    } else if (c == '"' || c == '\'') {
      return fail(i, "strings are not allowed in predicates");
    } else if (c == ',' && depth == 0) {
      return fail(i, "',' is only allowed between function arguments");
    } else if (std::string_view("+-*/^()<>!?:,").find(c) != std::string_view::npos) {
      depth += c == '(' ? 1 : c == ')' ? -1 : 0;
      ++i;
    } else {
      const auto byte = static_cast<unsigned char>(c);
      if (byte >= 0x20 && byte < 0x7f)
        return fail(i, std::string("unexpected character '") + c + "'");
      static const char* digits = "0123456789abcdef";
      return fail(i, std::string("unexpected byte 0x") + digits[byte >> 4] + digits[byte & 15]);
    }
  }
  return true;
}

// muParser's grammar errors in the words of this language.
std::string Describe(const mu::ParserError& e) {
  const std::string token = e.GetToken();
  switch (e.GetCode()) {
    case mu::ecUNEXPECTED_EOF:
      return "unexpected end of predicate";
    case mu::ecUNEXPECTED_PARENS:
      return "unexpected '" + token + "'";
    case mu::ecMISSING_PARENS:
      return "missing ')'";
    case mu::ecTOO_MANY_PARAMS:
      return "too many arguments for '" + token + "'";
    case mu::ecTOO_FEW_PARAMS:
      return "too few arguments for '" + token + "'";
    case mu::ecUNEXPECTED_OPERATOR:
      return "unexpected operator '" + token + "'";
    case mu::ecUNEXPECTED_VAR:
      return "unexpected variable '" + token + "'";
    case mu::ecUNEXPECTED_VAL:
      return "unexpected value '" + token + "'";
    case mu::ecUNEXPECTED_FUN:
      return "unexpected function '" + token + "'";
    case mu::ecUNEXPECTED_ARG_SEP:
      return "unexpected ','";
    case mu::ecUNEXPECTED_CONDITIONAL:
      return "unexpected '?'";
    case mu::ecMISPLACED_COLON:
      return "':' without a matching '?'";
    case mu::ecMISSING_ELSE_CLAUSE:
      return "'?' without a matching ':'";
    case mu::ecEMPTY_EXPRESSION:
      return "predicate is empty";
    default:
      break;
  }
  std::string message = e.GetMsg();
  if (const size_t at = message.find(" at "); at != std::string::npos) message.resize(at);
  if (const size_t found = message.find(" found"); found != std::string::npos)
    message.resize(found);
  while (!message.empty() && (message.back() == '.' || message.back() == '!')) message.pop_back();
  if (!message.empty()) message[0] = static_cast<char>(std::tolower(message[0]));
  return message.empty() ? "invalid predicate" : message;
}

}  // namespace

const std::vector<std::string>& PredicateFunctions() {
  static const std::vector<std::string> kFunctions = {
      "abs", "sqrt", "exp", "log", "sin", "cos", "tan", "atan2", "min", "max", "hypot", "clamp"};
  return kFunctions;
}

const std::vector<std::string>& PredicateConstants() {
  static const std::vector<std::string> kConstants = {"pi"};
  return kConstants;
}

Mark OffsetMark(Mark mark, int offset) {
  if (mark.line <= 0) return mark;
  return {mark.line, mark.column + offset};
}

Predicate::Predicate() = default;
Predicate::~Predicate() = default;
Predicate::Predicate(Predicate&&) noexcept = default;
Predicate& Predicate::operator=(Predicate&&) noexcept = default;

bool Predicate::Compile(std::string_view text, const std::vector<std::string>& names,
                        double* values, PredicateError* error) {
  parser_.reset();
  text_.assign(text);
  if (text.size() > kMaxPredicateLength) {
    error->message = "predicate is " + std::to_string(text.size()) + " characters; the limit is " +
                     std::to_string(kMaxPredicateLength);
    error->offset = 0;
    return false;
  }
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    *error = {"predicate is empty", 0};
    return false;
  }
  if (!Scan(text, names, error)) return false;

  auto parser = std::make_unique<mu::Parser>();
  try {
    // no optimizer: constant sub-expressions such as 1/0 are then evaluated (and their
    // floating-point flags raised) at every Eval, where validation probes can see them.
    parser->EnableOptimizer(false);
    parser->ClearFun();
    parser->ClearConst();
    parser->ClearPostfixOprt();
    parser->DefineInfixOprt("!", Not);
    parser->DefineFun("abs", Abs);
    parser->DefineFun("sqrt", Sqrt);
    parser->DefineFun("exp", Exp);
    parser->DefineFun("log", Log);
    parser->DefineFun("sin", Sin);
    parser->DefineFun("cos", Cos);
    parser->DefineFun("tan", Tan);
    parser->DefineFun("atan2", Atan2);
    parser->DefineFun("hypot", Hypot);
    parser->DefineFun("clamp", Clamp);
    parser->DefineFun("min", Min);
    parser->DefineFun("max", Max);
    parser->DefineConst("pi", std::numbers::pi);
    for (size_t i = 0; i < names.size(); ++i) parser->DefineVar(names[i], values + i);
    parser->SetExpr(std::string(text));
    parser->Eval();  // muParser compiles to bytecode on the first evaluation
    if (parser->GetNumResults() != 1) {
      *error = {"a predicate must be a single expression", 0};
      return false;
    }
  } catch (const mu::ParserError& e) {
    error->message = Describe(e);
    error->offset = std::clamp(e.GetPos(), 0, static_cast<int>(text.size()));
    if (e.GetCode() == mu::ecMISSING_ELSE_CLAUSE) {
      error->offset = static_cast<int>(std::min(text.find('?'), text.size()));
    }
    return false;
  }
  parser_ = std::move(parser);
  return true;
}

double Predicate::Eval() const { return parser_->Eval(); }

bool Predicate::Holds() const {
  const double v = parser_->Eval();
  return std::isfinite(v) && v != 0.0;
}

Predicate CompilePredicate(std::string_view text, const std::vector<std::string>& names,
                           double* values, const std::string& path, Mark mark) {
  Predicate predicate;
  PredicateError error;
  if (!predicate.Compile(text, names, values, &error)) {
    throw Error(Located(path, OffsetMark(mark, error.offset), "predicate: " + error.message));
  }
  return predicate;
}

}  // namespace lemca
