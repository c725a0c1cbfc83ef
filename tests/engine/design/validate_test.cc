#include "engine/design/validate.h"

#include <catch2/catch.hpp>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "engine/core/check.h"
#include "engine/design/design_yaml.h"
#include "engine/design/limits.h"
#include "tests/engine/design/test_task.h"

using lemca::Design;
using lemca::ParseDesign;

namespace {

const lemca::test::TestTask kTask;
const lemca::test::TestTask kPlannerTask(true);

const lemca::TaskInfo& Lookup(std::string_view name) {
  if (name == kTask.name()) return kTask;
  if (name == kPlannerTask.name()) return kPlannerTask;
  throw lemca::Error("unknown task '" + std::string(name) + "'; known: test-task, test-planner");
}

// every diagnostic of a design text, one per line ("" when valid).
std::string Diagnose(const std::string& text) {
  return lemca::ValidateDesignText(text, "v.yaml", Lookup).Message();
}

// a design of the test task with the given modes and the rest.
std::string WithModes(const std::string& modes, const std::string& rest = "") {
  return "task: test-task\nname: n\nmodes:\n" + modes + rest;
}

}  // namespace

TEST_CASE("validate: the SPEC example is valid and gets its defaults", "[validate]") {
  const lemca::Validation v =
      lemca::ValidateDesignText(lemca::test::kSpecExample, "s.yaml", Lookup);
  REQUIRE(v.Message().empty());
  REQUIRE(v.ok());
  REQUIRE(v.task == &kTask);
  const std::string gps = WithModes("  a:\n    sensors:\n      - {type: GPS, sigma_xy: 0.05}\n");
  const lemca::Validation g = lemca::ValidateDesignText(gps, "g.yaml", Lookup);
  REQUIRE(g.ok());
  REQUIRE(g.design.modes[0].sensors[0].numbers.at("history") == 1);  // filled default
  const lemca::Validation c = lemca::ValidateDesignText(
      WithModes("  a:\n    sensors: [{type: Camera}]\n"), "c.yaml", Lookup);
  REQUIRE(c.ok());
  REQUIRE(c.design.modes[0].sensors[0].strings.at("quality") == "B");
}

TEST_CASE("validate: sensor types and parameters", "[validate]") {
  REQUIRE(Diagnose(WithModes("  a:\n    sensors: [{type: GSP, sigma_xy: 0.01}]\n")) ==
          "v.yaml:5:15: modes.a.sensors[0]: unknown sensor type 'GSP' (did you mean 'GPS'?); "
          "known: GPS, SectorRadar, Camera");
  REQUIRE(Diagnose(WithModes("  a:\n    sensors: [{type: SectorRadar, sector: 8}]\n")) ==
          "v.yaml:5:15: modes.a.sensors[0]: SectorRadar: missing required parameter 'sectors'\n"
          "v.yaml:5:43: modes.a.sensors[0]: SectorRadar: unknown parameter 'sector' (did you mean "
          "'sectors'?); known: sectors, offset, bands, sigma_theta, sigma_r, history");
  REQUIRE(Diagnose(WithModes("  a:\n    sensors: [{type: SectorRadar, sectors: 8.5}]\n")) ==
          "v.yaml:5:44: modes.a.sensors[0]: SectorRadar: 'sectors' must be an integer, got 8.5");
  REQUIRE(Diagnose(WithModes("  a:\n    sensors: [{type: SectorRadar, sectors: 400}]\n")) ==
          "v.yaml:5:44: modes.a.sensors[0]: SectorRadar: 'sectors' = 400 is outside [1, 360]");
  REQUIRE(
      Diagnose(WithModes("  a:\n    sensors: [{type: SectorRadar, sectors: eight}]\n")) ==
      "v.yaml:5:44: modes.a.sensors[0]: SectorRadar: 'sectors' must be an integer, got 'eight'");
  REQUIRE(
      Diagnose(WithModes("  a:\n    sensors: [{type: SectorRadar, sectors: 8, bands: 0.5}]\n")) ==
      "v.yaml:5:54: modes.a.sensors[0]: SectorRadar: 'bands' must be a list of numbers, got 0.5");
  REQUIRE(Diagnose(WithModes(
              "  a:\n    sensors: [{type: SectorRadar, sectors: 8, bands: [0.5, 1.5]}]\n")) ==
          "v.yaml:5:54: modes.a.sensors[0]: SectorRadar: 'bands[1]' = 1.5 is outside [0, 1]");
  REQUIRE(Diagnose(WithModes(
              "  a:\n    sensors: [{type: SectorRadar, sectors: 8, bands: [0.5, 0.2]}]\n")) ==
          "v.yaml:5:15: modes.a.sensors[0]: SectorRadar: bands must be strictly increasing");
  REQUIRE(Diagnose(WithModes("  a:\n    sensors: [{type: GPS, sigma_xy: 0.2}]\n")) ==
          "v.yaml:5:37: modes.a.sensors[0]: GPS: 'sigma_xy' = 0.2 is not one of 0, 0.01, 0.05, "
          "0.1, 0.5");
  REQUIRE(Diagnose(WithModes("  a:\n    sensors: [{type: Camera, quality: G}]\n")) ==
          "v.yaml:5:39: modes.a.sensors[0]: Camera: 'quality' = 'G' is not one of A, B, C");
  REQUIRE(Diagnose(WithModes("  a:\n    sensors: [{type: Camera, quality: 1}]\n")) ==
          "v.yaml:5:39: modes.a.sensors[0]: Camera: 'quality' must be a string, got 1");
  REQUIRE(Diagnose(
              WithModes("  a:\n    sensors: [{type: Camera}, {type: Camera}, {type: Camera}]\n")) ==
          "v.yaml:4:3: modes.a: at most two sensors per mode");
}

