#include "tasks/point-to-disk/point_to_disk_info.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "engine/core/check.h"
#include "engine/core/spellcheck.h"
#include "tasks/task_params.h"

namespace lemca {
namespace p2d {

const std::vector<CostStructure>& CostStructures() {
  // name, c_gps_base, c_gps, c_rad_base, c_ang, c_dist (paper's cost-structure table).
  static const std::vector<CostStructure> structures = {
      {"CostlyGPS", 0.01, 0.01, 0.01, 0.01, 0.01},
      {"CheapGPS", 0.02, 0.01, 0.01, 0.05, 0.01},
  };
  return structures;
}

const CostStructure& GetCostStructure(std::string_view name) {
  std::vector<std::string> known;
  for (const CostStructure& cs : CostStructures()) {
    if (cs.name == name) return cs;
    known.emplace_back(cs.name);
  }
  throw Error("task point-to-disk: " + UnknownName("cost structure", name, known));
}

double Bits(double span, double sigma) {
  LEMCA_CHECK(sigma > 0.0, "bits(span, sigma) needs sigma > 0");
  return std::max(std::log2(span / sigma), 0.0);
}

double AngularQuantVariance(int sectors) {
  LEMCA_CHECK(sectors >= 2, "angular quantization needs at least 2 sectors");
  const double w = 2.0 * std::numbers::pi / sectors;  // rad, sector width
  const double mean_chord = std::sin(w / 2.0) / (w / 2.0);
  return -2.0 * std::log(mean_chord);
}

double RadialQuantVariance(const std::vector<double>& bands) {
  double variance = 0.0;
  double inner = 0.0;  // d_{i-1}
  for (size_t i = 0; i <= bands.size(); ++i) {
    const double outer = i < bands.size() ? bands[i] : kRMax;  // d_i, d_{n+1} = r_max
    const double width = outer - inner;
    const double mass = (outer * outer - inner * inner) / (kRMax * kRMax);
    variance += mass * width * width / 12.0;
    inner = outer;
  }
  return variance;
}

double GpsCost(const CostStructure& cs, double sigma_xy, int history) {
  return cs.gps_base + 2.0 * cs.gps * Bits(2.0 * kRMax, sigma_xy) + kCMem * std::log2(history);
}

double SectorRadarCost(const CostStructure& cs, int sectors, const std::vector<double>& bands,
                       double sigma_theta, double sigma_r, int history) {
  double cost = cs.radar_base + kCMem * std::log2(history);
  // angular channel: sector quantization plus bearing noise; one sector says nothing.
  if (sectors > 1) {
    const double sigma = std::sqrt(AngularQuantVariance(sectors) + sigma_theta * sigma_theta);
    cost += cs.ang * Bits(2.0 * std::numbers::pi, sigma);
  }
  // radial channel: band quantization plus range noise; no bands say nothing.
  if (!bands.empty()) {
    const double sigma = std::sqrt(RadialQuantVariance(bands) + sigma_r * sigma_r);
    cost += cs.dist * Bits(kRMax, sigma);
  }
  return cost;
}

}  // namespace p2d

PointToDiskInfo::PointToDiskInfo() {
  using Kind = ParamSpec::Kind;
  const double pi = std::numbers::pi;
  variables_ = {
      {"x", -1.5, 1.5, "position x (m); the disk is centred at the origin"},
      {"y", -1.5, 1.5, "position y (m)"},
      {"r", 0.0, 1.5, "distance to the origin, sqrt(x^2 + y^2) (m); inside the disk when r < 0.01"},
      {"theta", -pi, pi, "polar angle atan2(y, x) (rad)"},
  };
  const ParamSpec history =
      OptionalParam(Kind::kInt, "history", 1, p2d::kMaxHistory, 1,
                    "number of past readings stacked (filled with the first reading at reset)");

  // GPS{sigma_xy, history}: noisy cartesian position.
  SensorType gps;
  gps.type = "GPS";
  gps.doc = "noisy position (x, y) + N(0, sigma_xy^2 I_2)";
  gps.params = {
      RequiredParam(Kind::kReal, "sigma_xy", 1e-6, 0.5,
                    "position noise std (m); > 0 because bits(4, 0) is infinite"),
      history,
  };

  // SectorRadar{sectors, offset, bands, sigma_theta, sigma_r, history}: discretized polar reading.
  SensorType radar;
  radar.type = "SectorRadar";
  radar.doc =
      "one-hot of the active radial band (absent when bands = []) followed by the unit vector "
      "(cos, sin) of the active sector's centre angle";
  radar.params = {
      RequiredParam(Kind::kInt, "sectors", 1, 360, "number of equiangular sectors s"),
      OptionalParam(Kind::kReal, "offset", -pi, pi, 0.0, "angular offset of the sectors (rad)"),
      OptionalList("bands", 0.0, 1.0, {},
                   "radial band edges d_1 < d_2 < ... (m), each in (0, 1]; len(bands) + 1 bands"),
      OptionalParam(Kind::kReal, "sigma_theta", 0.0, 0.8, 0.0,
                    "bearing noise std before quantization (rad)"),
      OptionalParam(Kind::kReal, "sigma_r", 0.0, 0.1, 0.0,
                    "range noise std before quantization (m)"),
      history,
  };
  sensors_ = {gps, radar};
}

std::vector<std::string> PointToDiskInfo::cost_structures() const {
  std::vector<std::string> names;
  for (const p2d::CostStructure& cs : p2d::CostStructures()) names.emplace_back(cs.name);
  return names;
}

std::string PointToDiskInfo::CheckSensor(const SensorSpec& sensor) const {
  if (sensor.type != "SectorRadar") return "";
  const SensorType& type = FindSensorType(sensors_, sensor, name());
  const std::vector<double>& bands = ListParam(type, sensor, "bands");
  if (static_cast<int>(bands.size()) > p2d::kMaxBands) {
    return fmt::format("bands has {} edges; at most {} are allowed", bands.size(), p2d::kMaxBands);
  }
  for (size_t i = 0; i < bands.size(); ++i) {
    if (!(bands[i] > 0.0 && bands[i] <= 1.0)) {
      return fmt::format("bands[{}] = {} must be in (0, 1]", i, bands[i]);
    }
    if (i > 0 && !(bands[i] > bands[i - 1])) {
      return fmt::format(
          "bands must be strictly increasing: bands[{}] = {} <= "
          "bands[{}] = {}",
          i, bands[i], i - 1, bands[i - 1]);
    }
  }
  return "";
}

int PointToDiskInfo::ReadingWidth(const SensorSpec& sensor) const {
  const SensorType& type = FindSensorType(sensors_, sensor, name());
  if (type.type == "GPS") return 2;
  // band one-hot (len(bands) + 1 entries, none without bands) + (cos, sin) of the sector.
  const size_t bands = ListParam(type, sensor, "bands").size();
  return (bands > 0 ? static_cast<int>(bands) + 1 : 0) + 2;
}

double PointToDiskInfo::SensorCost(const SensorSpec& sensor, const p2d::CostStructure& cs) const {
  const SensorType& type = FindSensorType(sensors_, sensor, name());
  const int history = static_cast<int>(NumberParam(type, sensor, "history"));
  if (type.type == "GPS") return p2d::GpsCost(cs, NumberParam(type, sensor, "sigma_xy"), history);
  return p2d::SectorRadarCost(
      cs, static_cast<int>(NumberParam(type, sensor, "sectors")), ListParam(type, sensor, "bands"),
      NumberParam(type, sensor, "sigma_theta"), NumberParam(type, sensor, "sigma_r"), history);
}

double PointToDiskInfo::ModeCost(const Mode& mode, std::string_view cost_structure) const {
  const p2d::CostStructure& cs = p2d::GetCostStructure(cost_structure);
  double cost = 0.0;  // a blind mode costs nothing
  for (const SensorSpec& sensor : mode.sensors) cost += SensorCost(sensor, cs);
  if (!std::isfinite(cost)) {
    throw Error("mode '" + mode.name + "' has a non-finite cost; check its sensor parameters");
  }
  return cost;
}

std::string PointToDiskInfo::CostModelText(std::string_view cost_structure) const {
  const p2d::CostStructure& cs = p2d::GetCostStructure(cost_structure);
  std::string text = fmt::format(
      "Cost model of point-to-disk, cost structure {name}.\n"
      "Each control step, the active mode pays the sum of its sensors' per-step costs; a mode\n"
      "with no sensors (blind) pays 0. A design's resource cost R is the expected per-step cost\n"
      "of the modes it visits (reported per step and summed per episode of 500 steps).\n"
      "A sensor is priced by the bits it resolves about the position:\n"
      "  bits(span, sigma) = max(log2(span / sigma), 0)\n"
      "  GPS:         C = c_gps_base + 2 * c_gps * bits(2 * r_max, sigma_xy) + c_mem * "
      "log2(history)\n"
      "  SectorRadar: C = c_rad_base + c_ang * bits(2 * pi, s_theta) + c_dist * bits(r_max, s_r)\n"
      "                   + c_mem * log2(history)\n"
      "Quantization is turned into an equivalent variance and added to the measurement noise:\n"
      "  angular: sector width w = 2 * pi / sectors, mean chord R = sin(w / 2) / (w / 2),\n"
      "           s_theta = sqrt(-2 * ln(R) + sigma_theta^2); with sectors = 1 the angular term\n"
      "           is dropped (one sector says nothing about the angle).\n"
      "  radial:  band edges 0 = d_0 < d_1 < ... < d_n < d_(n+1) = r_max (d_1..d_n = bands);\n"
      "           band i has width w_i = d_i - d_(i-1) and prior mass\n"
      "           p_i = (d_i^2 - d_(i-1)^2) / r_max^2 (uniform position on the disk);\n"
      "           s_r = sqrt(sum_i p_i * w_i^2 / 12 + sigma_r^2); with bands = [] the radial term\n"
      "           is dropped.\n"
      "History costs only storage: c_mem * log2(history), never a re-acquisition.\n"
      "Coefficients ({name}): r_max = {r_max:g}, c_mem = {mem:g}, c_gps_base = {gps_base:g}, "
      "c_gps = {gps:g},\n"
      "  c_rad_base = {rad_base:g}, c_ang = {ang:g}, c_dist = {dist:g}.\n",
      fmt::arg("name", cs.name), fmt::arg("r_max", p2d::kRMax), fmt::arg("mem", p2d::kCMem),
      fmt::arg("gps_base", cs.gps_base), fmt::arg("gps", cs.gps),
      fmt::arg("rad_base", cs.radar_base), fmt::arg("ang", cs.ang), fmt::arg("dist", cs.dist));

  // a few representative per-step costs, computed by the formulas above.
  text += fmt::format("Examples ({}):\n", cs.name);
  const auto example = [&](const std::string& label, double cost) {
    text += fmt::format("  {:<58} {:.4f}\n", label, cost);
  };
  example("GPS{sigma_xy: 1e-6}", p2d::GpsCost(cs, 1e-6, 1));
  example("GPS{sigma_xy: 0.01}", p2d::GpsCost(cs, 0.01, 1));
  example("GPS{sigma_xy: 0.05, history: 5}", p2d::GpsCost(cs, 0.05, 5));
  example("SectorRadar{sectors: 1}", p2d::SectorRadarCost(cs, 1, {}, 0, 0, 1));
  example("SectorRadar{sectors: 3, sigma_theta: 0.8}", p2d::SectorRadarCost(cs, 3, {}, 0.8, 0, 1));
  example("SectorRadar{sectors: 8}", p2d::SectorRadarCost(cs, 8, {}, 0, 0, 1));
  example("SectorRadar{sectors: 8, bands: [0.05, 0.2, 0.5]}",
          p2d::SectorRadarCost(cs, 8, {0.05, 0.2, 0.5}, 0, 0, 1));
  example("SectorRadar{sectors: 360}", p2d::SectorRadarCost(cs, 360, {}, 0, 0, 1));
  example("blind mode (sensors: [])", 0.0);
  return text;
}

}  // namespace lemca
