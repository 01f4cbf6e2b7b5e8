#pragma once
// Small MPC problems shared by the control tests.

#include <cmath>

#include "strata/control/mpc_problem.h"
#include "strata/core/rng.h"

namespace strata::test {

/// Straight reference along the robot's heading at `speed` m/s from x0 = (0, 0, 0)
/// (φ = 0: driving towards +y); no map.
// The test robot is a PMB2 base (hybrid/robot.h): acceleration-limited.
inline void use_pmb2_limits(MpcProblem& p) {
  p.robot.accel_limit_m_s2 = kPmb2AccelLimitMS2;
  p.robot.turn_accel_limit_rad_s2 = kPmb2TurnAccelLimitRadS2;
}

inline MpcProblem straight_problem(double speed = 0.8) {
  MpcProblem p;
  use_pmb2_limits(p);
  for (int j = 1; j <= p.horizon(); ++j) {
    p.reference.push_back(RobotState(0.0, speed * p.config.dt_s * j, 0.0));
  }
  return p;
}

inline PredictedDisc standing_person(const Vec2& at, int horizon) {
  PredictedDisc f;
  f.positions.assign(static_cast<std::size_t>(horizon) + 1, at);
  return f;
}

/// A curved reference with a walking person near it; deterministic per seed.
inline MpcProblem random_problem(std::uint64_t seed) {
  Rng rng(seed);
  MpcProblem p;
  use_pmb2_limits(p);
  p.x0 = RobotState(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5));
  const double v = rng.uniform(0.3, 0.9), w = rng.uniform(-0.6, 0.6);
  RobotState y(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.3, 0.3));
  for (int j = 1; j <= p.horizon(); ++j) {
    y = robot_flow(RobotLocation::kZ1, y, RobotInput(v, w), p.config.dt_s);
    p.reference.push_back(y);
  }
  PredictedDisc f;
  Vec2 q(rng.uniform(-1.0, 1.0), rng.uniform(1.0, 2.0));
  const Vec2 vel(rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6));
  for (int j = 0; j <= p.horizon(); ++j) f.positions.push_back(q + vel * (j * p.config.dt_s));
  p.persons.push_back(f);
  return p;
}

}  // namespace strata::test
