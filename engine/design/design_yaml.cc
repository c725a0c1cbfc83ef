// Parsing design files: yaml (engine/core/yaml_io.h) to lemca::Design.
#include "engine/design/design_yaml.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "engine/core/check.h"
#include "engine/core/yaml_io.h"
#include "engine/design/limits.h"

namespace lemca {

namespace {

// one parse: the text (for predicate positions) and the file name for messages.
class DesignParser {
 public:
  DesignParser(std::string_view text, const std::string& path) : text_(text), path_(path) {}

  Design Parse() {
    const YAML::Node root = ParseYaml(text_, path_);
    if (root.IsNull()) throw Error(path_ + ": empty design file");
    RequireMap(root, path_, "design");
    // a mapping that shares no key with a design is another file (a config, a secret behind
    // a symlink): say so without quoting any of it.
    const std::vector<std::string> keys = {"task",      "name",        "modes",
                                           "rationale", "transitions", "initial"};
    bool any_known = false;
    for (const auto& entry : root) {
      const std::string key = entry.first.Scalar();
      any_known = any_known || std::find(keys.begin(), keys.end(), key) != keys.end();
    }
    if (!any_known) {
      FailAt(path_, root,
             "not a design file: no top-level key is task, name, modes, rationale, "
             "transitions or initial (its content is not shown)");
    }
    CheckKeys(root, path_, {"task", "name", "modes"}, {"rationale", "transitions", "initial"});

    Design d;
    d.path = path_;
    for (const auto& entry : root) d.marks[entry.first.Scalar()] = MarkOf(entry.first);
    d.task = ReadString(root["task"], path_, "task");
    if (d.task.empty()) FailAt(path_, root["task"], "task: must not be empty");
    d.name = ReadText(root["name"], "name", kMaxDesignNameBytes, /*multiline=*/false);
    if (root["rationale"]) {
      d.rationale = ReadText(root["rationale"], "rationale", kMaxRationaleBytes, true);
    }
    ParseModes(root["modes"], &d);
    if (root["transitions"]) ParseTransitions(root["transitions"], &d);
    if (root["initial"]) {
      ParseInitial(root["initial"], &d);
    } else {
      d.initial.push_back(InitialRule{d.modes[0].name, "", {}, {}, {}});
    }
    return d;
  }

 private:
  // free text (a YAML escape can hold any byte): at most max_bytes, no control character but
  // a newline or tab where multiline; a bad value is described, never quoted.
  std::string ReadText(const YAML::Node& node, const std::string& what, int max_bytes,
                       bool multiline) {
    const std::string value = ReadString(node, path_, what);
    if (value.size() > static_cast<size_t>(max_bytes)) {
      FailAt(path_, node,
             what + ": " + std::to_string(value.size()) + " bytes, more than the limit of " +
                 std::to_string(max_bytes));
    }
    for (size_t i = 0; i < value.size(); ++i) {
      const auto c = static_cast<unsigned char>(value[i]);
      if ((c >= 0x20 && c != 0x7f) || (multiline && (c == '\n' || c == '\t'))) continue;
      char byte[8];
      std::snprintf(byte, sizeof(byte), "0x%02x", c);
      FailAt(path_, node,
             what + ": control character " + byte + " at byte " + std::to_string(i) +
                 (multiline ? " (only newlines and tabs are allowed)" : " (one line of text)"));
    }
    return value;
  }

  void ParseModes(const YAML::Node& node, Design* d) {
    RequireMap(node, path_, "modes");
    if (node.size() == 0) FailAt(path_, node, "modes: at least one mode is required");
    for (const auto& entry : node) {
      Mode mode;
      mode.name = entry.first.Scalar();
      mode.mark = MarkOf(entry.first);
      if (!IsValidModeName(mode.name)) {
        FailAt(path_, entry.first,
               "modes: mode name '" + mode.name +
                   "' must start with a letter or '_' and contain only letters, digits, '_' "
                   "and '-' (at most 64 characters)");
      }
      const std::string what = "modes." + mode.name;
      if (entry.second.IsNull()) {
        FailAt(path_, entry.first, what + ": expected a mapping with 'sensors', got nothing");
      }
      CheckKeys(entry.second, path_, {"sensors"}, {"planner"}, what);
      const YAML::Node sensors = entry.second["sensors"];
      if (!sensors.IsNull()) {
        RequireSequence(sensors, path_, what + ".sensors");
        for (size_t i = 0; i < sensors.size(); ++i) {
          mode.sensors.push_back(
              ParseSensor(sensors[i], what + ".sensors[" + std::to_string(i) + "]"));
        }
      }
      if (entry.second["planner"]) mode.planner = ParsePlanner(entry.second["planner"], what);
      d->modes.push_back(std::move(mode));
    }
  }

