#include "jobs/bo/template.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "engine/core/check.h"
#include "engine/core/hash.h"
#include "engine/core/yaml_io.h"
#include "engine/design/validate.h"
#include "tasks/task_registry.h"

namespace lemca::jobs::bo {
namespace {

// a placeholder in the design text: ${name}.
struct Placeholder {
  std::string name;
  size_t begin = 0;  // offset of '$'
  size_t end = 0;    // one past '}'
};

std::vector<Placeholder> FindPlaceholders(const std::string& text) {
  std::vector<Placeholder> out;
  for (size_t at = text.find("${"); at != std::string::npos; at = text.find("${", at + 2)) {
    const size_t close = text.find('}', at);
    Placeholder p;
    p.begin = at;
    p.end = close == std::string::npos ? text.size() : close + 1;
    p.name = close == std::string::npos ? "" : text.substr(at + 2, close - at - 2);
    out.push_back(p);
  }
  return out;
}

// where the character at `offset` of the design text is in the template file (a block
// scalar keeps its lines; each is indented by the first line's column).
Mark PlaceMark(const Template& t, size_t offset) {
  const auto begin = t.design.begin();
  const int line = static_cast<int>(std::count(begin, begin + offset, '\n'));
  const size_t eol = offset == 0 ? std::string::npos : t.design.rfind('\n', offset - 1);
  const int column = static_cast<int>(eol == std::string::npos ? offset : offset - eol - 1);
  return {t.design_mark.line + line, t.design_mark.column + column};
}

double RoundSignificant(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
  return std::stod(buf);
}

TemplateParam ParseParam(const std::string& name, const YAML::Node& node, const std::string& file) {
  TemplateParam p;
  p.name = name;
  p.mark = MarkOf(node);
  const std::string what = "parameters." + name;
  if (!node.IsMap() || (!node["int"] && !node["real"])) {
    FailAt(file, node,
           what +
               ": parameter without a domain; declare one, e.g. {int: [1, 16]} or "
               "{real: [0.005, 1], log: true}");
  }
  CheckKeys(node, file, {}, {"int", "real", "log"}, what);
  if (node["int"] && node["real"]) FailAt(file, node, what + ": give int or real, not both");
  p.integer = static_cast<bool>(node["int"]);
  const YAML::Node range = p.integer ? node["int"] : node["real"];
  RequireSequence(range, file, what + (p.integer ? ".int" : ".real"));
  if (range.size() != 2) FailAt(file, range, what + ": the domain is [lo, hi]");
  if (p.integer) {
    p.lo = static_cast<double>(ReadInt(range[0], file, what + ".int[0]"));
    p.hi = static_cast<double>(ReadInt(range[1], file, what + ".int[1]"));
  } else {
    p.lo = ReadDouble(range[0], file, what + ".real[0]");
    p.hi = ReadDouble(range[1], file, what + ".real[1]");
  }
  if (!(p.lo < p.hi)) FailAt(file, range, what + ": the domain [lo, hi] needs lo < hi");
  if (node["log"]) {
    p.log = ReadBool(node["log"], file, what + ".log");
    if (p.log && (p.integer || p.lo <= 0.0)) {
      FailAt(file, node["log"], what + ": log scale needs a real domain with lo > 0");
    }
  }
  return p;
}

}  // namespace

int Template::Index(const std::string& param) const {
  for (int i = 0; i < dims(); ++i) {
    if (params[i].name == param) return i;
  }
  return -1;
}

ParamValues Template::FromUnit(const std::vector<double>& unit) const {
  LEMCA_CHECK(static_cast<int>(unit.size()) == dims(), "template " + name + ": wrong dimension");
  std::vector<double> u = unit;
  for (double& x : u) x = std::clamp(x, 0.0, 1.0);
  // an ordered group takes its coordinates sorted, so band edges always increase.
  for (const auto& group : ordered) {
    std::vector<double> g;
    for (int i : group) g.push_back(u[i]);
    std::sort(g.begin(), g.end());
    for (size_t k = 0; k < group.size(); ++k) u[group[k]] = g[k];
  }
  ParamValues values;
  for (int i = 0; i < dims(); ++i) {
    const TemplateParam& p = params[i];
    double v = p.log ? std::exp(std::log(p.lo) + u[i] * (std::log(p.hi) - std::log(p.lo)))
                     : p.lo + u[i] * (p.hi - p.lo);
    v = p.integer ? std::round(v) : RoundSignificant(v, 3);
    values[p.name] = std::clamp(v, p.lo, p.hi);
  }
  return values;
}

std::vector<double> Template::ToUnit(const ParamValues& values) const {
  std::vector<double> u;
  for (const TemplateParam& p : params) {
    const double v = values.at(p.name);
    u.push_back(p.log ? (std::log(v) - std::log(p.lo)) / (std::log(p.hi) - std::log(p.lo))
                      : (v - p.lo) / (p.hi - p.lo));
  }
  return u;
}

ParamValues Template::Centre() const {
  std::vector<double> u(dims(), 0.5);
  for (const auto& group : ordered) {
    for (size_t k = 0; k < group.size(); ++k) {
      u[group[k]] = (k + 1.0) / (group.size() + 1.0);
    }
  }
  return FromUnit(u);
}

std::vector<ParamValues> Template::Points(size_t max_points) const {
  double grid = 1.0;
  for (const TemplateParam& p : params) {
    if (!p.integer) return {};
    grid *= p.hi - p.lo + 1.0;
  }
  if (params.empty() || grid > static_cast<double>(max_points)) return {};
  std::vector<ParamValues> points;
  ParamValues v;
  for (const TemplateParam& p : params) v[p.name] = p.lo;
  while (true) {
    if (Check(v).empty()) points.push_back(v);
    int i = dims() - 1;
    for (; i >= 0; --i) {
      double& x = v[params[i].name];
      if (x < params[i].hi) {
        x += 1.0;
        break;
      }
      x = params[i].lo;
    }
    if (i < 0) return points;
  }
}

std::string Template::Check(const ParamValues& values) const {
  for (const TemplateParam& p : params) {
    const auto it = values.find(p.name);
    if (it == values.end()) return "no value for parameter '" + p.name + "'";
    const double v = it->second;
    if (!std::isfinite(v) || v < p.lo || v > p.hi) {
      return p.name + " = " + FormatNumber(v) + " is outside [" + FormatNumber(p.lo) + ", " +
             FormatNumber(p.hi) + "]";
    }
    if (p.integer && v != std::round(v))
      return p.name + " = " + FormatNumber(v) + " is not an integer";
  }
  for (const auto& [key, v] : values) {
    if (Index(key) < 0) return "'" + key + "' is not a parameter of template " + name;
  }
  for (const auto& group : ordered) {
    for (size_t k = 1; k < group.size(); ++k) {
      const TemplateParam& a = params[group[k - 1]];
      const TemplateParam& b = params[group[k]];
      if (!(values.at(a.name) < values.at(b.name))) {
        return "ordered parameters must increase: " + a.name + " = " +
               FormatNumber(values.at(a.name)) + " >= " + b.name + " = " +
               FormatNumber(values.at(b.name));
      }
    }
  }
  return "";
}

std::string Template::Instantiate(const ParamValues& values, const std::string& design_name,
                                  const std::string& where) const {
  if (const std::string bad = Check(values); !bad.empty()) {
    throw Error(where + ": " + bad + " (template " + name + ", " + file + ")");
  }
  std::string out;
  size_t at = 0;
  for (const Placeholder& p : FindPlaceholders(design)) {
    out += design.substr(at, p.begin - at) + FormatNumber(values.at(p.name));
    at = p.end;
  }
  out += design.substr(at);
  // the design's own name: the line `name: ...` of the template is replaced.
  const size_t line = out.find("\nname:");
  if (line != std::string::npos) {
    const size_t eol = out.find('\n', line + 1);
    out = out.substr(0, line) + "\nname: " + design_name + out.substr(eol);
  }
  return out;
}

Template ParseTemplate(const std::string& text, const std::string& file) {
  const YAML::Node root = ParseYaml(text, file);
  CheckKeys(root, file, {"template", "task", "parameters", "design"}, {"rationale", "ordered"});
  Template t;
  t.file = file;
  t.hash = HashHex(text);
  t.name = ReadString(root["template"], file, "template");
  t.task = ReadString(root["task"], file, "task");
  GetTaskInfo(t.task);  // an unknown task: did-you-mean
  RequireMap(root["parameters"], file, "parameters");
  for (const auto& kv : root["parameters"]) {
    t.params.push_back(ParseParam(kv.first.as<std::string>(), kv.second, file));
    t.params.back().mark = MarkOf(kv.first);  // the name, where a user looks
  }
  if (t.params.empty())
    FailAt(file, root["parameters"], "parameters: a template needs at least one");
  if (root["ordered"]) {
    RequireSequence(root["ordered"], file, "ordered");
    std::set<int> seen;
    for (const auto& group : root["ordered"]) {
      RequireSequence(group, file, "ordered[]");
      std::vector<int> g;
      for (const auto& item : group) {
        const std::string name = ReadString(item, file, "ordered[]");
        const int i = t.Index(name);
        if (i < 0) FailAt(file, item, "ordered: '" + name + "' is not a declared parameter");
        if (!seen.insert(i).second) FailAt(file, item, "ordered: '" + name + "' is listed twice");
        const TemplateParam& p = t.params[i];
        if (!g.empty()) {
          const TemplateParam& q = t.params[g.front()];
          if (p.integer != q.integer || p.lo != q.lo || p.hi != q.hi || p.log != q.log) {
            FailAt(file, item,
                   "ordered: '" + name + "' must have the same domain as '" + q.name +
                       "' (one ordered group shares one domain)");
          }
        }
        g.push_back(i);
      }
      if (g.size() < 2) FailAt(file, group, "ordered: a group needs at least two parameters");
      t.ordered.push_back(g);
    }
  }
  RequireScalar(root["design"], file, "design");
  t.design = root["design"].as<std::string>();
  t.design_mark = ContentMark(root["design"], text);
  // every placeholder is declared, every parameter is used.
  std::set<std::string> used;
  for (const Placeholder& p : FindPlaceholders(t.design)) {
    if (t.Index(p.name) < 0) {
      throw Error(Located(file, PlaceMark(t, p.begin),
                          "design: ${" + p.name + "} is not a declared parameter"));
    }
    used.insert(p.name);
  }
  for (const TemplateParam& p : t.params) {
    if (!used.count(p.name)) {
      throw Error(Located(
          file, p.mark,
          "parameters." + p.name + ": declared but never used as ${" + p.name + "} in design"));
    }
  }
  // the template must make a valid design at its centre.
  const std::string centre = t.Instantiate(t.Centre(), t.name + "_centre", file);
  const auto lookup = [](std::string_view name) -> const TaskInfo& { return GetTaskInfo(name); };
  const Validation v = ValidateDesignText(centre, file + " (design at the centre)", lookup);
  if (!v.ok())
    throw Error(file + ": the design at the centre of the space is invalid:\n" + v.Message());
  if (v.design.task != t.task) {
    throw Error(file + ": design is for task '" + v.design.task + "' but the template says '" +
                t.task + "'");
  }
  return t;
}

Template LoadTemplate(const std::filesystem::path& file) {
  return ParseTemplate(ReadTextFile(file, 1 << 20), file.string());
}

std::filesystem::path ResolveTemplateFile(const std::string& task,
                                          const std::string& name_or_path) {
  if (name_or_path.find('/') == std::string::npos && !name_or_path.ends_with(".yaml")) {
    return std::filesystem::path(TaskDir(task)) / "templates" / (name_or_path + ".yaml");
  }
  return name_or_path;
}

std::string DescribeValues(const Template& t, const ParamValues& values) {
  std::string s;
  for (const TemplateParam& p : t.params) {
    if (!s.empty()) s += " ";
    s += p.name + "=" + FormatNumber(values.at(p.name));
  }
  return s;
}

}  // namespace lemca::jobs::bo
