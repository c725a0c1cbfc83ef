// batch engine: determinism across threads, auto-reset, transitions, histories, padding, costs.
#include "engine/sim/batch_env.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <set>

#include "engine/core/check.h"
#include "engine/core/hash.h"
#include "engine/design/design_yaml.h"
#include "engine/design/mode_machine.h"
#include "engine/design/validate.h"
#include "tasks/point-to-disk/point_to_disk_sensors.h"
#include "tasks/task_registry.h"

namespace lemca {
namespace {

// three modes: coarse radar far out, gps near the disk, blind inside.
constexpr const char* kMixed = R"(task: point-to-disk
name: mixed
modes:
  far:
    sensors:
      - {type: SectorRadar, sectors: 8, bands: [0.1, 0.5], sigma_theta: 0.2, sigma_r: 0.05, history: 2}
  near:
    sensors:
      - {type: GPS, sigma_xy: 0.01, history: 3}
  inside:
    sensors: []
transitions:
  - {from: far, to: near, when: "r < 0.3"}
  - {from: near, to: inside, when: "r < 0.01"}
  - {from: inside, to: near, when: "r >= 0.01"}
  - {from: near, to: far, when: "r > 0.5"}
initial:
  - {mode: far}
)";

// sense exactly far out, switch sensing off inside the disk (SPEC §3 example shape).
constexpr const char* kBraking = R"(task: point-to-disk
name: braking
modes:
  approach:
    sensors:
      - {type: GPS, sigma_xy: 0.000001}
  inside:
    sensors: []
transitions:
  - {from: approach, to: inside, when: "r < 0.01"}
  - {from: inside, to: approach, when: "r >= 0.01"}
initial:
  - {mode: inside, when: "r < 0.01"}
  - {mode: approach}
)";

// a wide gps mode (3 x 2 values) and a narrow radar mode (2 x 2 values), switched from outside.
constexpr const char* kStack = R"(task: point-to-disk
name: stack
modes:
  g:
    sensors:
      - {type: GPS, sigma_xy: 0.000001, history: 3}
  s:
    sensors:
      - {type: SectorRadar, sectors: 4, history: 2}
transitions:
  - {from: g, to: s, when: "r > 1.4"}
  - {from: s, to: g, when: "r > 1.4"}
initial:
  - {mode: g}
)";

struct P2d {
  std::unique_ptr<TaskEnv> task = MakeTaskEnv("point-to-disk");
  const TaskInfo& info = GetTaskInfo("point-to-disk");

  Design Load(const char* yaml) const {
    Design d = ParseDesign(yaml, "<test>");
    ApplyDefaults(&d, info);
    const auto diagnostics = ValidateDesign(d, info);
    for (const auto& diag : diagnostics) FAIL(diag.ToString());
    return d;
  }
};

// a config of `envs` envs and `seed`, the rest default (cost structure, chunks of 64).
BatchConfig Config(int envs, uint64_t seed = 0, std::string cost_structure = "") {
  BatchConfig config;
  config.num_envs = envs;
  config.seed = seed;
  config.cost_structure = std::move(cost_structure);
  return config;
}

// u = clamp(-gain x) from the interpretable state, plus exploration noise.
void Controller(const BatchEnv& env, double gain, double noise, Rng* rng, float* actions) {
  for (int i = 0; i < env.num_envs(); ++i) {
    const double* v = &env.vars()[size_t(i) * env.num_vars()];
    for (int j = 0; j < 2; ++j) {
      const double u = -gain * v[j] + (noise > 0 ? noise * rng->Normal() : 0.0);
      actions[2 * i + j] = static_cast<float>(std::clamp(u, -1.0, 1.0));
    }
  }
}

// equal up to the 1e-6 gps noise the task's domain requires.
bool Near(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return false;
  for (size_t k = 0; k < a.size(); ++k) {
    if (std::abs(a[k] - b[k]) > 2e-5f) return false;
  }
  return true;
}

template <typename T>
void Mix(uint64_t* h, std::span<const T> data) {
  *h = Hash64({reinterpret_cast<const char*>(data.data()), data.size_bytes()}, *h);
}

