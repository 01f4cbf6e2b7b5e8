#include "strata/control/passive_safety.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace strata {

namespace {

// A speed below this is rest: 1 mm/s moves the robot's disc by 0.1 mm a tick.
constexpr double kRestMS = 1e-3;
// The longest braking manoeuvre checked, in steps: a robot at 1 m/s with a
// limit of 0.1 m/s² stops in 100 steps of 0.1 s.
constexpr int kMaxBrakingSteps = 400;
// Time step of the threat test's samples, s.
constexpr double kThreatStepS = 0.1;

double toward_zero(double v, double dv) {
  if (!(dv < std::numeric_limits<double>::infinity())) return 0.0;
  return v > 0.0 ? std::max(0.0, v - dv) : std::min(0.0, v + dv);
}

}  // namespace

RobotInput braking_input(const RobotParams& robot, const RobotInput& u, double dt_s) {
  return {toward_zero(u[0], robot.accel_limit_m_s2 * dt_s),
          toward_zero(u[1], robot.turn_accel_limit_rad_s2 * dt_s)};
}

RobotInput rate_limited(const RobotParams& robot, const RobotInput& current,
                        const RobotInput& wanted, double dt_s) {
  const RobotInput du(robot.accel_limit_m_s2 * dt_s, robot.turn_accel_limit_rad_s2 * dt_s);
  const RobotInput u = wanted.cwiseMax(current - du).cwiseMin(current + du);
  return u.cwiseMax(robot.input_min()).cwiseMin(robot.input_max());
}

BrakingCheck check_braking(const RobotParams& robot, const RobotState& x0, const RobotInput& u0,
                           std::span<const PersonForecast> persons, double t_s,
                           const BrakingCheckConfig& config) {
  BrakingCheck out{.safe = true,
                   .clearance_m = std::numeric_limits<double>::infinity(),
                   .person = {},
                   .stop_s = 0.0};
  const double dt = config.dt_s;
  const int sub = std::max(1, config.substeps);
  const double slow2 = config.slow_radius_m * config.slow_radius_m;
  RobotState x = x0;
  RobotInput u = u0;
  double t = t_s;
  for (int k = 0; k < kMaxBrakingSteps && std::abs(u[0]) > kRestMS; ++k) {
    const Vec2 p0 = x.head<2>();
    bool near = false;
    for (const PersonForecast& f : persons) {
      for (std::size_t h = 0; h < f.hypotheses.size() && !near; ++h) {
        if (f.hypotheses[h].weight < config.min_weight) continue;
        near = (f.position_at(h, t) - p0).squaredNorm() < slow2;
      }
    }
    const RobotState x1 = robot_flow(near ? RobotLocation::kZ2 : RobotLocation::kZ1, x, u, dt);
    const Vec2 p1 = x1.head<2>();
    for (int i = 1; i <= sub; ++i) {
      const double a = static_cast<double>(i) / sub;
      const Vec2 p = p0 + a * (p1 - p0);
      const double ti = t + a * dt;
      for (const PersonForecast& f : persons) {
        for (std::size_t h = 0; h < f.hypotheses.size(); ++h) {
          if (f.hypotheses[h].weight < config.min_weight) continue;
          const double c =
              (f.position_at(h, ti) - p).norm() - robot.radius_m - f.radius_m - config.margin_m;
          if (c < out.clearance_m) {
            out.clearance_m = c;
            out.person = f.name;
          }
        }
      }
    }
    x = x1;
    t += dt;
    u = braking_input(robot, u, dt);
  }
  out.stop_s = t - t_s;
  out.safe = !(out.clearance_m < 0.0);
  return out;
}

SafeCommand passive_safety(const RobotParams& robot, const RobotState& x, const RobotInput& current,
                           const RobotInput& wanted, std::span<const PersonForecast> persons,
                           double t_s, const BrakingCheckConfig& config) {
  const RobotInput brake = braking_input(robot, current, config.dt_s);
  if (wanted.allFinite()) {
    const RobotInput u = rate_limited(robot, current, wanted, config.dt_s);
    if (check_braking(robot, x, u, persons, t_s, config).safe) return {u, false, false};
    if (u == brake) return {brake, false, true};
  }
  const bool safe = check_braking(robot, x, brake, persons, t_s, config).safe;
  return {brake, true, !safe};
}

namespace {

template <typename Keep>
double forecast_clearance(const Vec2& at, double rr, std::span<const PersonForecast> persons,
                          double t_s, double horizon_s, double min_weight, Keep keep) {
  double best = std::numeric_limits<double>::infinity();
  const int steps = std::max(0, static_cast<int>(std::ceil(horizon_s / kThreatStepS - 1e-9)));
  for (const PersonForecast& f : persons) {
    for (std::size_t h = 0; h < f.hypotheses.size(); ++h) {
      if (f.hypotheses[h].weight < min_weight) continue;
      const double now = (f.position_at(h, t_s) - at).norm() - rr - f.radius_m;
      for (int k = 0; k <= steps; ++k) {
        const double c = (f.position_at(h, t_s + k * kThreatStepS) - at).norm() - rr - f.radius_m;
        if (c < best && keep(c, now)) best = c;
      }
    }
  }
  return best;
}

}  // namespace

double approach_clearance(const Vec2& at, double robot_radius_m,
                          std::span<const PersonForecast> persons, double t_s, double horizon_s,
                          double min_weight) {
  // "Closer than now" by more than a centimetre: the hypotheses of a
  // standing person drift by the noise of its fitted velocity.
  return forecast_clearance(at, robot_radius_m, persons, t_s, horizon_s, min_weight,
                            [](double c, double now) { return c < now - 0.01; });
}

double standing_clearance(const Vec2& at, double robot_radius_m,
                          std::span<const PersonForecast> persons, double t_s, double horizon_s,
                          double min_weight) {
  return forecast_clearance(at, robot_radius_m, persons, t_s, horizon_s, min_weight,
                            [](double, double) { return true; });
}

}  // namespace strata
