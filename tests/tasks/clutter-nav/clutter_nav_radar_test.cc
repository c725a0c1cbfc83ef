// clutter-nav Radar (tasks/clutter-nav/clutter_nav_radar.h): detection probability, noise
// scale, occlusion, fov, radial velocity, false blips (statistics over thousands of scans),
// the predicate variables of a reading, and the reading width the static side declares.
#include "tasks/clutter-nav/clutter_nav_radar.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "engine/core/check.h"
#include "tasks/clutter-nav/clutter_nav_info.h"
#include "tests/tasks/spec_builders.h"

using namespace lemca::nav;

namespace {

constexpr double kPi = std::numbers::pi;

// a robot at the origin facing +x, with the given obstacles.
NavInstance World(std::vector<Obstacle> obstacles) {
  NavInstance s;
  s.obstacles = std::move(obstacles);
  s.goal_x = 10;
  return s;
}

// the detection in the bin straight ahead (bin 29 or 30 of a 60-degree fov, by rounding) when
// its range is within `tol` of r: the obstacle there, or rarely a blip in that bin.
struct Hit {
  bool found = false;
  float r = 0, az = 0, size = 0, v = 0;
};
Hit Find(const std::vector<float>& out, double r, double tol) {
  for (size_t b : {29, 30}) {
    if (out[4 * b] > 0 && std::abs(out[4 * b] - r) < tol) {
      return {true, out[4 * b], out[4 * b + 1], out[4 * b + 2], out[4 * b + 3]};
    }
  }
  return {};
}

}  // namespace

TEST_CASE("radar detection probability is p_fp^(1/(1+P)) with P = (R0/r)^4",
          "[tasks][nav][radar]") {
  CHECK(DetectProbability(2.0, 2.0) == Approx(std::sqrt(kPFalsePositive)));
  CHECK(DetectProbability(10.0, 5.0) == Approx(std::pow(kPFalsePositive, 1.0 / 17)));
  CHECK(DetectProbability(2.0, 1e3) == Approx(kPFalsePositive).epsilon(1e-6));
  CHECK(DetectProbability(50.0, 0.5) > 0.999999);
  // measured over scans: an obstacle at 2 m ahead, R0 = 2 (p = 0.316), then R0 = 4 (0.87).
  for (double r0 : {2.0, 4.0}) {
    const NavInstance s = World({Obstacle{2.0, 0.0, 0.3}});
    const RadarConfig radar{r0, 10.0, kPi / 3};
    std::vector<float> out(4 * radar.bins());
    lemca::Rng rng(1, static_cast<uint64_t>(r0));
    const int n = 4000;
    int hits = 0;
    for (int k = 0; k < n; ++k) {
      Scan(s, radar, &rng, out.data());
      hits += Find(out, 2.0, 5 * kSigmaRange * 4 / r0).found ? 1 : 0;
    }
    const double p = DetectProbability(r0, 2.0), sd = std::sqrt(p * (1 - p) / n);
    CHECK(double(hits) / n == Approx(p).margin(4 * sd + 0.005));
  }
}

TEST_CASE("radar noise grows as sigma_hat r^2 / R0", "[tasks][nav][radar]") {
  // a moving obstacle 4 m ahead closing at 1 m/s, R0 = 8: sigma scale 16 / 8 = 2.
  Obstacle o{4.0, 0.0, 0.8};
  o.dynamic = true;
  o.vx = -1.0;
  const NavInstance s = World({o});
  const RadarConfig radar{8.0, 10.0, kPi / 3};
  std::vector<float> out(4 * radar.bins());
  lemca::Rng rng(2);
  double n = 0, sr = 0, srr = 0, sa = 0, saa = 0, ss = 0, sss = 0, sv = 0, svv = 0;
  for (int k = 0; k < 4000; ++k) {
    Scan(s, radar, &rng, out.data());
    const Hit h = Find(out, 4.0, 2.0);
    if (!h.found) continue;
    n += 1;
    sr += h.r;
    srr += h.r * h.r;
    sa += h.az;
    saa += h.az * h.az;
    ss += h.size;
    sss += h.size * h.size;
    sv += h.v;
    svv += h.v * h.v;
  }
  REQUIRE(n > 3000);
  const auto sd = [&](double s1, double s2) { return std::sqrt(s2 / n - (s1 / n) * (s1 / n)); };
  CHECK(sr / n == Approx(4.0).margin(0.05));
  CHECK(sd(sr, srr) == Approx(kSigmaRange * 2).epsilon(0.1));
  CHECK(sd(sa, saa) == Approx(kSigmaBearing * 2).epsilon(0.1));
  CHECK(ss / n == Approx(0.8).margin(0.02));
  CHECK(sd(ss, sss) == Approx(kSigmaSize * 2).epsilon(0.1));
  CHECK(sv / n == Approx(-1.0).margin(0.05));  // radial velocity: approaching reads negative
  CHECK(sd(sv, svv) == Approx(kSigmaVelocity * 2).epsilon(0.1));
}

