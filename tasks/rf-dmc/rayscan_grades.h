// The RayScan rangefinder's quality grades A (cleanest) .. F (noisiest): the beam-model mixture
// of Thrun et al. as parameterised in the paper's grade table (appendix RF-DMC, "Rangefinder
// Sensor Model"). Read by the cost model (rel_cost) and by the runtime sensor (the mixture).
#pragma once

#include <array>
#include <string_view>

namespace lemca::rfdmc {

// Shared by every grade.
inline constexpr double kZMin = 0.0;    // m, lower end of the operating range
inline constexpr double kZMax = 10.0;   // m, max range; readings are normalized by it
inline constexpr double kZRes = 1e-5;   // m, quantization step of a reading
inline constexpr double kCShort = 0.0;  // weight of unexpected short returns (all grades)

// One grade: p(z | z*) = c_hit N_[z_min, z_max](z*, sigma_hit^2) + c_max delta(z_max)
//                      + c_rand U(z_min, z_max)   (c_hit + c_max + c_rand = 1).
struct RayScanGrade {
  char name;
  double c_hit;      // measurement noise around the true range
  double c_max;      // detection failure: reads z_max
  double c_rand;     // spurious uniform return
  double sigma_hit;  // m, std of the hit component
  double snr_db;     // 90th-percentile SNR over [z_min, z_max]
  double rel_cost;   // per-ray energy E(q), normalized to grade F
};

inline constexpr std::array<RayScanGrade, 6> kRayScanGrades = {{
    {'A', 0.995, 0.003, 0.002, 1e-5, 32.0, 22.61},
    {'B', 0.990, 0.005, 0.005, 8e-4, 28.1, 15.39},
    {'C', 0.970, 0.010, 0.020, 1e-3, 22.2, 7.62},
    {'D', 0.950, 0.010, 0.040, 1e-2, 19.4, 5.08},
    {'E', 0.850, 0.050, 0.100, 5e-2, 15.2, 2.44},
    {'F', 0.650, 0.100, 0.250, 1e-1, 11.3, 1.00},
}};

// The grade called `quality` ("A" .. "F"), or nullptr.
inline const RayScanGrade* FindRayScanGrade(std::string_view quality) {
  if (quality.size() != 1) return nullptr;
  for (const RayScanGrade& grade : kRayScanGrades) {
    if (grade.name == quality[0]) return &grade;
  }
  return nullptr;
}

}  // namespace lemca::rfdmc