TEST_CASE("validate: planners are required exactly when the task has one", "[validate]") {
  REQUIRE(Diagnose(WithModes("  a:\n    sensors: []\n    planner: {n_samples: 256}\n")) ==
          "v.yaml:6:14: modes.a.planner: task test-task has no planner");
  const std::string planner = "task: test-planner\nname: n\nmodes:\n  a:\n    sensors: []\n";
  REQUIRE(Diagnose(planner) == "v.yaml:4:3: modes.a: planner is required for task test-planner");
  REQUIRE(
      Diagnose(planner + "    planner: {n_samples: 300, n_iters: 9, horizon: 3, perod: 2}\n") ==
      "v.yaml:6:26: modes.a.planner: 'n_samples' = 300 is not one of 256, 512, 1024\n"
      "v.yaml:6:40: modes.a.planner: 'n_iters' = 9 is outside [1, 5]\n"
      "v.yaml:6:62: modes.a.planner: unknown parameter 'perod' (did you mean 'period'?); known: "
      "n_samples, n_iters, horizon, period");
  const lemca::Validation ok = lemca::ValidateDesignText(
      planner + "    planner: {n_samples: 512, n_iters: 2}\n", "p.yaml", Lookup);
  REQUIRE(ok.Message().empty());
  REQUIRE(ok.design.modes[0].planner->numbers.at("horizon") == 2.0);
  REQUIRE(ok.design.modes[0].planner->numbers.at("period") == 1.0);
}

TEST_CASE("validate: mode names in transitions and initial rules", "[validate]") {
  const std::string modes = "  approach: {sensors: []}\n  inside: {sensors: []}\n";
  REQUIRE(Diagnose(WithModes(modes,
                             "transitions:\n"
                             "  - {from: aproach, to: inside, when: \"r < 0.01\"}\n"
                             "  - {from: inside, to: outside, when: \"r >= 0.01\"}\n"
                             "initial:\n"
                             "  - {mode: approach}\n"
                             "  - {mode: insde, when: \"r < 0.01\"}\n")) ==
          "v.yaml:7:12: transitions[0].from: unknown mode 'aproach' (did you mean 'approach'?); "
          "known: approach, inside\n"
          "v.yaml:8:24: transitions[1].to: unknown mode 'outside' (did you mean 'inside'?); known: "
          "approach, inside\n"
          "v.yaml:10:5: initial[0]: only the last rule may omit 'when'\n"
          "v.yaml:11:12: initial[1].mode: unknown mode 'insde' (did you mean 'inside'?); known: "
          "approach, inside");
  Design d = ParseDesign(WithModes(modes), "dup.yaml");
  d.modes[1].name = "approach";
  const auto diagnostics = lemca::ValidateDesign(d, kTask);
  REQUIRE(diagnostics.size() == 1);
  REQUIRE(diagnostics[0].ToString() == "dup.yaml:5:3: modes.approach: duplicate mode name");
}