// one fnv-1a hash of every buffer after each step.
std::vector<uint64_t> Trace(const P2d& p2d, const Design& design, BatchConfig config, int steps,
                            int threads, std::set<int>* visited = nullptr) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  BatchEnv env(*p2d.task, p2d.info, design, config);
  env.Reset();
  Rng rng(99, 0);
  std::vector<float> actions(size_t(env.num_envs()) * 2);
  std::vector<uint64_t> trace;
  for (int t = 0; t < steps; ++t) {
    Controller(env, 3.0, 0.3, &rng, actions.data());
    env.Step(actions.data());
    uint64_t h = kHashSeed;
    Mix(&h, env.obs());
    Mix(&h, env.modes());
    Mix(&h, env.priv());
    Mix(&h, env.final_priv());
    Mix(&h, env.rewards());
    Mix(&h, env.costs());
    Mix(&h, env.terminated());
    Mix(&h, env.truncated());
    Mix(&h, env.vars());
    trace.push_back(h);
    if (visited) visited->insert(env.modes().begin(), env.modes().end());
  }
  return trace;
}

TEST_CASE("same seed gives identical buffers on 1 and 2 threads, seeds differ") {
  P2d p2d;
  const Design design = p2d.Load(kMixed);
  BatchConfig config = Config(200, 7);  // chunks of 64: the last one is partial
  std::set<int> visited;
  const auto one = Trace(p2d, design, config, 520, 1, &visited);
  const auto two = Trace(p2d, design, config, 520, 2);
  CHECK(one == two);
  CHECK(visited == std::set<int>{0, 1, 2});  // every mode and the auto-reset were exercised
  config.seed = 8;
  const auto other = Trace(p2d, design, config, 520, 2);
  int same = 0;
  for (size_t t = 0; t < one.size(); ++t) same += one[t] == other[t];
  CHECK(same == 0);
}

TEST_CASE("the horizon truncates, keeps final_priv and auto-resets in the same step") {
  P2d p2d;
  const Design design = p2d.Load(kBraking);
  BatchEnv env(*p2d.task, p2d.info, design, Config(8, 3));
  env.Reset();
  const std::vector<float> start(env.priv().begin(), env.priv().end());
  const std::vector<float> zero(16, 0.0f);  // the point never moves
  for (int t = 1; t < 500; ++t) {
    env.Step(zero.data());
    REQUIRE(env.episode_step()[0] == t);
    REQUIRE(std::count(env.truncated().begin(), env.truncated().end(), 1) == 0);
  }
  env.Step(zero.data());
  const double approach_cost = env.mode_costs()[0];
  for (int i = 0; i < 8; ++i) {
    CHECK(env.truncated()[i] == 1);
    CHECK(env.terminated()[i] == 0);
    CHECK(env.episode_step()[i] == 0);
    CHECK(env.final_return()[i] == 0.0);
    CHECK(env.final_cost()[i] == Approx(500 * approach_cost));
    CHECK(env.episode_cost()[i] == 0.0);
    for (int k = 0; k < 3; ++k) CHECK(env.final_priv()[3 * i + k] == start[3 * i + k]);
    CHECK(env.priv()[3 * i + 1] != start[3 * i + 1]);  // a new start angle
    CHECK(env.priv()[3 * i] == Approx(1.0f));
    // the fresh observation reads the new start.
    CHECK(env.obs()[2 * i] == Approx(env.vars()[4 * i]).margin(1e-4));
  }
  env.Step(zero.data());
  CHECK(std::count(env.truncated().begin(), env.truncated().end(), 1) == 0);
}

