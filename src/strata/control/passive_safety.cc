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
// Deeper into an obstacle than at the start: 1 mm is far below one tick's
// motion at any speed that matters and far above rounding.
constexpr double kDeeperM = 1e-3;

double toward_zero(double v, double dv) {
  if (!(dv < std::numeric_limits<double>::infinity())) return 0.0;
  return v > 0.0 ? std::max(0.0, v - dv) : std::min(0.0, v + dv);
}

// Checked: every hypothesis of weight ≥ min_weight, and the person's most
// likely one whatever its weight, so that no person is ever left out of the
// check (a forecast split over many equally light hypotheses has none above
// the threshold).
bool checked(const PersonForecast& f, std::size_t h, double min_weight) {
  if (f.hypotheses[h].weight >= min_weight) return true;
  std::size_t best = 0;
  for (std::size_t i = 1; i < f.hypotheses.size(); ++i) {
    if (f.hypotheses[i].weight > f.hypotheses[best].weight) best = i;
  }
  return h == best;
}

}  // namespace

RobotInput braking_input(const RobotParams& robot, const RobotInput& u, double dt_s) {
  return {toward_zero(u[0], robot.accel_limit_m_s2 * dt_s),
          toward_zero(u[1], robot.turn_accel_limit_rad_s2 * dt_s)};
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
  const double static0 = config.map != nullptr ? config.map->distance(x0.head<2>()) - robot.radius_m
                                               : std::numeric_limits<double>::infinity();
  for (int k = 0; k < kMaxBrakingSteps && std::abs(u[0]) > kRestMS; ++k) {
    const Vec2 p0 = x.head<2>();
    bool near = false;
    for (const PersonForecast& f : persons) {
      for (std::size_t h = 0; h < f.hypotheses.size() && !near; ++h) {
        if (!checked(f, h, config.min_weight)) continue;
        near = (f.position_at(h, t) - p0).squaredNorm() < slow2;
      }
    }
    const RobotState x1 = robot_flow(near ? RobotLocation::kZ2 : RobotLocation::kZ1, x, u, dt);
    const Vec2 p1 = x1.head<2>();
    for (int i = 1; i <= sub; ++i) {
      const double a = static_cast<double>(i) / sub;
      const Vec2 p = p0 + a * (p1 - p0);
      const double ti = t + a * dt;
      if (config.map != nullptr && !out.hits_map) {
        const double c = config.map->distance(p) - robot.radius_m;
        out.hits_map = c < 0.0 && c < static0 - kDeeperM;
      }
      for (const PersonForecast& f : persons) {
        for (std::size_t h = 0; h < f.hypotheses.size(); ++h) {
          if (!checked(f, h, config.min_weight)) continue;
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
  out.safe = !(out.clearance_m < 0.0) && !out.hits_map;
  return out;
}

SafeCommand passive_safety(const RobotParams& robot, const RobotState& x, const RobotInput& current,
                           const RobotInput& wanted, std::span<const PersonForecast> persons,
                           double t_s, const BrakingCheckConfig& config) {
  const RobotInput brake = braking_input(robot, current, config.dt_s);
  if (wanted.allFinite()) {
    const RobotInput u = limit_input_rate(robot, current, wanted, config.dt_s);
    if (check_braking(robot, x, u, persons, t_s, config).safe) return {u, false, false};
    if (u == brake) return {brake, false, true};
  }
  const bool safe = check_braking(robot, x, brake, persons, t_s, config).safe;
  return {brake, true, !safe};
}

}  // namespace strata