  SensorSpec ParseSensor(const YAML::Node& node, const std::string& what) {
    RequireMap(node, path_, what);
    if (!node["type"]) FailAt(path_, node, what + ": missing required key 'type'");
    SensorSpec sensor;
    sensor.mark = MarkOf(node);
    sensor.type = ReadString(node["type"], path_, what + ".type");
    if (sensor.type.empty()) FailAt(path_, node["type"], what + ".type: must not be empty");
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      if (key == "type") continue;
      const YAML::Node& value = entry.second;
      const std::string where = what + "." + key;
      sensor.marks[key] = MarkOf(value);
      if (value.IsSequence()) {
        std::vector<double> list;
        for (size_t i = 0; i < value.size(); ++i) {
          list.push_back(ReadDouble(value[i], path_, where + "[" + std::to_string(i) + "]"));
        }
        sensor.lists[key] = std::move(list);
      } else if (value.IsScalar()) {
        double number = 0.0;
        if (IsPlainScalar(value) && ScanNumber(value.Scalar(), &number) != NumberText::kNotNumber) {
          sensor.numbers[key] = ReadDouble(value, path_, where);  // also rejects 1e400, nan
        } else {
          sensor.strings[key] = value.Scalar();
        }
      } else {
        FailAt(path_, value,
               where + ": expected a number, a string or a list of numbers, got " +
                   DescribeNode(value));
      }
    }
    return sensor;
  }

  PlannerSpec ParsePlanner(const YAML::Node& node, const std::string& mode_what) {
    const std::string what = mode_what + ".planner";
    RequireMap(node, path_, what);
    PlannerSpec planner;
    planner.mark = MarkOf(node);
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      planner.numbers[key] = ReadDouble(entry.second, path_, what + "." + key);
      planner.marks[key] = MarkOf(entry.second);
    }
    return planner;
  }

  // a predicate: a non-empty scalar; its mark is where its first character is.
  std::string ReadPredicate(const YAML::Node& node, const std::string& what, Mark* mark) {
    std::string text = ReadString(node, path_, what);
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
      FailAt(path_, node, what + ": predicate is empty");
    }
    *mark = ContentMark(node, text_);
    return text;
  }

  void ParseTransitions(const YAML::Node& node, Design* d) {
    if (node.IsNull()) return;
    RequireSequence(node, path_, "transitions");
    for (size_t i = 0; i < node.size(); ++i) {
      const std::string what = "transitions[" + std::to_string(i) + "]";
      const YAML::Node entry = node[i];
      CheckKeys(entry, path_, {"from", "to", "when"}, {}, what);
      Transition t;
      t.mark = MarkOf(entry);
      t.from = ReadString(entry["from"], path_, what + ".from");
      t.from_mark = MarkOf(entry["from"]);
      t.to = ReadString(entry["to"], path_, what + ".to");
      t.to_mark = MarkOf(entry["to"]);
      t.when = ReadPredicate(entry["when"], what + ".when", &t.when_mark);
      d->transitions.push_back(std::move(t));
    }
  }

  void ParseInitial(const YAML::Node& node, Design* d) {
    RequireSequence(node, path_, "initial");
    if (node.size() == 0) FailAt(path_, node, "initial: at least one rule is required");
    for (size_t i = 0; i < node.size(); ++i) {
      const std::string what = "initial[" + std::to_string(i) + "]";
      const YAML::Node entry = node[i];
      CheckKeys(entry, path_, {"mode"}, {"when"}, what);
      InitialRule rule;
      rule.mark = MarkOf(entry);
      rule.mode = ReadString(entry["mode"], path_, what + ".mode");
      rule.mode_mark = MarkOf(entry["mode"]);
      if (entry["when"]) rule.when = ReadPredicate(entry["when"], what + ".when", &rule.when_mark);
      d->initial.push_back(std::move(rule));
    }
  }

  std::string_view text_;
  const std::string& path_;
};

}  // namespace

bool IsValidModeName(std::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  const auto is_alpha = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; };
  if (!is_alpha(name[0]) && name[0] != '_') return false;
  for (char c : name) {
    if (!is_alpha(c) && !std::isdigit(static_cast<unsigned char>(c)) && c != '_' && c != '-') {
      return false;
    }
  }
  return true;
}

Design ParseDesign(std::string_view text, const std::string& path) {
  return DesignParser(text, path).Parse();
}

Design LoadDesignFile(const std::filesystem::path& path) {
  return ParseDesign(ReadTextFile(path, YamlLimits{}.max_bytes), path.string());
}

}  // namespace lemca