TEST_CASE("privileged transitions follow the design, a proportional controller dwells") {
  P2d p2d;
  const Design design = p2d.Load(kBraking);
  BatchEnv env(*p2d.task, p2d.info, design, Config(64, 1));
  env.Reset();
  REQUIRE(env.obs_dim() == 2);
  std::vector<float> actions(128);
  Rng unused(0);
  double returns = 0.0;
  for (int t = 0; t < 500; ++t) {
    // u = -50 x from the observation: deadbeat per step; blind inside means u = 0.
    for (int i = 0; i < 64; ++i) {
      for (int j = 0; j < 2; ++j) {
        actions[2 * i + j] = std::clamp(-50.0f * env.obs()[2 * i + j], -1.0f, 1.0f);
      }
    }
    env.Step(actions.data());
    for (int i = 0; i < 64; ++i) {
      const double r_true = env.vars()[4 * i + 2];
      const int expected = r_true < 0.01 ? 1 : 0;
      if (env.truncated()[i]) {
        returns += env.final_return()[i];
        REQUIRE(env.modes()[i] == 0);  // a new start on the unit circle
      } else {
        REQUIRE(env.modes()[i] == expected);
        REQUIRE(env.rewards()[i] == (r_true < 0.01 ? 1.0f : 0.0f));
      }
      if (env.modes()[i] == 1) REQUIRE(env.obs()[2 * i] == 0.0f);
    }
  }
  const double j_mean = returns / 64;
  INFO("J of u = -50 x through a braking design: " << j_mean);
  CHECK(j_mean > 400.0);
  CHECK(j_mean < 473.0);  // nobody arrives before step 28 (README derivation)
}

TEST_CASE("transitions are tried in order, the first true one fires") {
  P2d p2d;
  const Design design = p2d.Load(R"(task: point-to-disk
name: order
modes:
  a: {sensors: []}
  b: {sensors: []}
  c: {sensors: []}
transitions:
  - {from: a, to: b, when: "r > 0.5"}
  - {from: a, to: c, when: "r > 0"}
  - {from: b, to: a, when: "r < 0.001"}
  - {from: b, to: c, when: "r > 0"}
initial:
  - {mode: a}
)");
  BatchEnv env(*p2d.task, p2d.info, design, Config(4, 1));
  env.Reset();
  CHECK(env.obs_dim() == 0);  // every mode blind: no observation at all
  CHECK(env.obs().empty());
  const std::vector<float> zero(8, 0.0f);
  std::vector<int> seen;
  for (int t = 0; t < 3; ++t) {
    seen.push_back(env.modes()[0]);
    env.Step(zero.data());
  }
  seen.push_back(env.modes()[0]);
  CHECK(seen == std::vector<int>{0, 1, 2, 2});
  CHECK(env.costs()[0] == 0.0f);
}

TEST_CASE("external next modes are honoured and checked") {
  P2d p2d;
  const Design design = p2d.Load(kMixed);
  BatchEnv env(*p2d.task, p2d.info, design, Config(10, 2));
  env.Reset();
  REQUIRE(env.obs_dim() == 10);  // max(radar 2 x (3 + 2), gps 3 x 2, blind 0)
  std::vector<float> actions(20, 0.3f);
  std::vector<int32_t> next(10);
  for (int t = 0; t < 6; ++t) {
    for (int i = 0; i < 10; ++i) next[i] = (i + t) % 3;
    env.Step(actions.data(), next.data());
    for (int i = 0; i < 10; ++i) {
      REQUIRE(env.modes()[i] == next[i]);
      const float* row = &env.obs()[10 * i];
      const int width = env.mode_obs_dims()[next[i]];
      REQUIRE(std::all_of(row + width, row + 10, [](float v) { return v == 0.0f; }));
      REQUIRE((width == 0 || std::any_of(row, row + width, [](float v) { return v != 0.0f; })));
    }
  }
  next[3] = 3;
  const int before = env.episode_step()[0];
  CHECK_THROWS_WITH(env.Step(actions.data(), next.data()), Catch::Contains("next_modes[3] = 3"));
  CHECK(env.episode_step()[0] == before);  // nothing was applied
  actions[5] = std::nanf("");
  CHECK_THROWS_WITH(env.Step(actions.data()), Catch::Contains("not finite"));
}

