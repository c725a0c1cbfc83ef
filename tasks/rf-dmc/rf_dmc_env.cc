#include "tasks/rf-dmc/rf_dmc_env.h"

#include <cmath>
#include <string>

#include "engine/core/check.h"
#include "tasks/rf-dmc/rayscan_info.h"

namespace lemca::rfdmc {
namespace {

// distance outside [lo, hi] in margins.
double Outside(double x, double lo, double hi, double margin) {
  if (x < lo) return (lo - x) / margin;
  if (x > hi) return (x - hi) / margin;
  return 0.0;
}

}  // namespace

double ToleranceGaussian(double x, double lo, double hi, double margin, double value_at_margin) {
  const double d = Outside(x, lo, hi, margin);
  return d == 0.0 ? 1.0 : std::pow(value_at_margin, d * d);
}

double ToleranceQuadratic(double x, double lo, double hi, double margin, double value_at_margin) {
  const double d = Outside(x, lo, hi, margin);
  return d == 0.0 ? 1.0 : std::max(0.0, 1.0 - (1.0 - value_at_margin) * d * d);
}

RfDmcEnv::RfDmcEnv(std::string name, const std::filesystem::path& task_dir, int frame_skip,
                   mj::AfterStep after)
    : MujocoTaskEnv(std::move(name), task_dir / "model.xml", frame_skip, after),
      site_(compiled().Id(mjOBJ_SITE, "rangefinder")),
      caster_(model(), model()->site_bodyid[site_]) {
  // the enclosure closes every direction, so every ray returns a finite range.
  int walls = 0;
  for (int g = 0; g < model()->ngeom; ++g) walls += model()->geom_group[g] == kEnclosureGroup;
  if (walls == 0) {
    throw Error(compiled().path() + ": no enclosure: the rangefinder needs walls in geom group " +
                std::to_string(kEnclosureGroup));
  }
}

int RfDmcEnv::QposAdr(const char* joint) const {
  return model()->jnt_qposadr[compiled().Id(mjOBJ_JOINT, joint)];
}

int RfDmcEnv::DofAdr(const char* joint) const {
  return model()->jnt_dofadr[compiled().Id(mjOBJ_JOINT, joint)];
}

std::unique_ptr<RayScanReader> RfDmcEnv::MakeRayScan(const RayScanGrade& grade, int nrays,
                                                     double offset, RayMethod method) const {
  return std::make_unique<RayScanReader>(*this, caster_, site_, grade, nrays, offset, method);
}

std::unique_ptr<SensorReader> RfDmcEnv::MakeSensor(const SensorSpec& spec) const {
  if (spec.type != "RayScan") {
    throw Error(std::string(name()) + " has no sensor type '" + spec.type + "' (known: RayScan)");
  }
  const auto quality = spec.strings.find("quality");
  const RayScanGrade* grade =
      quality == spec.strings.end() ? nullptr : FindRayScanGrade(quality->second);
  if (grade == nullptr) throw Error("RayScan: quality must be one of A, B, C, D, E, F");
  const auto nrays = spec.numbers.find("nrays");
  if (nrays == spec.numbers.end() || nrays->second < 1 || nrays->second > 360 ||
      std::fmod(360.0, nrays->second) != 0.0) {
    throw Error("RayScan: nrays must be a divisor of 360");
  }
  const auto offset = spec.numbers.find("offset");
  const double phi = offset == spec.numbers.end() ? 0.0 : offset->second;
  if (!std::isfinite(phi)) throw Error("RayScan: offset must be finite");
  return MakeRayScan(*grade, static_cast<int>(nrays->second), phi, RayMethod::kAuto);
}

}  // namespace lemca::rfdmc
