// Writing design files: lemca::Design to canonical yaml, and design equality.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <set>

#include "engine/core/text.h"
#include "engine/core/yaml_io.h"
#include "engine/design/design_yaml.h"
#include "engine/design/task_info.h"

namespace lemca {

namespace {

constexpr size_t kWrapColumn = 96;  // flow maps longer than this continue on the next line

bool IsReservedWord(std::string_view s) {
  const std::string lower = text::Lower(s);
  static const std::set<std::string> kWords = {"true", "false", "yes",  "no", "on",  "off",
                                               "y",    "n",     "null", "~",  "nan", "inf"};
  return kWords.count(lower) > 0;
}

std::string DoubleQuoted(std::string_view s) {
  static const char* digits = "0123456789abcdef";
  std::string out = "\"";
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (c < 0x20 || c == 0x7f) {
          out += "\\x";
          out += digits[c >> 4];
          out += digits[c & 15];
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

// a string as a scalar that reads back as the same string (never as a number or boolean):
// plain when it is a simple name, else double-quoted.
std::string Scalar(std::string_view s) {
  bool plain = !s.empty() && (std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_');
  for (char c : s) {
    if (!plain) break;
    plain = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  }
  double unused = 0.0;
  if (plain && !IsReservedWord(s) && ScanNumber(s, &unused) == NumberText::kNotNumber) {
    return std::string(s);
  }
  return DoubleQuoted(s);
}

std::string List(const std::vector<double>& values) {
  std::string out = "[";
  for (size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ", ";
    out += FormatNumber(values[i]);
  }
  return out + "]";
}

// the rationale as a literal block when that reads back exactly, else double-quoted.
std::string Rationale(const std::string& text) {
  if (text.find_first_not_of(" \t\n") == std::string::npos) return DoubleQuoted(text);
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7f) return DoubleQuoted(text);
  }
  size_t trailing = 0;
  while (trailing < text.size() && text[text.size() - 1 - trailing] == '\n') ++trailing;
  std::string header = "|";
  if (text[0] == ' ' || text[0] == '\n') header += "2";
  header += trailing == 0 ? "-" : trailing == 1 ? "" : "+";
  std::string block = header + "\n";
  size_t start = 0;
  const std::string body = text.substr(0, text.size() - trailing);
  while (start <= body.size()) {
    const size_t end = std::min(body.find('\n', start), body.size());
    const std::string line = body.substr(start, end - start);
    block += line.empty() ? "\n" : "  " + line + "\n";
    start = end + 1;
  }
  for (size_t i = 1; i < trailing; ++i) block += "\n";
  try {
    const YAML::Node back = YAML::Load("rationale: " + block);
    if (back["rationale"].IsScalar() && back["rationale"].Scalar() == text) return block;
  } catch (const YAML::Exception&) {
  }
  return DoubleQuoted(text);
}

// "{a: 1, b: [2, 3]}" from (key, value) pairs, wrapped after a comma past kWrapColumn.
std::string FlowMap(const std::vector<std::pair<std::string, std::string>>& items,
                    size_t start_column) {
  std::string out = "{";
  size_t column = start_column + 1;
  const std::string continuation = "\n" + std::string(start_column + 1, ' ');
  for (size_t i = 0; i < items.size(); ++i) {
    std::string item = Scalar(items[i].first) + ": " + items[i].second;
    if (i + 1 < items.size()) item += ",";
    if (i > 0) {
      if (column + 1 + item.size() > kWrapColumn) {
        out += continuation;
        column = start_column + 1;
      } else {
        out += " ";
        ++column;
      }
    }
    out += item;
    column += item.size();
  }
  return out + "}";
}

// parameter names of a sensor in the task's declared order, then any others alphabetically.
std::vector<std::string> ParamOrder(const SensorSpec& sensor, const TaskInfo* task) {
  std::set<std::string> present;
  for (const auto& [k, v] : sensor.numbers) present.insert(k);
  for (const auto& [k, v] : sensor.lists) present.insert(k);
  for (const auto& [k, v] : sensor.strings) present.insert(k);
  std::vector<std::string> order;
  if (task != nullptr) {
    for (const SensorType& type : task->sensor_types()) {
      if (type.type != sensor.type) continue;
      for (const ParamSpec& param : type.params) {
        if (present.erase(param.name) > 0) order.push_back(param.name);
      }
    }
  }
  order.insert(order.end(), present.begin(), present.end());
  return order;
}

std::string SensorLine(const SensorSpec& sensor, const TaskInfo* task, size_t column) {
  std::vector<std::pair<std::string, std::string>> items = {{"type", Scalar(sensor.type)}};
  for (const std::string& name : ParamOrder(sensor, task)) {
    if (auto n = sensor.numbers.find(name); n != sensor.numbers.end()) {
      items.emplace_back(name, FormatNumber(n->second));
    } else if (auto l = sensor.lists.find(name); l != sensor.lists.end()) {
      items.emplace_back(name, List(l->second));
    } else {
      items.emplace_back(name, Scalar(sensor.strings.at(name)));
    }
  }
  return FlowMap(items, column);
}

std::string PlannerLine(const PlannerSpec& planner, const TaskInfo* task, size_t column) {
  std::vector<std::pair<std::string, std::string>> items;
  std::set<std::string> present;
  for (const auto& [k, v] : planner.numbers) present.insert(k);
  if (task != nullptr) {
    for (const ParamSpec& param : task->planner_params()) {
      if (present.erase(param.name) > 0) {
        items.emplace_back(param.name, FormatNumber(planner.numbers.at(param.name)));
      }
    }
  }
  for (const std::string& name : present) {
    items.emplace_back(name, FormatNumber(planner.numbers.at(name)));
  }
  return FlowMap(items, column);
}

}  // namespace

std::string SaveDesign(const Design& d, const TaskInfo* task) {
  std::string out;
  out += "task: " + Scalar(d.task) + "\n";
  out += "name: " + Scalar(d.name) + "\n";
  out += "rationale: " + Rationale(d.rationale);
  if (out.back() != '\n') out += "\n";
  out += "modes:\n";
  for (const Mode& mode : d.modes) {
    out += "  " + Scalar(mode.name) + ":\n";
    if (mode.sensors.empty()) {
      out += "    sensors: []\n";
    } else {
      out += "    sensors:\n";
      for (const SensorSpec& sensor : mode.sensors) {
        out += "      - " + SensorLine(sensor, task, 8) + "\n";
      }
    }
    if (mode.planner) out += "    planner: " + PlannerLine(*mode.planner, task, 13) + "\n";
  }
  if (d.transitions.empty()) {
    out += "transitions: []\n";
  } else {
    out += "transitions:\n";
    for (const Transition& t : d.transitions) {
      out +=
          "  - " +
          FlowMap({{"from", Scalar(t.from)}, {"to", Scalar(t.to)}, {"when", DoubleQuoted(t.when)}},
                  4) +
          "\n";
    }
  }
  out += "initial:\n";
  for (const InitialRule& rule : d.initial) {
    std::vector<std::pair<std::string, std::string>> items = {{"mode", Scalar(rule.mode)}};
    if (!rule.when.empty()) items.emplace_back("when", DoubleQuoted(rule.when));
    out += "  - " + FlowMap(items, 4) + "\n";
  }
  return out;
}

bool SameDesign(const Design& a, const Design& b) {
  if (a.task != b.task || a.name != b.name || a.rationale != b.rationale) return false;
  if (a.modes.size() != b.modes.size() || a.transitions.size() != b.transitions.size() ||
      a.initial.size() != b.initial.size()) {
    return false;
  }
  for (size_t i = 0; i < a.modes.size(); ++i) {
    const Mode& x = a.modes[i];
    const Mode& y = b.modes[i];
    if (x.name != y.name || x.sensors.size() != y.sensors.size()) return false;
    if (x.planner.has_value() != y.planner.has_value()) return false;
    if (x.planner && x.planner->numbers != y.planner->numbers) return false;
    for (size_t k = 0; k < x.sensors.size(); ++k) {
      const SensorSpec& s = x.sensors[k];
      const SensorSpec& t = y.sensors[k];
      if (s.type != t.type || s.numbers != t.numbers || s.lists != t.lists ||
          s.strings != t.strings) {
        return false;
      }
    }
  }
  for (size_t i = 0; i < a.transitions.size(); ++i) {
    const Transition& x = a.transitions[i];
    const Transition& y = b.transitions[i];
    if (x.from != y.from || x.to != y.to || x.when != y.when) return false;
  }
  for (size_t i = 0; i < a.initial.size(); ++i) {
    if (a.initial[i].mode != b.initial[i].mode || a.initial[i].when != b.initial[i].when) {
      return false;
    }
  }
  return true;
}

}  // namespace lemca