TEST_CASE("validate: predicates compile with the task's variables", "[validate]") {
  REQUIRE(
      Diagnose(WithModes("  a: {sensors: []}\n  b: {sensors: []}\n",
                         "transitions:\n"
                         "  - {from: a, to: b, when: \"r < 0.01 && dist < 1\"}\n"
                         "  - {from: b, to: a, when: \"floor(r) > 0\"}\n"
                         "  - {from: b, to: a, when: \"r >\"}\n")) ==
      "v.yaml:7:41: transitions[0].when: predicate: unknown variable 'dist'; known: x, y, r, "
      "theta, pi\n"
      "v.yaml:8:29: transitions[1].when: predicate: unknown function 'floor'; known: abs, sqrt, "
      "exp, log, sin, cos, tan, atan2, min, max, hypot, clamp\n"
      "v.yaml:9:32: transitions[2].when: predicate: unexpected end of predicate");
}

TEST_CASE("validate: probes catch division by zero and other non-finite arithmetic", "[validate]") {
  const std::string modes = "  a: {sensors: []}\n  b: {sensors: []}\n";
  REQUIRE(
      Diagnose(
          WithModes(modes,
                    "transitions:\n"
                    "  - {from: a, to: b, when: \"1 / r > 5\"}\n"
                    "  - {from: b, to: a, when: \"log(r) < -3\"}\n"
                    "  - {from: b, to: a, when: \"sqrt(x) > 0.5\"}\n"
                    "  - {from: b, to: a, when: \"exp(1000 * r) > 1\"}\n"
                    "  - {from: b, to: a, when: \"r > 0 ? 1 / r > 5 : 0\"}\n")) ==  // guarded: fine
      "v.yaml:7:29: transitions[0].when: division by zero or log(0) at the probe state x=-1.5, "
      "y=-1.5, r=0, theta=-3.14159\n"
      "v.yaml:8:29: transitions[1].when: division by zero or log(0) at the probe state x=-1.5, "
      "y=-1.5, r=0, theta=-3.14159\n"
      "v.yaml:9:29: transitions[2].when: invalid operation (such as sqrt(-1), log(-1) or 0/0) at "
      "the probe state x=-1.5, y=-1.5, r=0, theta=-3.14159\n"
      "v.yaml:10:29: transitions[3].when: overflow to infinity at the probe state x=-1.5, "
      "y=-1.5, r=0.75, theta=-3.14159");
  // constant sub-expressions are evaluated on the probes too.
  REQUIRE(Diagnose(WithModes(modes, "transitions:\n  - {from: a, to: b, when: \"r < 1/0\"}\n"))
              .find("division by zero or log(0)") != std::string::npos);
}

TEST_CASE("validate: initial rules must cover every probe state", "[validate]") {
  const std::string modes = "  a: {sensors: []}\n  b: {sensors: []}\n";
  REQUIRE(Diagnose(WithModes(modes,
                             "transitions:\n  - {from: a, to: b, when: \"r < 0.5\"}\n"
                             "initial:\n  - {mode: a, when: \"x > 0\"}\n")) ==
          "v.yaml:8:1: initial: no rule holds at the probe state x=-1.5, y=-1.5, r=0, "
          "theta=-3.14159; end the rules with one without 'when'");
  // rules that cover the whole range without a catch-all are fine.
  REQUIRE(
      Diagnose(
          WithModes(modes,
                    "transitions:\n  - {from: a, to: b, when: \"r < 0.5\"}\n"
                    "initial:\n  - {mode: a, when: \"x > 0\"}\n  - {mode: b, when: \"x <= 0\"}\n"))
          .empty());
}

