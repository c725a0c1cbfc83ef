// point-to-disk runtime: dynamics, privileged state, sensors, and the runtime registry.
#include "tasks/point-to-disk/point_to_disk_env.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "engine/core/check.h"
#include "tasks/point-to-disk/point_to_disk_sensors.h"
#include "tasks/task_registry.h"

namespace lemca {
namespace {

constexpr double kPi = std::numbers::pi;

SensorSpec Radar(int sectors, std::vector<double> bands = {}, double offset = 0.0,
                 double sigma_theta = 0.0, double sigma_r = 0.0) {
  SensorSpec s;
  s.type = "SectorRadar";
  s.numbers = {{"sectors", sectors},
               {"offset", offset},
               {"sigma_theta", sigma_theta},
               {"sigma_r", sigma_r},
               {"history", 1}};
  s.lists["bands"] = std::move(bands);
  return s;
}

SensorSpec Gps(double sigma) {
  SensorSpec s;
  s.type = "GPS";
  s.numbers = {{"sigma_xy", sigma}, {"history", 1}};
  return s;
}

p2d::PointInstance At(double x, double y) {
  p2d::PointInstance p;
  p.x = x;
  p.y = y;
  return p;
}

TEST_CASE("p2d reset lies on the unit circle with matching privileged state and variables") {
  p2d::PointToDiskEnv env;
  auto inst = env.NewInstance();
  Rng rng(7, 1);
  for (int k = 0; k < 100; ++k) {
    env.Reset(inst.get(), &rng, true);
    double vars[4];
    float priv[3];
    env.Variables(*inst, vars);
    env.Privileged(*inst, priv);
    CHECK(std::hypot(vars[0], vars[1]) == Approx(1.0).margin(1e-12));
    CHECK(vars[2] == Approx(1.0).margin(1e-12));
    CHECK(vars[3] == Approx(std::atan2(vars[1], vars[0])));
    CHECK(priv[0] == Approx(1.0f));
    CHECK(priv[1] == Approx(std::cos(vars[3])).margin(1e-6));
    CHECK(priv[2] == Approx(std::sin(vars[3])).margin(1e-6));
  }
}

TEST_CASE("p2d zero action never moves the point") {
  p2d::PointToDiskEnv env;
  auto inst = env.NewInstance();
  Rng rng(3, 0);
  env.Reset(inst.get(), &rng, true);
  const auto start = static_cast<const p2d::PointInstance&>(*inst);
  const float zero[2] = {0.0f, 0.0f};
  for (int t = 0; t < 500; ++t) CHECK(env.Step(inst.get(), zero, &rng).reward == 0.0);
  const auto& end = static_cast<const p2d::PointInstance&>(*inst);
  CHECK(end.x == start.x);
  CHECK(end.y == start.y);
}

TEST_CASE("p2d realised velocity stays in the ball of radius 0.25 |u| around u") {
  p2d::PointToDiskEnv env;
  auto inst = env.NewInstance();
  Rng rng(11, 0), actions(11, 1);
  env.Reset(inst.get(), &rng, true);
  double max_ratio = 0.0;
  for (int t = 0; t < 20000; ++t) {
    auto& p = static_cast<p2d::PointInstance&>(*inst);
    const double x0 = p.x, y0 = p.y;
    const float u[2] = {static_cast<float>(actions.Uniform(-1, 1)),
                        static_cast<float>(actions.Uniform(-1, 1))};
    env.Step(inst.get(), u, &rng);
    const double vx = (p.x - x0) / p2d::kDt, vy = (p.y - y0) / p2d::kDt;
    const double dev = std::hypot(vx - u[0], vy - u[1]);
    const double ratio = dev / std::hypot(u[0], u[1]);
    REQUIRE(dev <= 0.25 * std::hypot(u[0], u[1]) + 1e-9);
    max_ratio = std::max(max_ratio, ratio);
    p.x = x0;  // keep the point near the unit circle so rounding stays small
    p.y = y0;
  }
  // the ball is filled, not just its centre: some draws come close to the rim.
  CHECK(max_ratio > 0.24);
}

TEST_CASE("p2d reward is 1 exactly when the next position is inside the disk") {
  p2d::PointToDiskEnv env;
  Rng rng(5, 0);
  auto p = At(0.02, 0.0);
  const float left[2] = {-0.5f, 0.0f};  // 0.01 per step (up to 0.0025 noise)
  CHECK(env.Step(&p, left, &rng).reward == (std::hypot(p.x, p.y) < 0.01 ? 1.0 : 0.0));
  auto q = At(0.004, 0.0);
  const float zero[2] = {0.0f, 0.0f};
  CHECK(env.Step(&q, zero, &rng).reward == 1.0);
  CHECK_FALSE(env.Step(&q, zero, &rng).terminated);
}

TEST_CASE("sector index and centroid for known angles") {
  CHECK(p2d::SectorIndex(0.1, 0.0, 4) == 0);
  CHECK(p2d::SectorIndex(kPi / 2 + 0.1, 0.0, 4) == 1);
  CHECK(p2d::SectorIndex(kPi - 0.1, 0.0, 4) == 1);
  CHECK(p2d::SectorIndex(-0.1, 0.0, 4) == 3);  // wraps into [0, 2π)
  CHECK(p2d::SectorIndex(-kPi / 2 - 0.1, 0.0, 4) == 2);
  CHECK(p2d::SectorIndex(4 * kPi + 0.1, 0.0, 4) == 0);
  CHECK(p2d::SectorIndex(0.1, 0.2, 4) == 3);  // offset shifts the grid
  CHECK(p2d::SectorIndex(2.0, 0.0, 1) == 0);
  CHECK(p2d::SectorIndex(-1e-17, 0.0, 3) == 0);  // rounding at 2π stays in range
  CHECK(p2d::SectorIndex(0.5 * kPi / 180 + 359 * kPi / 180, 0.0, 360) == 359);
  CHECK(p2d::SectorCentroid(0, 0.0, 4) == Approx(kPi / 4));
  CHECK(p2d::SectorCentroid(3, 0.0, 4) == Approx(7 * kPi / 4));
  CHECK(p2d::SectorCentroid(1, 0.3, 3) == Approx(0.3 + kPi));

  // reader output: cos, sin of the centroid of the sector holding the point.
  p2d::PointToDiskEnv env;
  auto reader = env.MakeSensor(Radar(4));
  REQUIRE(reader->width() == 2);
  Rng rng(1, 0);
  float out[2];
  const auto p = At(std::cos(2.0), std::sin(2.0));  // θ = 2.0 rad: sector 1, centroid 3π/4
  reader->Read(p, &rng, out);
  CHECK(out[0] == Approx(std::cos(3 * kPi / 4)));
  CHECK(out[1] == Approx(std::sin(3 * kPi / 4)));
  auto three = env.MakeSensor(Radar(3, {}, 0.5));
  const auto q = At(std::cos(0.4), std::sin(0.4));  // θ - φ = -0.1 → sector 2
  three->Read(q, &rng, out);
  CHECK(out[0] == Approx(std::cos(0.5 + 2.5 * 2 * kPi / 3)));
  CHECK(out[1] == Approx(std::sin(0.5 + 2.5 * 2 * kPi / 3)));
}

TEST_CASE("sector radar band one-hot over len(bands)+1 bands") {
  const std::vector<double> bands = {0.05, 0.2, 0.5};
  CHECK(p2d::BandIndex(0.01, bands) == 0);
  CHECK(p2d::BandIndex(0.05, bands) == 1);  // a threshold belongs to the outer band
  CHECK(p2d::BandIndex(0.3, bands) == 2);
  CHECK(p2d::BandIndex(0.9, bands) == 3);
  CHECK(p2d::BandIndex(-0.02, bands) == 0);  // noisy negative range

  p2d::PointToDiskEnv env;
  auto reader = env.MakeSensor(Radar(8, bands));
  REQUIRE(reader->width() == 6);
  Rng rng(2, 0);
  float out[6];
  reader->Read(At(-0.01, 0.3), &rng, out);  // band 2, θ just past π/2: sector 2 of 8
  CHECK(std::vector<float>(out, out + 4) == std::vector<float>{0, 0, 1, 0});
  CHECK(out[4] == Approx(std::cos(5 * kPi / 8)));
  CHECK(out[5] == Approx(std::sin(5 * kPi / 8)));
}

TEST_CASE("sensor noise statistics are roughly right") {
  p2d::PointToDiskEnv env;
  Rng rng(9, 0);
  const auto p = At(0.3, -0.4);
  const int n = 4000;

  // gps: mean at the position, per-axis std sigma_xy.
  auto gps = env.MakeSensor(Gps(0.1));
  double sx = 0, sy = 0, sxx = 0, syy = 0;
  for (int k = 0; k < n; ++k) {
    float out[2];
    gps->Read(p, &rng, out);
    sx += out[0];
    sy += out[1];
    sxx += (out[0] - 0.3) * (out[0] - 0.3);
    syy += (out[1] + 0.4) * (out[1] + 0.4);
  }
  CHECK(sx / n == Approx(0.3).margin(0.01));
  CHECK(sy / n == Approx(-0.4).margin(0.01));
  CHECK(std::sqrt(sxx / n) == Approx(0.1).epsilon(0.1));
  CHECK(std::sqrt(syy / n) == Approx(0.1).epsilon(0.1));

  // radar range noise: r = 0.5 on the threshold 0.5, so half the readings fall outside.
  auto radar = env.MakeSensor(Radar(1, {0.5}, 0.0, 0.0, 0.05));
  int outer = 0;
  for (int k = 0; k < n; ++k) {
    float out[4];
    radar->Read(p, &rng, out);
    outer += out[1] == 1.0f;
    REQUIRE(out[0] + out[1] == 1.0f);
  }
  CHECK(outer / double(n) == Approx(0.5).margin(0.05));

  // radar bearing noise 0.2 rad at 0.1 rad from a sector edge: P(cross) = Φ(-0.5) ≈ 0.31.
  auto bearing = env.MakeSensor(Radar(4, {}, 0.0, 0.2, 0.0));
  const auto q = At(std::cos(kPi / 2 - 0.1), std::sin(kPi / 2 - 0.1));
  int crossed = 0;
  for (int k = 0; k < n; ++k) {
    float out[2];
    bearing->Read(q, &rng, out);
    crossed += out[0] < 0.0f;  // sector 1 has centroid 3π/4 (cos < 0)
  }
  CHECK(crossed / double(n) == Approx(0.3085).margin(0.04));

  // noiseless sensors draw nothing and read exactly.
  Rng a(1, 1), b(1, 1);
  float out[2];
  env.MakeSensor(Gps(0.0))->Read(p, &a, out);
  CHECK(out[0] == 0.3f);
  CHECK(a.NextU64() == b.NextU64());
}

TEST_CASE("p2d reader widths match the static side's ReadingWidth") {
  p2d::PointToDiskEnv env;
  const TaskInfo& info = GetTaskInfo("point-to-disk");
  for (const SensorSpec& spec :
       {Gps(0.01), Radar(1), Radar(8, {0.5}), Radar(360, {0.05, 0.2, 0.5})}) {
    CHECK(env.MakeSensor(spec)->width() == info.ReadingWidth(spec));
  }
}

TEST_CASE("p2d sensors reject bad parameters with the parameter named") {
  p2d::PointToDiskEnv env;
  SensorSpec bad = Radar(4, {0.2, 0.1});
  CHECK_THROWS_WITH(env.MakeSensor(bad), Catch::Contains("bands"));
  SensorSpec no_sectors = Radar(4);
  no_sectors.numbers.erase("sectors");
  CHECK_THROWS_WITH(env.MakeSensor(no_sectors), Catch::Contains("'sectors'"));
  CHECK_THROWS_WITH(env.MakeSensor(Radar(0)), Catch::Contains("sectors"));
  SensorSpec lidar;
  lidar.type = "Lidar";
  CHECK_THROWS_WITH(env.MakeSensor(lidar), Catch::Contains("no sensor type 'Lidar'"));
}

TEST_CASE("runtime registry builds point-to-disk and names an unknown task") {
  auto env = MakeTaskEnv("point-to-disk");
  CHECK(env->name() == "point-to-disk");
  CHECK(env->act_dim() == 2);
  CHECK(env->priv_dim() == 3);
  CHECK_THROWS_WITH(MakeTaskEnv("point-to-dsk"), Catch::Contains("point-to-disk"));
}

}  // namespace
}  // namespace lemca
