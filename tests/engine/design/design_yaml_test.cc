#include "engine/design/design_yaml.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "engine/core/check.h"
#include "tests/engine/design/test_task.h"

using lemca::Design;
using lemca::Error;
using lemca::ParseDesign;
using lemca::SaveDesign;

namespace {

std::string ParseError(const std::string& text) {
  try {
    ParseDesign(text, "d.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const char* kMinimal = "task: t\nname: n\nmodes:\n  a:\n    sensors: []\n";

}  // namespace

TEST_CASE("design: the SPEC example parses with positions", "[design]") {
  const Design d = ParseDesign(lemca::test::kSpecExample, "spec.yaml");
  REQUIRE(d.task == "test-task");
  REQUIRE(d.name == "braking-two-mode");
  REQUIRE(d.rationale == "Sense coarse sectors far out, switch sensing off inside the disk.\n");
  REQUIRE(d.path == "spec.yaml");
  REQUIRE(d.modes.size() == 2);
  REQUIRE(d.modes[0].name == "approach");
  REQUIRE(d.modes[0].mark.line == 6);
  REQUIRE(d.modes[1].sensors.empty());
  const lemca::SensorSpec& radar = d.modes[0].sensors[0];
  REQUIRE(radar.type == "SectorRadar");
  REQUIRE(radar.numbers.at("sectors") == 8);
  REQUIRE(radar.numbers.at("history") == 1);
  REQUIRE(radar.lists.at("bands") == std::vector<double>{0.05, 0.2, 0.5});
  REQUIRE(radar.mark.line == 8);
  REQUIRE(radar.marks.at("sigma_r").line == 9);
  REQUIRE(d.transitions.size() == 2);
  REQUIRE(d.transitions[1].from == "inside");
  REQUIRE(d.transitions[1].when == "r >= 0.01");
  // the predicate's mark is its first character, inside the quotes.
  REQUIRE(d.transitions[0].when_mark.line == 13);
  REQUIRE(d.transitions[0].when_mark.column == 41);
  REQUIRE(d.transitions[0].to_mark.column == 26);
  REQUIRE(d.initial.size() == 2);
  REQUIRE(d.initial[1].when.empty());
  REQUIRE(d.initial[0].mode_mark.line == 16);
  REQUIRE(d.marks.at("transitions").line == 12);
}

TEST_CASE("design: flow style (json) reads like block style", "[design]") {
  const Design block = ParseDesign(lemca::test::kSpecExample, "a.yaml");
  const Design flow = ParseDesign(
      R"({"task": "test-task", "name": "braking-two-mode",
          "rationale": "Sense coarse sectors far out, switch sensing off inside the disk.\n",
          "modes": {"approach": {"sensors": [{"type": "SectorRadar", "sectors": 8, "offset": 0.0,
                     "bands": [0.05, 0.2, 0.5], "sigma_theta": 0.0, "sigma_r": 0.0, "history": 1}]},
                    "inside": {"sensors": []}},
          "transitions": [{"from": "approach", "to": "inside", "when": "r < 0.01"},
                          {"from": "inside", "to": "approach", "when": "r >= 0.01"}],
          "initial": [{"mode": "inside", "when": "r < 0.01"}, {"mode": "approach"}]})",
      "b.json");
  // json numbers are plain scalars; json strings are quoted, so "8" would be a string.
  REQUIRE(lemca::SameDesign(block, flow));
}

TEST_CASE("design: omitted optional keys take their defaults", "[design]") {
  const Design d = ParseDesign(kMinimal, "d.yaml");
  REQUIRE(d.rationale.empty());
  REQUIRE(d.transitions.empty());
  REQUIRE(d.initial.size() == 1);
  REQUIRE(d.initial[0].mode == "a");
  REQUIRE(d.initial[0].when.empty());
  const Design blind = ParseDesign("task: t\nname: n\nmodes:\n  a:\n    sensors:\n", "d.yaml");
  REQUIRE(blind.modes[0].sensors.empty());
}

TEST_CASE("design: save is canonical and round-trips", "[design]") {
  const lemca::test::TestTask task;
  const Design d = ParseDesign(lemca::test::kSpecExample, "spec.yaml");
  const std::string saved = SaveDesign(d, &task);
  REQUIRE(saved ==
          "task: test-task\n"
          "name: braking-two-mode\n"
          "rationale: |\n"
          "  Sense coarse sectors far out, switch sensing off inside the disk.\n"
          "modes:\n"
          "  approach:\n"
          "    sensors:\n"
          "      - {type: SectorRadar, sectors: 8, offset: 0, bands: [0.05, 0.2, 0.5], "
          "sigma_theta: 0,\n"
          "         sigma_r: 0, history: 1}\n"
          "  inside:\n"
          "    sensors: []\n"
          "transitions:\n"
          "  - {from: approach, to: inside, when: \"r < 0.01\"}\n"
          "  - {from: inside, to: approach, when: \"r >= 0.01\"}\n"
          "initial:\n"
          "  - {mode: inside, when: \"r < 0.01\"}\n"
          "  - {mode: approach}\n");
  REQUIRE(lemca::SameDesign(ParseDesign(saved, "saved.yaml"), d));
  // without a task, parameters are alphabetical.
  REQUIRE(
      SaveDesign(d).find("{type: SectorRadar, bands: [0.05, 0.2, 0.5], history: 1, offset: 0,") !=
      std::string::npos);
}

TEST_CASE("design: round trip keeps awkward strings and numbers exact", "[design]") {
  Design d;
  d.task = "test-task";
  d.name = "yes";  // would read back as a boolean-looking word if written plain
  d.modes.resize(3);
  d.modes[0].name = "null";
  d.modes[1].name = "m-2";
  d.modes[2].name = "_x";
  lemca::SensorSpec s;
  s.type = "Camera";
  s.strings["quality"] = "8";  // a string that looks like a number
  s.strings["label"] = "a: b, {c} # d \"e\" \\ \t";
  s.numbers["gain"] = 0.1 + 0.2;
  s.numbers["tiny"] = 5e-324;
  s.numbers["neg"] = -1e300;
  s.lists["empty"] = {};
  s.lists["l"] = {1.0 / 3.0, -0.0, 2.5e-8};
  d.modes[0].sensors.push_back(s);
  d.modes[1].planner = lemca::PlannerSpec{{{"n_samples", 256}, {"horizon", 2.5}}, {}, {}};
  d.transitions.push_back({"null", "m-2", "x > 0 ? 1 : 0", {}, {}, {}, {}});
  d.transitions.push_back({"m-2", "_x", "r < 0.01 && \"quoted\"", {}, {}, {}, {}});
  d.initial.push_back({"null", "abs(theta) < pi/2", {}, {}, {}});
  d.initial.push_back({"m-2", "", {}, {}, {}});
  for (const std::string& rationale :
       {std::string(""), std::string("one line, no newline"), std::string("two\nlines\n"),
        std::string("  leading spaces\nand more\n\n\n"), std::string("\nleading newline"),
        std::string("tabs\tand trailing spaces   \n"),
        std::string("unicode: caf\xc3\xa9 \xe2\x88\x9e\n"),
        std::string("---\n...\n# not a comment\n"), std::string("   \n  x\n")}) {
    d.rationale = rationale;
    const std::string saved = SaveDesign(d);
    const Design back = ParseDesign(saved, "rt.yaml");
    INFO(saved);
    REQUIRE(lemca::SameDesign(back, d));
    REQUIRE(SaveDesign(back) == saved);
  }
}

TEST_CASE("design: schema errors name file, line, column and cause", "[design]") {
  REQUIRE(ParseError("") == "d.yaml: empty design file");
  REQUIRE(ParseError("[1, 2]") == "d.yaml:1:1: design: expected a mapping, got a sequence");
  REQUIRE(ParseError("task: t\nname: n\nmodes: {a: {sensors: []}}\ntrasitions: []\n") ==
          "d.yaml:4:1: unknown key 'trasitions' (did you mean 'transitions'?); known: task, name, "
          "modes, rationale, transitions, initial");
  REQUIRE(ParseError("task: t\nmodes: {a: {sensors: []}}\n") ==
          "d.yaml:1:1: missing required key 'name'");
  REQUIRE(ParseError("task: ''\nname: n\nmodes: {a: {sensors: []}}\n") ==
          "d.yaml:1:7: task: must not be empty");
  REQUIRE(ParseError("task: t\nname: n\nmodes: {}\n") ==
          "d.yaml:3:8: modes: at least one mode is required");
  REQUIRE(ParseError("task: t\nname: n\nmodes:\n  a b:\n    sensors: []\n") ==
          "d.yaml:4:3: modes: mode name 'a b' must start with a letter or '_' and contain only "
          "letters, digits, '_' and '-' (at most 64 characters)");
  REQUIRE(ParseError("task: t\nname: n\nmodes:\n  a:\n  b:\n    sensors: []\n") ==
          "d.yaml:4:3: modes.a: expected a mapping with 'sensors', got nothing");
  REQUIRE(ParseError("task: t\nname: n\nmodes:\n  a:\n    sensor: []\n") ==
          "d.yaml:5:5: modes.a: unknown key 'sensor' (did you mean 'sensors'?); known: sensors, "
          "planner");
  REQUIRE(ParseError("task: t\nname: n\nmodes:\n  a: {sensors: [{sectors: 8}]}\n") ==
          "d.yaml:4:17: modes.a.sensors[0]: missing required key 'type'");
  REQUIRE(ParseError("task: t\nname: n\nmodes:\n  a: {sensors: [{type: GPS, s: {x: 1}}]}\n") ==
          "d.yaml:4:32: modes.a.sensors[0].s: expected a number, a string or a list of numbers, "
          "got a mapping");
  REQUIRE(ParseError("task: t\nname: n\nmodes:\n  a: {sensors: [{type: GPS, b: [0.1, x]}]}\n") ==
          "d.yaml:4:38: modes.a.sensors[0].b[1]: expected a number, got 'x'");
  REQUIRE(
      ParseError("task: t\nname: n\nmodes:\n  a: {sensors: [{type: GPS, sigma_xy: 1e400}]}\n") ==
      "d.yaml:4:39: modes.a.sensors[0].sigma_xy: number '1e400' is out of range");
  REQUIRE(ParseError("task: t\nname: n\nmodes:\n  a: {sensors: [{type: GPS, sigma_xy: .NaN}]}\n") ==
          "d.yaml:4:39: modes.a.sensors[0].sigma_xy: '.NaN' is not a finite number");
  REQUIRE(ParseError("task: t\nname: n\nmodes:\n  a: {sensors: [], planner: {n_iters: two}}\n") ==
          "d.yaml:4:39: modes.a.planner.n_iters: expected a number, got 'two'");
  REQUIRE(ParseError(std::string(kMinimal) + "transitions:\n  - {from: a, to: a}\n") ==
          "d.yaml:7:5: transitions[0]: missing required key 'when'");
  REQUIRE(
      ParseError(std::string(kMinimal) + "transitions:\n  - {from: a, to: a, when: \"  \"}\n") ==
      "d.yaml:7:28: transitions[0].when: predicate is empty");
  REQUIRE(ParseError(std::string(kMinimal) + "transitions: {a: b}\n") ==
          "d.yaml:6:14: transitions: expected a sequence, got a mapping");
  REQUIRE(ParseError(std::string(kMinimal) + "initial: []\n") ==
          "d.yaml:6:10: initial: at least one rule is required");
  REQUIRE(ParseError(std::string(kMinimal) + "initial:\n  - {mode: a, if: x}\n") ==
          "d.yaml:7:15: initial[0]: unknown key 'if'; known: mode, when");
}

TEST_CASE("design: name and rationale are capped and hold no control character", "[design]") {
  const std::string modes = "modes:\n  a:\n    sensors: []\n";
  CHECK(ParseError("task: t\nname: " + std::string(128, 'n') + "\n" + modes) == "");
  CHECK(ParseError("task: t\nname: " + std::string(200 << 10, 'n') + "\n" + modes) ==
        "d.yaml:2:7: name: 204800 bytes, more than the limit of 128");
  CHECK(ParseError("task: t\nname: n\nrationale: " + std::string(4097, 'r') + "\n" + modes) ==
        "d.yaml:3:12: rationale: 4097 bytes, more than the limit of 4096");
  // an escape reaches any byte: a NUL, a bell, an escape sequence, even in one line.
  CHECK(ParseError("task: t\nname: \"a\\0b\"\n" + modes) ==
        "d.yaml:2:7: name: control character 0x00 at byte 1 (one line of text)");
  CHECK(ParseError("task: t\nname: \"two\\nlines\"\n" + modes) ==
        "d.yaml:2:7: name: control character 0x0a at byte 3 (one line of text)");
  CHECK(ParseError("task: t\nname: n\nrationale: \"ok\\n\\tthen \\e[2J\"\n" + modes) ==
        "d.yaml:3:12: rationale: control character 0x1b at byte 9 (only newlines and tabs are "
        "allowed)");
  CHECK(ParseError("task: t\nname: n\nrationale: \"two\\nlines\\tand a tab\"\n" + modes) == "");
}

TEST_CASE("design: hostile files fail fast with a clear error", "[design]") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "lemca_design_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "huge.yaml";
  {
    std::ofstream out(file, std::ios::binary);
    out << kMinimal << "rationale: \"" << std::string(10 << 20, 'x') << "\"\n";
  }
  std::string message;
  try {
    lemca::LoadDesignFile(file);
  } catch (const Error& e) {
    message = e.what();
  }
  REQUIRE(message.rfind(file.string() + ": file is ", 0) == 0);
  std::filesystem::remove_all(dir);
  REQUIRE(ParseError(std::string("task: t\0", 8)) ==
          "d.yaml:1:8: not a text file: control character 0x00");
}
