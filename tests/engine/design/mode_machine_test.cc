#include "engine/design/mode_machine.h"

#include <catch2/catch.hpp>
#include <cstdio>
#include <ctime>
#include <thread>

#include "engine/core/check.h"
#include "engine/design/design_yaml.h"
#include "tests/engine/design/test_task.h"

using lemca::ModeMachine;

namespace {

const lemca::test::TestTask kTask;

ModeMachine Machine(const std::string& body) {
  const std::string text =
      "task: test-task\nname: n\nmodes:\n  a: {sensors: []}\n  b: {sensors: []}\n"
      "  c: {sensors: []}\n" +
      body;
  return ModeMachine(lemca::ParseDesign(text, "m.yaml"), kTask);
}

}  // namespace

TEST_CASE("mode machine: the first matching initial rule wins", "[mode_machine]") {
  const ModeMachine m = Machine(
      "initial:\n  - {mode: c, when: \"r < 0.5\"}\n  - {mode: b, when: \"r < 1\"}\n  - {mode: "
      "a}\n");
  REQUIRE(m.num_modes() == 3);
  REQUIRE(m.num_variables() == 4);
  REQUIRE(m.mode_names() == std::vector<std::string>{"a", "b", "c"});
  const double near[4] = {0, 0, 0.2, 0};
  const double mid[4] = {0, 0, 0.7, 0};
  const double far[4] = {0, 0, 1.2, 0};
  REQUIRE(m.Initial(near) == 2);
  REQUIRE(m.Initial(mid) == 1);
  REQUIRE(m.Initial(far) == 0);
}

TEST_CASE("mode machine: no matching initial rule is an error naming the state", "[mode_machine]") {
  const ModeMachine m = Machine("initial:\n  - {mode: a, when: \"x > 0\"}\n");
  const double state[4] = {-0.5, 0.25, 1, 3};
  REQUIRE(m.TryInitial(state) == -1);
  try {
    m.Initial(state);
    FAIL("no throw");
  } catch (const lemca::Error& e) {
    REQUIRE(std::string(e.what()) ==
            "no initial rule holds at the state x=-0.5, y=0.25, r=1, theta=3");
  }
}

TEST_CASE("mode machine: transitions are ordered, first true fires, else stay", "[mode_machine]") {
  const ModeMachine m = Machine(
      "transitions:\n"
      "  - {from: a, to: b, when: \"x > 0\"}\n"
      "  - {from: a, to: c, when: \"x > 1\"}\n"  // shadowed by the first when x > 1
      "  - {from: b, to: c, when: \"y > 0\"}\n"
      "  - {from: b, to: a, when: \"y > 0 || x < 0\"}\n"
      "  - {from: c, to: c, when: \"r < 1\"}\n"  // a self-transition guards the next one
      "  - {from: c, to: a, when: \"r < 2\"}\n");
  const auto next = [&](int mode, double x, double y, double r) {
    const double state[4] = {x, y, r, 0};
    return m.Next(mode, state);
  };
  REQUIRE(next(0, 2, 0, 0) == 1);
  REQUIRE(next(0, 0.5, 0, 0) == 1);
  REQUIRE(next(0, -1, 0, 0) == 0);  // nothing holds: stay
  REQUIRE(next(1, 0, 1, 0) == 2);
  REQUIRE(next(1, -1, -1, 0) == 0);
  REQUIRE(next(1, 1, -1, 0) == 1);
  REQUIRE(next(2, 0, 0, 0.5) == 2);
  REQUIRE(next(2, 0, 0, 1.5) == 0);
  REQUIRE_THROWS_AS(next(3, 0, 0, 0), lemca::Error);
}

TEST_CASE("mode machine: a non-finite predicate value is false", "[mode_machine]") {
  const ModeMachine m = Machine(
      "transitions:\n  - {from: a, to: b, when: \"1 / r\"}\n  - {from: a, to: c, when: "
      "\"sqrt(x)\"}\n");
  const double zero[4] = {-1, 0, 0, 0};
  REQUIRE(m.Next(0, zero) == 0);
  const double fine[4] = {4, 0, 0.5, 0};
  REQUIRE(m.Next(0, fine) == 1);
}

TEST_CASE("mode machine: unknown modes and bad predicates throw with positions", "[mode_machine]") {
  REQUIRE_THROWS_WITH(Machine("transitions:\n  - {from: a, to: d, when: \"x > 0\"}\n"),
                      "m.yaml:8:19: unknown mode 'd'; known: a, b, c");
  REQUIRE_THROWS_WITH(Machine("transitions:\n  - {from: a, to: b, when: \"x > 0 && z\"}\n"),
                      "m.yaml:8:38: predicate: unknown variable 'z'; known: x, y, r, theta, pi");
}

TEST_CASE("mode machine: copies are independent and usable from other threads", "[mode_machine]") {
  const ModeMachine m = Machine("transitions:\n  - {from: a, to: b, when: \"x > y\"}\n");
  std::vector<ModeMachine> copies;
  for (int t = 0; t < 4; ++t) copies.push_back(m.Clone());
  std::vector<int> wrong(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 20000; ++i) {
        const double x = (i % 7) - 3.0 + t;
        const double y = (i % 5) - 2.0;
        const double state[4] = {x, y, 0, 0};
        if (copies[t].Next(0, state) != (x > y ? 1 : 0)) ++wrong[t];
      }
    });
  }
  for (auto& thread : threads) thread.join();
  REQUIRE(wrong == std::vector<int>(4, 0));
  ModeMachine assigned = Machine("");
  assigned = m;
  const double state[4] = {1, 0, 0, 0};
  REQUIRE(assigned.Next(0, state) == 1);
  ModeMachine moved = std::move(assigned);
  REQUIRE(moved.Next(0, state) == 1);
}

TEST_CASE("mode machine: Next costs tens of nanoseconds", "[mode_machine][timing]") {
  // the SPEC example: two modes, one transition out of each.
  const ModeMachine m(lemca::ParseDesign(lemca::test::kSpecExample, "spec.yaml"), kTask);
  const int steps = 2000000;
  int mode = 0;
  const std::clock_t start = std::clock();  // processor time: the machine may be busy
  for (int i = 0; i < steps; ++i) {
    const double r = (i % 100) * 0.0004;  // crosses 0.01 every 100 steps
    const double state[4] = {r, 0, r, 0};
    mode = m.Next(mode, state);
  }
  const double ns = 1e9 * static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC / steps;
  std::printf("mode machine: %.1f ns per Next() (2-transition design)\n", ns);
  REQUIRE(mode >= 0);
  REQUIRE(ns < 2000);  // generous: shared 2-core machines
}