TEST_CASE("histories stack newest first, run on as a fifo across switches, pad with zeros") {
  P2d p2d;
  const Design design = p2d.Load(kStack);
  BatchEnv env(*p2d.task, p2d.info, design, Config(3, 5));
  env.Reset();
  REQUIRE(env.obs_dim() == 6);
  REQUIRE(env.mode_obs_dims() == std::vector<int>{6, 4});
  auto pos = [&](int i) {
    return std::vector<float>{static_cast<float>(env.vars()[4 * i]),
                              static_cast<float>(env.vars()[4 * i + 1])};
  };
  auto radar = [&](int i) {
    const double c = p2d::SectorCentroid(p2d::SectorIndex(env.vars()[4 * i + 3], 0.0, 4), 0.0, 4);
    return std::vector<float>{static_cast<float>(std::cos(c)), static_cast<float>(std::sin(c))};
  };
  auto row = [&](int i) { return std::vector<float>(&env.obs()[6 * i], &env.obs()[6 * i + 6]); };
  auto cat = [](std::vector<std::vector<float>> parts) {
    std::vector<float> all;
    for (auto& p : parts) all.insert(all.end(), p.begin(), p.end());
    return all;
  };
  const std::vector<float> pad(2, 0.0f);
  std::vector<float> actions = {0.6f, 0.2f, -0.4f, 0.7f, 0.1f, -0.9f};
  auto step = [&](int mode) {
    std::vector<int32_t> next(3, mode);
    env.Step(actions.data(), next.data());
  };

  const int i = 1;
  const auto p0 = pos(i);
  CHECK(Near(row(i), cat({p0, p0, p0})));  // reset fills every slot with the first reading
  step(0);
  const auto p1 = pos(i);
  CHECK(Near(row(i), cat({p1, p0, p0})));
  const auto before = row(i);
  step(0);
  const auto p2 = pos(i);
  const auto c2 = radar(i);
  CHECK(Near(row(i), cat({p2, p1, p0})));
  CHECK(std::equal(before.begin(), before.begin() + 4, row(i).begin() + 2));  // exact shift
  step(1);
  const auto c3 = radar(i);
  const auto p3 = pos(i);
  // entering s mid-episode: its fifo ran on while g was active, padded to the widest mode.
  CHECK(Near(row(i), cat({c3, c2, pad})));
  actions = {0.0f, 1.0f, 0.0f, 1.0f, 0.0f, 1.0f};
  step(1);
  const auto p4 = pos(i);
  CHECK(Near(row(i), cat({radar(i), c3, pad})));
  step(0);
  const auto p5 = pos(i);
  // back in g: the readings of the steps spent in s are there too, newest first.
  CHECK(Near(row(i), cat({p5, p4, p3})));
}

TEST_CASE("per-step costs are the active mode's ModeCost under the chosen structure") {
  P2d p2d;
  const Design design = p2d.Load(kMixed);
  for (const std::string structure : {"CostlyGPS", "CheapGPS"}) {
    BatchEnv env(*p2d.task, p2d.info, design, Config(16, 4, structure));
    CHECK(env.cost_structure() == structure);
    for (int m = 0; m < 3; ++m) {
      CHECK(env.mode_costs()[m] == p2d.info.ModeCost(design.modes[m], structure));
    }
    CHECK(env.mode_costs()[2] == 0.0);  // blind
    env.Reset();
    Rng rng(1, 2);
    std::vector<float> actions(32);
    std::vector<double> total(16, 0.0);
    for (int t = 0; t < 200; ++t) {
      const std::vector<int32_t> active(env.modes().begin(), env.modes().end());
      Controller(env, 3.0, 0.3, &rng, actions.data());
      env.Step(actions.data());
      for (int i = 0; i < 16; ++i) {
        REQUIRE(env.costs()[i] == static_cast<float>(env.mode_costs()[active[i]]));
        total[i] += env.mode_costs()[active[i]];
      }
    }
    for (int i = 0; i < 16; ++i) CHECK(env.episode_cost()[i] == Approx(total[i]));
  }
  CHECK(BatchEnv(*p2d.task, p2d.info, design, Config(1)).cost_structure() == "CostlyGPS");
  CHECK_THROWS_WITH(BatchEnv(*p2d.task, p2d.info, design, Config(1, 0, "Free")),
                    Catch::Contains("unknown cost structure 'Free'"));
}