TEST_CASE("validate: modes that can never be entered", "[validate]") {
  const std::string modes = "  a: {sensors: []}\n  b: {sensors: []}\n  c: {sensors: []}\n";
  // c has no way in; b is entered by a transition.
  REQUIRE(Diagnose(WithModes(modes, "transitions:\n  - {from: a, to: b, when: \"r < 0.01\"}\n")) ==
          "v.yaml:6:3: modes.c: mode can never be entered: no initial rule selects it and no "
          "transition from a reachable mode into it holds on any probe state");
  // a transition into c that never holds, and one that is shadowed by an earlier one.
  REQUIRE(Diagnose(WithModes(modes,
                             "transitions:\n"
                             "  - {from: a, to: b, when: \"r < 1\"}\n"
                             "  - {from: a, to: c, when: \"r < 0.5\"}\n"
                             "  - {from: b, to: c, when: \"r > 2\"}\n")) ==
          "v.yaml:6:3: modes.c: mode can never be entered: no initial rule selects it and no "
          "transition from a reachable mode into it holds on any probe state");
  // a narrow region still found: thresholds of the predicates are probed.
  REQUIRE(Diagnose(WithModes(modes,
                             "transitions:\n"
                             "  - {from: a, to: b, when: \"r < 0.001 && abs(x - 0.3) < 1e-5\"}\n"
                             "  - {from: b, to: c, when: \"theta > 3.14159 && y < -1.4999\"}\n"))
              .empty());
  // c reachable only from b, which is unreachable.
  REQUIRE(Diagnose(WithModes(modes,
                             "transitions:\n"
                             "  - {from: b, to: c, when: \"r < 1\"}\n"
                             "initial:\n  - {mode: a}\n")) ==
          "v.yaml:5:3: modes.b: mode can never be entered: no initial rule selects it and no "
          "transition from a reachable mode into it holds on any probe state\n"
          "v.yaml:6:3: modes.c: mode can never be entered: no initial rule selects it and no "
          "transition from a reachable mode into it holds on any probe state");
}

TEST_CASE("validate: probe states are deterministic and span the ranges", "[validate]") {
  const Design d = ParseDesign(lemca::test::kSpecExample, "s.yaml");
  const std::vector<double> a = lemca::ProbeStates(kTask, d);
  REQUIRE(a == lemca::ProbeStates(kTask, d));
  REQUIRE(a.size() % 4 == 0);
  const size_t count = a.size() / 4;
  REQUIRE(count > 2048);
  REQUIRE(count < 5000);
  bool r_zero = false, r_below = false, x_lo = false, x_hi = false;
  for (size_t p = 0; p < count; ++p) {
    const double* s = &a[4 * p];
    REQUIRE(s[0] >= -1.5);
    REQUIRE(s[0] <= 1.5);
    REQUIRE(s[2] >= 0.0);
    x_lo |= s[0] == -1.5;
    x_hi |= s[0] == 1.5;
    r_zero |= s[2] == 0.0;
    r_below |= s[2] > 0.0099 && s[2] < 0.01;  // next to the literal 0.01
  }
  REQUIRE((r_zero && r_below && x_lo && x_hi));
}

