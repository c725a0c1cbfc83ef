// A task that is not point-to-disk, for the engine's own tests (engine/sim, engine/eval,
// engine/rl): a point on a line. Both sides of a task in one header.
//
//   p_{t+1} = clamp(p_t + 0.1 u, -2, 2)     u in [-1, 1]; s_0 = start (or uniform in ±1)
//   r_t = 1[|p_{t+1}| < 0.1]               horizon 20 (TaskInfo only)
//   Probe{scale, noise, history}            reading = scale·p + noise·N(0, 1), width 1
//   variables p, reading                    reading = the current mode's newest Probe value
//                                           (-1 in a blind mode) when `readings` is set
//   privileged (p), potential Φ₁ = -|p|     when `potential` is set
//   episode metric inside_steps             summary: inside_rate = Σ inside / Σ steps
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/check.h"
#include "engine/design/task_info.h"
#include "engine/sim/task_env.h"

namespace lemca::test {

class FakeInfo : public TaskInfo {
 public:
  FakeInfo() {
    variables_ = {{"p", -2.0, 2.0, "position"}, {"reading", -1.0, 20.0, "current probe value"}};
    ParamSpec scale{"scale", ParamSpec::Kind::kReal, false, 0.0, 10.0};
    scale.default_number = 1.0;
    ParamSpec noise{"noise", ParamSpec::Kind::kReal, false, 0.0, 1.0};
    ParamSpec history{"history", ParamSpec::Kind::kInt, false, 1, 8};
    history.default_number = 1;
    sensors_ = {{"Probe", {scale, noise, history}, "p times scale"}};
  }
  std::string_view name() const override { return "fake-line"; }
  int horizon() const override { return 20; }
  double control_dt() const override { return 0.1; }
  const std::vector<VariableSpec>& variables() const override { return variables_; }
  const std::vector<SensorType>& sensor_types() const override { return sensors_; }
  const std::vector<ParamSpec>& planner_params() const override { return planner_; }
  std::vector<std::string> cost_structures() const override { return {"Unit"}; }
  int ReadingWidth(const SensorSpec&) const override { return 1; }
  double ModeCost(const Mode& mode, std::string_view) const override {
    return static_cast<double>(mode.sensors.size());
  }
  std::string CostModelText(std::string_view) const override { return "1 per probe"; }

 private:
  std::vector<VariableSpec> variables_;
  std::vector<SensorType> sensors_;
  std::vector<ParamSpec> planner_;
};

struct LineInstance : public EnvInstance {
  double p = 0.0;
  int inside = 0;  // steps of this episode inside |p| < 0.1
};

class ProbeReader : public SensorReader {
 public:
  ProbeReader(double scale, double noise) : scale_(scale), noise_(noise) {}
  int width() const override { return 1; }
  void Read(const EnvInstance& env, Rng* rng, float* out) const override {
    const double p = static_cast<const LineInstance&>(env).p;
    out[0] = static_cast<float>(scale_ * p + (noise_ > 0.0 ? noise_ * rng->Normal() : 0.0));
  }

 private:
  double scale_, noise_;
};

class FakeEnv : public TaskEnv {
 public:
  struct Options {
    bool readings = false;   // variables read the current mode's Probe
    bool potential = false;  // Φ₁ = -|p|
    double start = NAN;      // fixed s_0 (NaN: uniform in [-1, 1])
  };
  FakeEnv() = default;
  explicit FakeEnv(Options o) : o_(o) {}

  std::string_view name() const override { return "fake-line"; }
  int act_dim() const override { return 1; }
  int priv_dim() const override { return 1; }
  std::unique_ptr<EnvInstance> NewInstance() const override {
    return std::make_unique<LineInstance>();
  }
  void Reset(EnvInstance* env, Rng* rng, bool) const override {
    auto* l = static_cast<LineInstance*>(env);
    l->p = std::isnan(o_.start) ? 2.0 * rng->Uniform() - 1.0 : o_.start;
    l->inside = 0;
  }
  StepOut Step(EnvInstance* env, const float* action, Rng*) const override {
    auto* l = static_cast<LineInstance*>(env);
    l->p = std::clamp(l->p + 0.1 * action[0], -2.0, 2.0);
    const bool in = std::abs(l->p) < 0.1;
    l->inside += in ? 1 : 0;
    return {in ? 1.0 : 0.0, false};
  }
  void Privileged(const EnvInstance& env, float* priv) const override {
    priv[0] = static_cast<float>(static_cast<const LineInstance&>(env).p);
  }
  VariableSource variable_source() const override {
    return o_.readings ? VariableSource::kReadings : VariableSource::kState;
  }
  void Variables(const EnvInstance& env, double* vars) const override {
    vars[0] = static_cast<const LineInstance&>(env).p;
    vars[1] = -1.0;
  }
  void ReadingVariables(const EnvInstance& env, const Mode& mode, const float* row,
                        double* vars) const override {
    vars[0] = static_cast<const LineInstance&>(env).p;
    vars[1] = mode.sensors.empty() ? -1.0 : row[0];
  }
  std::unique_ptr<SensorReader> MakeSensor(const SensorSpec& spec) const override {
    if (spec.type != "Probe") throw Error("fake-line has no sensor type '" + spec.type + "'");
    return std::make_unique<ProbeReader>(spec.numbers.at("scale"), spec.numbers.at("noise"));
  }
  bool has_potential() const override { return o_.potential; }
  float Potential(const float* priv) const override { return -std::abs(priv[0]); }
  std::vector<std::string> episode_metric_names() const override { return {"inside_steps"}; }
  void EpisodeMetrics(const EnvInstance& env, double* out) const override {
    out[0] = static_cast<const LineInstance&>(env).inside;
  }
  std::vector<std::pair<std::string, double>> SummarizeEpisodes(
      const std::vector<double>& per_episode, const std::vector<double>& lengths) const override {
    double inside = 0.0, steps = 0.0;
    for (double v : per_episode) inside += v;
    for (double n : lengths) steps += n;
    return {{"inside_rate", steps > 0.0 ? inside / steps : 0.0}};
  }

 private:
  Options o_;
};

}  // namespace lemca::test