TEST_CASE("full-state observation for the oracle is the privileged state") {
  P2d p2d;
  BatchConfig config = Config(5, 6);
  config.full_state_obs = true;
  BatchEnv env(*p2d.task, p2d.info, Design{}, config);
  CHECK(env.obs_dim() == 3);
  CHECK(env.num_modes() == 1);
  env.Reset();
  std::vector<float> actions(10, -0.5f);
  for (int t = 0; t < 3; ++t) {
    env.Step(actions.data());
    CHECK(std::vector<float>(env.obs().begin(), env.obs().end()) ==
          std::vector<float>(env.priv().begin(), env.priv().end()));
    CHECK(env.costs()[0] == 0.0f);
  }
}

TEST_CASE("the final observation changes no buffer, stream or result") {
  P2d p2d;
  for (const char* yaml : {kMixed, kStack}) {
    const Design design = p2d.Load(yaml);
    BatchConfig config = Config(200, 7);
    // past the auto-resets at step 500, into the switches of the second episodes.
    std::set<int> visited;
    const auto off = Trace(p2d, design, config, 800, 2);
    config.final_observation = true;
    CHECK(Trace(p2d, design, config, 800, 2, &visited) == off);
    CHECK(Trace(p2d, design, config, 800, 1) == off);
    if (yaml == kMixed) CHECK(visited.size() == 3);  // switches after the resets too
  }
}

TEST_CASE("the oracle's final observation is the state its episode ended in") {
  P2d p2d;
  BatchConfig config = Config(5, 6);
  config.full_state_obs = true;
  config.final_observation = true;
  BatchEnv env(*p2d.task, p2d.info, Design{}, config);
  env.Reset();
  std::vector<float> actions(10, -0.5f);
  for (int t = 0; t < 500; ++t) env.Step(actions.data());
  REQUIRE(std::count(env.truncated().begin(), env.truncated().end(), 1) == 5);
  const std::vector<float> final_obs(env.final_obs().begin(), env.final_obs().end());
  CHECK(final_obs == std::vector<float>(env.final_priv().begin(), env.final_priv().end()));
  CHECK(final_obs != std::vector<float>(env.obs().begin(), env.obs().end()));  // reset
}

TEST_CASE("sensor errors name the design file and position") {
  P2d p2d;
  Design design = p2d.Load(kStack);
  design.path = "bad.yaml";
  design.modes[1].sensors[0].numbers.erase("sectors");
  CHECK_THROWS_WITH(BatchEnv(*p2d.task, p2d.info, design, Config(1)),
                    Catch::StartsWith("bad.yaml:") && Catch::Contains("'sectors'"));
}

TEST_CASE("delta_modes reports the design's rule also when the caller picks the next mode") {
  P2d p2d;
  const Design design = p2d.Load(kMixed);
  BatchEnv env(*p2d.task, p2d.info, design, Config(10, 3));
  const ModeMachine machine(design, p2d.info);
  env.Reset();
  CHECK(std::all_of(env.delta_modes().begin(), env.delta_modes().end(),
                    [](int32_t m) { return m == -1; }));
  std::vector<float> actions(20, -0.4f);
  std::vector<int32_t> next(10), before(10);
  int disagreements = 0;
  for (int t = 0; t < 30; ++t) {
    for (int i = 0; i < 10; ++i) next[i] = (i + t) % 3;
    std::copy(env.modes().begin(), env.modes().end(), before.begin());
    env.Step(actions.data(), next.data());
    for (int i = 0; i < 10; ++i) {
      const double* vars = &env.vars()[static_cast<size_t>(i) * env.num_vars()];
      REQUIRE(env.delta_modes()[i] == machine.Next(before[i], vars));
      disagreements += env.delta_modes()[i] != env.modes()[i];
    }
  }
  CHECK(disagreements > 0);  // the forced modes are not δ's
  // under δ the two agree.
  env.Step(actions.data());
  CHECK(std::equal(env.modes().begin(), env.modes().end(), env.delta_modes().begin()));
}

}  // namespace
}  // namespace lemca
