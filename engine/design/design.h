// A controller design: the unit the designer edits (SPEC §3). Plain data loaded from one
// YAML file; every element remembers where it came from so errors can name file:line:col.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/yaml_io.h"  // Mark

namespace lemca {

// One sensor of a mode, e.g. {type: SectorRadar, sectors: 8, bands: [0.05, 0.2]}.
// Parameters are kept by kind; which names and kinds a type takes is the task's SensorType.
struct SensorSpec {
  std::string type;
  std::map<std::string, double> numbers;             // scalar parameters (ints stored exactly)
  std::map<std::string, std::vector<double>> lists;  // list parameters, e.g. bands
  std::map<std::string, std::string> strings;        // string parameters, e.g. quality
  std::map<std::string, Mark> marks;                 // parameter name -> its value's position
  Mark mark;                                         // the sensor entry itself
};

// clutter-nav planner budget of a mode: {n_samples, n_iters, horizon, period}.
struct PlannerSpec {
  std::map<std::string, double> numbers;
  std::map<std::string, Mark> marks;
  Mark mark;
};

struct Mode {
  std::string name;
  std::vector<SensorSpec> sensors;     // empty = blind mode (zero observation, zero cost)
  std::optional<PlannerSpec> planner;  // clutter-nav only
  Mark mark;
};

// `from` -> `to` when the predicate `when` holds; evaluated in order, first true one fires.
struct Transition {
  std::string from;
  std::string to;
  std::string when;
  Mark mark;
  Mark when_mark;  // first character of the predicate text
  Mark from_mark;
  Mark to_mark;
};

// initial-mode rule; an empty `when` means "always" (allowed only on the last rule).
struct InitialRule {
  std::string mode;
  std::string when;
  Mark mark;
  Mark when_mark;  // first character of the predicate text
  Mark mode_mark;
};

struct Design {
  std::string task;
  std::string name;
  std::string rationale;
  std::vector<Mode> modes;  // ordered; modes[0] is index 0
  std::vector<Transition> transitions;
  std::vector<InitialRule> initial;
  std::string path;                   // source file ("<string>" when parsed from memory)
  std::map<std::string, Mark> marks;  // top-level key -> position

  // index of the mode called `name`, or -1.
  int ModeIndex(const std::string& name) const {
    for (size_t i = 0; i < modes.size(); ++i) {
      if (modes[i].name == name) return static_cast<int>(i);
    }
    return -1;
  }
};

}  // namespace lemca
