#include "tasks/point-to-disk/point_to_disk_env.h"

#include "tasks/point-to-disk/point_to_disk_sensors.h"

namespace lemca::p2d {

std::unique_ptr<EnvInstance> PointToDiskEnv::NewInstance() const {
  return std::make_unique<PointInstance>();
}

void PointToDiskEnv::Reset(EnvInstance* env, Rng* rng, bool training) const {
  // uniform on the unit circle, for training and evaluation alike.
  auto* p = static_cast<PointInstance*>(env);
  const double angle = 2.0 * std::numbers::pi * rng->Uniform();
  p->x = std::cos(angle);
  p->y = std::sin(angle);
}

StepOut PointToDiskEnv::Step(EnvInstance* env, const float* action, Rng* rng) const {
  auto* p = static_cast<PointInstance*>(env);
  return {StepPoint(action[0], action[1], rng, &p->x, &p->y), false};
}

void PointToDiskEnv::Privileged(const EnvInstance& env, float* priv) const {
  // (cos θ, sin θ) = x / r without the trigonometry; θ = atan2(0, 0) = 0 at the origin.
  const auto& p = static_cast<const PointInstance&>(env);
  const double r = std::sqrt(p.x * p.x + p.y * p.y);
  priv[0] = static_cast<float>(r);
  priv[1] = r > 0.0 ? static_cast<float>(p.x / r) : 1.0f;
  priv[2] = r > 0.0 ? static_cast<float>(p.y / r) : 0.0f;
}

void PointToDiskEnv::Variables(const EnvInstance& env, double* vars) const {
  const auto& p = static_cast<const PointInstance&>(env);
  vars[0] = p.x;
  vars[1] = p.y;
  vars[2] = std::sqrt(p.x * p.x + p.y * p.y);
  vars[3] = std::atan2(p.y, p.x);
}

std::unique_ptr<SensorReader> PointToDiskEnv::MakeSensor(const SensorSpec& spec) const {
  return MakePointToDiskSensor(spec);
}

}  // namespace lemca::p2d
