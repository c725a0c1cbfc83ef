// BO-MSC design templates (the paper's appendix "BO-MSC", templates T1-T4): a design file
// with named free parameters `${name}` and a declared domain for each. The loader is strict
// (unknown keys, a parameter without a domain, an undeclared or unused placeholder, a template
// whose centre does not validate: errors naming file:line), and values are checked against
// their domains wherever they come from (the optimiser, a state file).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "engine/core/yaml_io.h"

namespace lemca::jobs::bo {

struct TemplateParam {
  std::string name;
  bool integer = false;  // int: [lo, hi] (sector counts); real: [lo, hi] (band edges)
  double lo = 0.0;
  double hi = 1.0;
  bool log = false;  // the optimiser searches log(value) (reals with lo > 0 only)
  Mark mark;         // where it is declared
};

// Parameter values by name.
using ParamValues = std::map<std::string, double>;

struct Template {
  std::string name;  // "T1"
  std::string task;
  std::string file;  // path as given (messages)
  std::string hash;  // HashHex of the file text: a state file names the template it came from
  std::vector<TemplateParam> params;      // in file order
  std::vector<std::vector<int>> ordered;  // groups of param indices, strictly increasing
  std::string design;                     // the design text with ${name} placeholders
  Mark design_mark;                       // where the design text's first character is

  int dims() const { return static_cast<int>(params.size()); }
  int Index(const std::string& param) const;  // -1 when unknown

  // unit-cube coordinates <-> values: ints round to the nearest integer, reals keep 3
  // significant digits (tidy design files; the optimiser sees what was trained).
  ParamValues FromUnit(const std::vector<double>& u) const;
  std::vector<double> ToUnit(const ParamValues& values) const;
  // the centre of the space (unit 0.5 in every coordinate, ordered groups spread evenly).
  ParamValues Centre() const;

  // Every valid point of a space of integers only (in odometer order, the last parameter
  // fastest), when its grid has at most max_points; else empty (a real parameter, or too big).
  std::vector<ParamValues> Points(size_t max_points) const;

  // "" when every value is present, in its domain and the ordered groups increase strictly;
  // else what is wrong ("d1 = 1.5 is outside [0.005, 1]").
  std::string Check(const ParamValues& values) const;
  // The design text for `values` with `name` as the design's name; throws lemca::Error
  // (prefixed by `where`) when Check fails.
  std::string Instantiate(const ParamValues& values, const std::string& design_name,
                          const std::string& where) const;
};

// Parses a template file; throws lemca::Error "file:line:col: message".
Template ParseTemplate(const std::string& text, const std::string& file);
Template LoadTemplate(const std::filesystem::path& file);

// tasks/<task>/templates/<name>.yaml for a name without '/' or ".yaml", else the path itself.
std::filesystem::path ResolveTemplateFile(const std::string& task, const std::string& name_or_path);

// "s_far=3 s_near=1 d1=0.0121" in parameter order.
std::string DescribeValues(const Template& t, const ParamValues& values);

}  // namespace lemca::jobs::bo
