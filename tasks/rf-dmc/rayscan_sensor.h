// The RayScan rangefinder's runtime (paper appendix RF-DMC, "Rangefinder Sensor Model"):
// n equiangular rays from the task's rangefinder site, rigidly attached to it, in the site's
// x-z plane (the task plane). Ray k points at angle phi_k = offset + 2 pi k / n from the site's
// +x axis towards its +z axis. Each ray's true range z* is the distance to the nearest surface:
// the enclosure (the scene's walls, floor and ceiling) or any body but the one the site rides
// on, as MuJoCo's rangefinder sensor sees them (z_max when nothing is hit, which the enclosure
// rules out), and the reading is drawn from
// the grade's beam mixture (tasks/rf-dmc/rayscan_grades.h):
//   with c_hit   z ~ N(z*, sigma_hit^2) truncated to [z_min, z_max]  (rejection sampling)
//   with c_max   z = z_max                                            (detection failure)
//   with c_rand  z ~ U(z_min, z_max)                                  (spurious return)
// (c_short = 0 for every grade), quantised to z_res and normalised by z_max into [0, 1].
// Draws per ray, in order: one uniform picks the component, then the component's draws.
// History stacking is the engine's (engine/sim/mode_observation.h).
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "engine/core/rng.h"
#include "engine/sim/mujoco/mujoco_env.h"
#include "engine/sim/mujoco/ray_cast.h"
#include "engine/sim/task_env.h"
#include "tasks/rf-dmc/rayscan_grades.h"

namespace lemca::rfdmc {

inline constexpr int kMaxRays = 360;

// how true ranges are cast: analytically where the scene allows it, else mj_ray.
enum class RayMethod { kAuto, kAnalytic, kMujoco };

// One reading of the beam model for true range `z_true` (m); returns the normalised value.
double SampleBeam(const RayScanGrade& grade, double z_true, Rng* rng);

class RayScanReader : public SensorReader {
 public:
  // `env` and `caster` outlive the reader; `site` is the rangefinder site's id.
  RayScanReader(const mj::MujocoTaskEnv& env, const mj::SceneCaster& caster, int site,
                const RayScanGrade& grade, int nrays, double offset, RayMethod method);

  int width() const override { return static_cast<int>(local_.size()); }
  void Read(const EnvInstance& env, Rng* rng, float* out) const override;  // (nrays)

  // true ranges (m) of every ray, without noise: the input of the beam model.
  void TrueRanges(const mj::MujocoInstance& env, double* ranges) const;  // (nrays)

 private:
  void Ranges(const mjData* d, double* ranges) const;  // (nrays) m, z_max on a miss

  const mj::MujocoTaskEnv& env_;
  const mj::SceneCaster& caster_;
  int site_;
  RayScanGrade grade_;
  bool analytic_;
  std::vector<std::array<double, 2>> local_;  // (nrays) cos, sin of phi_k in the site frame
};

}  // namespace lemca::rfdmc
