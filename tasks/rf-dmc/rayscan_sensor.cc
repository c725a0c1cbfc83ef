#include "tasks/rf-dmc/rayscan_sensor.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/core/check.h"

namespace lemca::rfdmc {

static_assert(kCShort == 0.0, "SampleBeam has no short-return component");

double SampleBeam(const RayScanGrade& grade, double z_true, Rng* rng) {
  const double u = rng->Uniform();
  double z;
  if (u < grade.c_hit) {
    // truncated gaussian by rejection; 64 failures in a row only happen far outside the range.
    z = std::clamp(z_true, kZMin, kZMax);
    for (int tries = 0; tries < 64; ++tries) {
      const double draw = rng->Normal(z_true, grade.sigma_hit);
      if (draw >= kZMin && draw <= kZMax) {
        z = draw;
        break;
      }
    }
  } else if (u < grade.c_hit + grade.c_max) {
    z = kZMax;
  } else {
    z = rng->Uniform(kZMin, kZMax);
  }
  return std::round(z / kZRes) * kZRes / kZMax;
}

RayScanReader::RayScanReader(const mj::MujocoTaskEnv& env, const mj::EnclosureCaster& caster,
                             int site, const RayScanGrade& grade, int nrays, double offset,
                             RayMethod method)
    : env_(env), caster_(caster), site_(site), grade_(grade) {
  LEMCA_CHECK(nrays >= 1, "RayScan needs at least one ray");
  if (method == RayMethod::kAnalytic && !caster.analytic()) {
    throw Error(env.compiled().path() +
                ": the enclosure has geoms the analytic cast cannot handle; use mj_ray");
  }
  analytic_ = method == RayMethod::kAnalytic || (method == RayMethod::kAuto && caster.analytic());
  for (int k = 0; k < nrays; ++k) {
    const double phi = offset + 2.0 * std::numbers::pi * k / nrays;
    local_.push_back({std::cos(phi), std::sin(phi)});
  }
}

double RayScanReader::Cast(const mjData* d, int k) const {
  const double* pnt = d->site_xpos + 3 * site_;
  const double* r = d->site_xmat + 9 * site_;  // row-major: world = R * local
  const double c = local_[k][0], s = local_[k][1];
  // the local direction (c, 0, s) in world coordinates: the site's x and z columns.
  const double vec[3] = {r[0] * c + r[2] * s, r[3] * c + r[5] * s, r[6] * c + r[8] * s};
  const double z =
      analytic_ ? caster_.CastAnalytic(pnt, vec) : caster_.CastMujoco(env_.model(), d, pnt, vec);
  return (z < 0.0 || z > kZMax) ? kZMax : z;
}

void RayScanReader::TrueRanges(const mj::MujocoInstance& env, double* ranges) const {
  for (int k = 0; k < width(); ++k) ranges[k] = Cast(env.data, k);
}

void RayScanReader::Read(const EnvInstance& env, Rng* rng, float* out) const {
  const mjData* d = static_cast<const mj::MujocoInstance&>(env).data;
  for (int k = 0; k < width(); ++k) {
    out[k] = static_cast<float>(SampleBeam(grade_, Cast(d, k), rng));
  }
}

}  // namespace lemca::rfdmc
