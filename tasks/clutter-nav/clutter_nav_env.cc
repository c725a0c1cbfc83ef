#include "tasks/clutter-nav/clutter_nav_env.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/core/check.h"
#include "tasks/clutter-nav/clutter_nav_eval.h"
#include "tasks/clutter-nav/clutter_nav_radar.h"

namespace lemca::nav {
namespace {

constexpr double kRepulsionGain = 2.0;      // relative to the unit goal direction
constexpr double kRepulsionScale = 0.5;     // m, clearance decay length
constexpr double kHeadingGain = 2.0;        // 1/s, omega = gain * heading error
constexpr double kObstacleGoalReach = 0.5;  // m, a reached goal is redrawn

double UniformPosition(Rng* rng, double margin) {
  return rng->Uniform(-kHalfWidth + margin, kHalfWidth - margin);
}

void DrawObstacleGoal(Obstacle* o, Rng* rng) {
  o->goal_x = UniformPosition(rng, o->radius);
  o->goal_y = UniformPosition(rng, o->radius);
  o->goal_age = 0;
}

}  // namespace

double NavInstance::GoalDist() const { return std::hypot(goal_x - x, goal_y - y); }

double NavInstance::GoalBearing() const {
  return WrapAngle(std::atan2(goal_y - y, goal_x - x) - theta);
}

bool InCollision(const std::vector<Obstacle>& obstacles, double x, double y) {
  for (const Obstacle& o : obstacles) {
    const double reach = o.radius + kAgentRadius;
    const double dx = o.x - x, dy = o.y - y;
    if (dx * dx + dy * dy < reach * reach) return true;
  }
  return false;
}

ClutterNavEnv::ClutterNavEnv(WorldConfig world) : world_(world) {
  if (world_.static_min < 0 || world_.static_max < world_.static_min || world_.dynamic_min < 0 ||
      world_.dynamic_max < world_.dynamic_min || world_.radius_min <= 0 ||
      world_.radius_max < world_.radius_min || world_.goal_min < 0 ||
      world_.goal_max < world_.goal_min || world_.max_tries < 1) {
    throw Error("clutter-nav: inconsistent world configuration");
  }
}

std::unique_ptr<EnvInstance> ClutterNavEnv::NewInstance() const {
  return std::make_unique<NavInstance>();
}

void ClutterNavEnv::Reset(EnvInstance* env, Rng* rng, bool training) const {
  auto* s = static_cast<NavInstance*>(env);
  const WorldConfig& w = world_;
  for (int attempt = 0; attempt < w.max_tries; ++attempt) {
    // obstacles: counts, radii and positions uniform; moving ones get a speed and a goal.
    const int n_static =
        w.static_min + static_cast<int>(rng->Below(w.static_max - w.static_min + 1));
    const int n_dynamic =
        w.dynamic_min + static_cast<int>(rng->Below(w.dynamic_max - w.dynamic_min + 1));
    s->obstacles.assign(n_static + n_dynamic, Obstacle{});
    for (int j = 0; j < n_static + n_dynamic; ++j) {
      Obstacle& o = s->obstacles[j];
      o.radius = rng->Uniform(w.radius_min, w.radius_max);
      o.x = UniformPosition(rng, 0.0);
      o.y = UniformPosition(rng, 0.0);
      o.dynamic = j >= n_static;
      if (o.dynamic) {
        o.heading = rng->Uniform(-std::numbers::pi, std::numbers::pi);
        o.speed = rng->Uniform(w.obstacle_speed_min, w.obstacle_speed_max);
        DrawObstacleGoal(&o, rng);
      }
    }
    // the robot: anywhere in the plane, any heading; the goal 10-15 m away, inside the plane.
    s->x = UniformPosition(rng, kAgentRadius);
    s->y = UniformPosition(rng, kAgentRadius);
    s->theta = rng->Uniform(-std::numbers::pi, std::numbers::pi);
    const double dist = rng->Uniform(w.goal_min, w.goal_max);
    const double angle = rng->Uniform(-std::numbers::pi, std::numbers::pi);
    s->goal_x = s->x + dist * std::cos(angle);
    s->goal_y = s->y + dist * std::sin(angle);
    const double limit = kHalfWidth - kAgentRadius;
    if (std::abs(s->goal_x) > limit || std::abs(s->goal_y) > limit) continue;
    // collision-free start; the goal clear of static obstacles so the robot can stand on it.
    if (InCollision(s->obstacles, s->x, s->y)) continue;
    bool goal_blocked = false;
    for (const Obstacle& o : s->obstacles) {
      if (!o.dynamic && std::hypot(o.x - s->goal_x, o.y - s->goal_y) < o.radius + kAgentRadius)
        goal_blocked = true;
    }
    if (goal_blocked) continue;
    s->steps = 0;
    s->collision_steps = 0;
    s->in_collision = false;
    s->success = false;
    s->v = 0;
    s->w = 0;
    return;
  }
  throw Error(fmt::format(
      "clutter-nav: no collision-free start in {} sampled worlds ({}-{} static and {}-{} moving "
      "obstacles of radius {:g}-{:g} m in [-{:g}, {:g}]^2 m, robot radius {:g} m, goal {:g}-{:g} "
      "m away); lower the obstacle counts or radii",
      w.max_tries, w.static_min, w.static_max, w.dynamic_min, w.dynamic_max, w.radius_min,
      w.radius_max, kHalfWidth, kHalfWidth, kAgentRadius, w.goal_min, w.goal_max));
}

void ClutterNavEnv::StepObstacles(NavInstance* s, Rng* rng) const {
  std::vector<Obstacle>& obs = s->obstacles;
  const int n = static_cast<int>(obs.size());
  // desired headings from the positions at the start of the step, then move every one.
  for (int j = 0; j < n; ++j) {
    Obstacle& o = obs[j];
    if (!o.dynamic) continue;
    if (o.goal_age >= world_.goal_resample_steps ||
        std::hypot(o.goal_x - o.x, o.goal_y - o.y) < kObstacleGoalReach) {
      DrawObstacleGoal(&o, rng);
    }
    const double gd = std::max(std::hypot(o.goal_x - o.x, o.goal_y - o.y), 1e-9);
    double dx = (o.goal_x - o.x) / gd, dy = (o.goal_y - o.y) / gd;
    for (int k = 0; k < n; ++k) {
      if (k == j) continue;
      const double rx = o.x - obs[k].x, ry = o.y - obs[k].y;
      const double d = std::max(std::hypot(rx, ry), 1e-9);
      const double push =
          kRepulsionGain * std::exp(-(d - o.radius - obs[k].radius) / kRepulsionScale);
      dx += push * rx / d;
      dy += push * ry / d;
    }
    o.turn = WrapAngle(std::atan2(dy, dx) - o.heading);
  }
  for (Obstacle& o : obs) {
    if (!o.dynamic) continue;
    const double error = o.turn;
    const double w = std::clamp(kHeadingGain * error, -kObstacleWMax, kObstacleWMax);
    const double v = o.speed * std::max(0.0, std::cos(error));
    const double mid = o.heading + 0.5 * w * kDt;
    const double nx = std::clamp(o.x + v * kDt * std::cos(mid), -kHalfWidth, kHalfWidth);
    const double ny = std::clamp(o.y + v * kDt * std::sin(mid), -kHalfWidth, kHalfWidth);
    o.vx = (nx - o.x) / kDt;
    o.vy = (ny - o.y) / kDt;
    o.x = nx;
    o.y = ny;
    o.heading = WrapAngle(o.heading + w * kDt);
    ++o.goal_age;
  }
}

StepOut ClutterNavEnv::Step(EnvInstance* env, const float* action, Rng* rng) const {
  auto* s = static_cast<NavInstance*>(env);
  // commands from the action box, then command-scaled actuation noise.
  const double v_cmd = 0.5 * kVMax * (double(action[0]) + 1.0);
  const double w_cmd = kWMax * double(action[1]);
  s->v = v_cmd + kNoiseV * std::abs(v_cmd) * rng->Normal();
  s->w = w_cmd + kNoiseW * std::abs(w_cmd) * rng->Normal();
  const double mid = s->theta + 0.5 * s->w * kDt;
  s->x += s->v * kDt * std::cos(mid);
  s->y += s->v * kDt * std::sin(mid);
  s->theta = WrapAngle(s->theta + s->w * kDt);
  StepObstacles(s, rng);
  // bookkeeping: collisions are counted on the new state; reaching the goal ends the episode.
  ++s->steps;
  s->in_collision = InCollision(s->obstacles, s->x, s->y);
  if (s->in_collision) ++s->collision_steps;
  s->success = s->GoalDist() <= kGoalTolerance;
  return {s->success ? 1.0 : 0.0, s->success};
}

void ClutterNavEnv::Privileged(const EnvInstance& env, float* priv) const {
  const auto& s = static_cast<const NavInstance&>(env);
  priv[0] = static_cast<float>(s.x);
  priv[1] = static_cast<float>(s.y);
  priv[2] = static_cast<float>(std::cos(s.theta));
  priv[3] = static_cast<float>(std::sin(s.theta));
  priv[4] = static_cast<float>(s.GoalDist());
  priv[5] = static_cast<float>(s.GoalBearing());
  priv[6] = static_cast<float>(s.steps);
  priv[7] = static_cast<float>(s.collision_steps);
}

void ClutterNavEnv::ReadingVariables(const EnvInstance& env, const Mode& mode, const float* row,
                                     double* vars) const {
  const auto& s = static_cast<const NavInstance&>(env);
  if (mode.sensors.size() != 1) {
    throw Error("mode '" + mode.name + "': a clutter-nav mode carries exactly one Radar");
  }
  DetectionVariables(row, RadarOf(mode.sensors.front()), s.GoalDist(), s.GoalBearing(), vars);
}

std::vector<std::string> ClutterNavEnv::episode_metric_names() const {
  return {"success", "collision_steps"};
}

void ClutterNavEnv::EpisodeMetrics(const EnvInstance& env, double* out) const {
  const auto& s = static_cast<const NavInstance&>(env);
  out[0] = s.success ? 1.0 : 0.0;
  out[1] = s.collision_steps;
}

std::vector<std::pair<std::string, double>> ClutterNavEnv::SummarizeEpisodes(
    const std::vector<double>& per_episode, const std::vector<double>& lengths) const {
  std::vector<NavEpisode> episodes(lengths.size());
  for (size_t e = 0; e < lengths.size(); ++e) {
    episodes[e].success = per_episode[2 * e] != 0.0;
    episodes[e].collision_steps = static_cast<int>(per_episode[2 * e + 1]);
    episodes[e].steps = static_cast<int>(lengths[e]);
  }
  const NavMetrics m = Summarize(episodes);
  return {{"success_rate", m.success_rate}, {"inv_cpt90", m.inv_cpt90}, {"cpt90", m.cpt90}};
}

std::vector<ProportionTest> ClutterNavEnv::FeasibilityTests(const std::vector<double>& per_episode,
                                                            const std::vector<double>& lengths,
                                                            double target) const {
  // success >= 0.8; cpt90 <= 1 / target, i.e. at least 90 % of the episodes collide in at
  // most steps / target of their steps (every episode when the target is not positive).
  ProportionTest success{"success", 0, int64_t(lengths.size()), kSuccessBar};
  ProportionTest collisions{"collision_rate_within_target", 0, int64_t(lengths.size()), 0.9};
  for (size_t e = 0; e < lengths.size(); ++e) {
    success.hits += per_episode[2 * e] != 0.0 ? 1 : 0;
    const double collision_steps = per_episode[2 * e + 1];
    collisions.hits += target <= 0 || collision_steps * target <= lengths[e] ? 1 : 0;
  }
  return {success, collisions};
}

std::unique_ptr<SensorReader> ClutterNavEnv::MakeSensor(const SensorSpec& spec) const {
  return std::make_unique<RadarReader>(RadarOf(spec));
}

planners::UnicycleModel ClutterNavEnv::model() const {
  return {kDt, 0.0, kVMax, kWMax, kAgentRadius, kGoalTolerance};
}

std::unique_ptr<planners::PlanningDecoder> ClutterNavEnv::MakeDecoder(const Mode& mode) const {
  if (mode.sensors.size() != 1) {
    throw Error(
        fmt::format("mode '{}': a clutter-nav mode carries exactly one Radar, not {} "
                    "sensors",
                    mode.name, mode.sensors.size()));
  }
  return std::make_unique<RadarDecoder>(RadarOf(mode.sensors.front()));
}

}  // namespace lemca::nav
