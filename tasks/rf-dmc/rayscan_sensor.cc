#include "tasks/rf-dmc/rayscan_sensor.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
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
  // z >= 0: rounding half up by truncation, cheaper than std::round's libm call; the min
  // keeps z_max's own level at exactly 1 (1e6 * 1e-6 rounds above it).
  const double level = static_cast<double>(static_cast<int64_t>(z * (1.0 / kZRes) + 0.5));
  return std::min(1.0, level * (kZRes / kZMax));
}

RayScanReader::RayScanReader(const mj::MujocoTaskEnv& env, const mj::SceneCaster& caster, int site,
                             const RayScanGrade& grade, int nrays, double offset, RayMethod method)
    : env_(env), caster_(caster), site_(site), grade_(grade) {
  LEMCA_CHECK(nrays >= 1 && nrays <= kMaxRays, "RayScan takes 1 to 360 rays");
  if (method == RayMethod::kAnalytic && !caster.analytic()) {
    throw Error(
        env.compiled().path() +
        ": the scene has geoms the analytic cast cannot handle (mesh or height field); use mj_ray");
  }
  analytic_ = method == RayMethod::kAnalytic || (method == RayMethod::kAuto && caster.analytic());
  for (int k = 0; k < nrays; ++k) {
    const double phi = offset + 2.0 * std::numbers::pi * k / nrays;
    local_.push_back({std::cos(phi), std::sin(phi)});
  }
}

void RayScanReader::Ranges(const mjData* d, double* ranges) const {
  const double* pnt = d->site_xpos + 3 * site_;
  const double* r = d->site_xmat + 9 * site_;  // row-major: world = R * local
  const int n = width();
  double vecs[3 * kMaxRays];
  for (int k = 0; k < n; ++k) {
    // the local direction (c, 0, s) in world coordinates: the site's x and z columns.
    const double c = local_[k][0], s = local_[k][1];
    vecs[3 * k] = r[0] * c + r[2] * s;
    vecs[3 * k + 1] = r[3] * c + r[5] * s;
    vecs[3 * k + 2] = r[6] * c + r[8] * s;
  }
  if (analytic_) {
    caster_.CastFan(d, pnt, vecs, n, ranges);
  } else {
    for (int k = 0; k < n; ++k) ranges[k] = caster_.CastMujoco(env_.model(), d, pnt, vecs + 3 * k);
  }
  for (int k = 0; k < n; ++k) {
    if (ranges[k] < 0.0 || ranges[k] > kZMax) ranges[k] = kZMax;  // nothing hit: max range
  }
}

void RayScanReader::TrueRanges(const mj::MujocoInstance& env, double* ranges) const {
  Ranges(env.data, ranges);
}

void RayScanReader::Read(const EnvInstance& env, Rng* rng, float* out) const {
  double ranges[kMaxRays];
  Ranges(static_cast<const mj::MujocoInstance&>(env).data, ranges);
  for (int k = 0; k < width(); ++k) out[k] = static_cast<float>(SampleBeam(grade_, ranges[k], rng));
}

}  // namespace lemca::rfdmc