TEST_CASE("validate: unknown task, parse errors and files", "[validate]") {
  REQUIRE(Diagnose("task: test-tsk\nname: n\nmodes: {a: {sensors: []}}\n") ==
          "v.yaml:1:1: task: unknown task 'test-tsk'; known: test-task, test-planner");
  REQUIRE(Diagnose("task: [\n") == "v.yaml:2:1: invalid YAML: end of sequence flow not found");
  const auto dir = std::filesystem::temp_directory_path() / "lemca_validate_test";
  std::filesystem::create_directories(dir);
  const auto bad = dir / "bad.yaml";
  std::ofstream(bad) << WithModes("  a: {sensors: [{type: GPS}]}\n  b: {sensors: []}\n");
  try {
    lemca::LoadAndValidate(bad, Lookup);
    FAIL("no throw");
  } catch (const lemca::Error& e) {
    REQUIRE(std::string(e.what()) ==
            bad.string() +
                ":4:17: modes.a.sensors[0]: GPS: missing required parameter 'sigma_xy'\n" +
                bad.string() +
                ":5:3: modes.b: mode can never be entered: no initial rule selects it and no "
                "transition from a reachable mode into it holds on any probe state");
  }
  const auto good = dir / "good.yaml";
  std::ofstream(good) << lemca::test::kSpecExample;
  const lemca::TaskInfo* task = nullptr;
  const Design d = lemca::LoadAndValidate(good, Lookup, &task);
  REQUIRE(task == &kTask);
  REQUIRE(d.modes.size() == 2);
  REQUIRE(lemca::ValidateDesignFile(dir / "none.yaml", Lookup).Message() ==
          (dir / "none.yaml").string() + ": no such file");
  std::filesystem::remove_all(dir);
}

TEST_CASE("validate: a large design validates in well under a second", "[validate]") {
  // the largest design allowed (kMaxModes modes), in a ring of transitions.
  const int n = lemca::kMaxModes;
  std::string modes;
  std::string transitions = "transitions:\n";
  for (int i = 0; i < n; ++i) {
    modes += "  m" + std::to_string(i) +
             ": {sensors: [{type: SectorRadar, sectors: " + std::to_string(i + 1) + "}]}\n";
    transitions += "  - {from: m" + std::to_string(i) + ", to: m" + std::to_string((i + 1) % n) +
                   ", when: \"hypot(x, y) < " + std::to_string(0.05 * (i + 1)) +
                   " && abs(atan2(y, x) - theta) < 3\"}\n";
  }
  const std::clock_t start = std::clock();
  REQUIRE(Diagnose(WithModes(modes, transitions)).empty());
  REQUIRE(static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC < 1.0);  // processor s
}

TEST_CASE("validate: modes and sensors per mode are capped at documented limits", "[validate]") {
  const auto modes = [](int n, int sensors) {
    std::string text;
    for (int i = 0; i < n; ++i) {
      text += "  m" + std::to_string(i) + ":\n    sensors:\n";
      for (int s = 0; s < sensors; ++s) text += "      - {type: GPS, sigma_xy: 0.05}\n";
    }
    return text;
  };
  CHECK(Diagnose(WithModes(modes(lemca::kMaxModes, 1))).find("limit") == std::string::npos);
  const std::string many = Diagnose(WithModes(modes(2000, 1)));
  CHECK_THAT(many, Catch::Contains("modes: 2000 modes, more than the limit of 16"));
  const std::string crowded = Diagnose(WithModes(modes(1, lemca::kMaxSensorsPerMode + 1)));
  CHECK_THAT(crowded, Catch::Contains("modes.m0: 9 sensors, more than the limit of 8 per mode"));
  // (the test task allows two sensors per mode itself: only the cap's message is checked.)
  CHECK(Diagnose(WithModes(modes(1, lemca::kMaxSensorsPerMode))).find("more than the limit") ==
        std::string::npos);
}

TEST_CASE("validate: an evaluation is capped in episodes and in steps", "[validate]") {
  CHECK_NOTHROW(lemca::CheckEvaluationSize(1000, 500));
  CHECK_THROWS_WITH(lemca::CheckEvaluationSize(4194304, 500),
                    "evaluate: episodes must be in [1, 16384], got 4194304");
  CHECK_THROWS_WITH(lemca::CheckEvaluationSize(0, 500), Catch::Contains("got 0"));
  CHECK_THROWS_WITH(lemca::CheckEvaluationSize(16384, 1000),
                    Catch::Contains("16384 episodes of 1000 steps") &&
                        Catch::Contains("use at most 8388 episodes"));
}