TEST_CASE("radar keeps the nearest obstacle per bin and respects occlusion and fov",
          "[tasks][nav][radar]") {
  // near disk 3 m ahead (radius 1) hides a small one 6 m behind it; one behind the robot is
  // outside a 60-degree fov but seen by a full circle; one 12 m out is beyond max_range.
  const NavInstance s = World({Obstacle{3.0, 0.0, 1.0}, Obstacle{6.0, 0.1, 0.4},
                               Obstacle{-4.0, 0.0, 0.5}, Obstacle{0.0, 12.0, 0.5}});
  for (double fov : {kPi / 3, 2 * kPi}) {
    const RadarConfig radar{50.0, 10.0, fov};
    std::vector<float> out(4 * radar.bins());
    lemca::Rng rng(3);
    int near = 0, hidden = 0, behind = 0, far = 0;
    for (int k = 0; k < 500; ++k) {
      Scan(s, radar, &rng, out.data());
      for (int b = 0; b < radar.bins(); ++b) {
        const float r = out[4 * b], az = out[4 * b + 1];
        if (r <= 0) continue;
        // range noise sd: 0.036 m at 3 m, 0.064 m at 4 m, 0.144 m at 6 m.
        if (std::abs(r - 3.0) < 0.3 && std::abs(az) < 0.05) ++near;
        if (std::abs(r - 6.0) < 0.6 && std::abs(az - 0.1 / 6) < 0.03) ++hidden;
        if (std::abs(r - 4.0) < 0.3 && std::abs(std::abs(az) - kPi) < 0.05) ++behind;
        if (std::abs(az - kPi / 2) < 0.05 && r > 9.9) ++far;
      }
    }
    // a nearer blip in the same bin displaces a detection now and then (0.5 % of scans).
    CHECK(near >= 490);
    CHECK(hidden <= 12);  // only a blip could land there (about 4 expected)
    if (fov < kPi) CHECK(behind == 0);
    if (fov > kPi) CHECK(behind >= 490);
    CHECK(far <= 2);
  }
  // without the near disk the small one is seen in (almost) every scan.
  const NavInstance open = World({Obstacle{6.0, 0.1, 0.4}});
  const RadarConfig radar{50.0, 10.0, kPi / 3};
  std::vector<float> out(4 * radar.bins());
  lemca::Rng rng(5);
  int seen = 0;
  for (int k = 0; k < 500; ++k) {
    Scan(open, radar, &rng, out.data());
    seen += Find(out, 6.0, 0.6).found ? 1 : 0;
  }
  CHECK(seen >= 490);
}

TEST_CASE("radar false blips arrive at Poisson(1) per scan", "[tasks][nav][radar]") {
  const NavInstance s = World({});
  const RadarConfig radar{8.0, 10.0, 2 * kPi};
  std::vector<float> out(4 * radar.bins());
  lemca::Rng rng(4);
  const int n = 4000;
  double sum = 0, sq = 0, zero = 0;
  for (int k = 0; k < n; ++k) {
    Scan(s, radar, &rng, out.data());
    const ScanSummary summary = SummarizeReading(out.data(), radar.bins(), radar.max_range);
    sum += summary.n_detections;
    sq += summary.n_detections * summary.n_detections;
    zero += summary.n_detections == 0 ? 1 : 0;
  }
  CHECK(sum / n == Approx(kBlipRate).margin(0.06));
  CHECK(sq / n - (sum / n) * (sum / n) == Approx(kBlipRate).margin(0.1));
  CHECK(zero / n == Approx(std::exp(-kBlipRate)).margin(0.03));
}

TEST_CASE("a reading's predicate variables", "[tasks][nav][radar]") {
  const RadarConfig radar{8.0, 12.0, kPi / 3};
  std::vector<float> out(4 * radar.bins(), 0.0f);
  double vars[6];
  DetectionVariables(out.data(), radar, 7.0, -0.5, vars);
  CHECK(vars[0] == 12.0);  // nothing detected: the mode's max_range
  CHECK(vars[1] == 0);
  CHECK(vars[2] == 0);
  CHECK(vars[3] == 0);
  CHECK(vars[4] == 7.0);
  CHECK(vars[5] == -0.5);
  const float a[4] = {5.0f, 0.3f, 1.0f, 0.5f}, b[4] = {2.5f, -0.2f, 0.4f, -2.0f};
  std::copy(a, a + 4, &out[4 * 10]);
  std::copy(b, b + 4, &out[4 * 40]);
  DetectionVariables(out.data(), radar, 7.0, -0.5, vars);
  CHECK(vars[0] == 2.5);
  CHECK(vars[1] == 2);
  CHECK(vars[2] == Approx(-0.2));
  CHECK(vars[3] == 2.0);  // closing speed = -v_r
}

TEST_CASE("radar widths match the static side's ReadingWidth", "[tasks][nav][radar]") {
  const lemca::ClutterNavInfo info;
  const ClutterNavEnv task;
  for (double fov : {kPi / 3, 1.0, 2.0944, kPi, 2 * kPi}) {
    const lemca::SensorSpec spec =
        lemca::testing::Sensor("Radar", {{"R0", 8}, {"max_range", 10}, {"fov", fov}});
    CHECK(task.MakeSensor(spec)->width() == info.ReadingWidth(spec));
  }
  CHECK_THROWS_WITH(task.MakeSensor(lemca::testing::Sensor("Radar", {{"R0", 8}, {"fov", 1}})),
                    Catch::Contains("'max_range' is required"));
}
