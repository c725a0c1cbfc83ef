// The runtime base of the three RF-DMC tasks: a MuJoCo task (engine/sim/mujoco/) whose model
// `<task folder>/model.xml` has a site named "rangefinder" (pole tip, cup centre, fingertip)
// and an enclosure in geom group 3 (walls, floor, ceiling with contype = conaffinity = 0, so
// only rays see them). The rays see the enclosure and every body but the site's own, as
// MuJoCo's rangefinder sensor does (mj::SceneCaster). The sensor library is RayScan
// (rayscan_sensor.h); every episode is RayScanTaskInfo::horizon() = 1000 control steps
// (dm_control's 10 s / 20 s) and never terminates early.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "engine/sim/mujoco/mujoco_env.h"
#include "engine/sim/mujoco/ray_cast.h"
#include "tasks/rf-dmc/rayscan_sensor.h"

namespace lemca::rfdmc {

inline constexpr int kEnclosureGroup = 3;

// dm_control's rewards.tolerance with bounds (lo, hi) and a gaussian sigmoid: 1 inside,
// value_at_margin^(d^2) outside, d = distance to the bounds / margin (margin > 0).
double ToleranceGaussian(double x, double lo, double hi, double margin, double value_at_margin);

// the same with dm_control's quadratic sigmoid: max(0, 1 - (1 - value_at_margin) d^2).
double ToleranceQuadratic(double x, double lo, double hi, double margin, double value_at_margin);

class RfDmcEnv : public mj::MujocoTaskEnv {
 public:
  // RayScan{quality, nrays, offset, history}; history is the engine's. Other types throw.
  std::unique_ptr<SensorReader> MakeSensor(const SensorSpec& spec) const override;

  // a RayScan reader with an explicit cast method (tests and benchmarks compare them).
  std::unique_ptr<RayScanReader> MakeRayScan(const RayScanGrade& grade, int nrays, double offset,
                                             RayMethod method) const;

  const mj::SceneCaster& caster() const { return caster_; }
  int rangefinder_site() const { return site_; }

 protected:
  RfDmcEnv(std::string name, const std::filesystem::path& task_dir, int frame_skip,
           mj::AfterStep after = mj::AfterStep::kStep1);

  // a joint's qpos / qvel address by name (checked at construction).
  int QposAdr(const char* joint) const;
  int DofAdr(const char* joint) const;

 private:
  int site_;
  mj::SceneCaster caster_;
};

}  // namespace lemca::rfdmc
