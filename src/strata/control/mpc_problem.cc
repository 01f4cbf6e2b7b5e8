#include "strata/control/mpc_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace strata {
namespace {

bool finite2(const Vec2& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]);
}
bool finite3(const RobotState& v) {
  return v.allFinite();
}

double clamp_toward_zero(double lo, double hi) {
  return std::clamp(0.0, lo, hi);
}

}  // namespace

const char* to_string(ConstraintKind k) {
  switch (k) {
    case ConstraintKind::kNone:
      return "none";
    case ConstraintKind::kPerson:
      return "person";
    case ConstraintKind::kStatic:
      return "static";
    case ConstraintKind::kGoal:
      return "goal";
    case ConstraintKind::kInputBound:
      return "input_bound";
    case ConstraintKind::kInvalid:
      return "invalid";
  }
  return "unknown";
}

std::string validate_problem(const MpcProblem& p) {
  const int h = p.horizon();
  if (h < 1) return "horizon must be at least 1";
  if (!(p.config.dt_s > 0.0) || !std::isfinite(p.config.dt_s)) return "dt_s must be positive";
  if (!finite3(p.x0)) return "non-finite robot state";
  if (!p.previous_input.allFinite()) return "non-finite previous input";
  if (static_cast<int>(p.reference.size()) != h) return "reference must have H entries";
  for (const RobotState& y : p.reference) {
    if (!finite3(y)) return "non-finite reference";
  }
  const RobotParams& r = p.robot;
  const double nums[] = {r.radius_m,
                         r.speed_min_m_s,
                         r.speed_max_m_s,
                         r.turn_rate_min_rad_s,
                         r.turn_rate_max_rad_s,
                         r.slow_radius_m,
                         p.config.person_margin_m,
                         p.config.static_margin_m,
                         p.config.heading_weight,
                         p.config.input_rate_weight};
  for (double v : nums) {
    if (!std::isfinite(v)) return "non-finite robot or control parameter";
  }
  if (r.speed_min_m_s > r.speed_max_m_s || r.turn_rate_min_rad_s > r.turn_rate_max_rad_s) {
    return "empty input bounds";
  }
  for (const PredictedDisc& f : p.persons) {
    if (static_cast<int>(f.positions.size()) != h + 1) return "prediction must have H+1 entries";
    if (!std::isfinite(f.radius_m) || f.radius_m < 0.0) return "bad person radius";
    for (const Vec2& q : f.positions) {
      if (!finite2(q)) return "non-finite person prediction";
    }
  }
  if (p.has_goal && (!finite2(p.goal.center) || !std::isfinite(p.goal.radius_m))) {
    return "non-finite goal";
  }
  return {};
}

RobotLocation location_at_step(const MpcProblem& p, const Vec2& pos, int step) {
  const double r2 = p.robot.slow_radius_m * p.robot.slow_radius_m;
  for (const PredictedDisc& f : p.persons) {
    if ((f.positions[static_cast<std::size_t>(step)] - pos).squaredNorm() < r2) {
      return RobotLocation::kZ2;
    }
  }
  return RobotLocation::kZ1;
}

double constraint_value(const MpcProblem& p, std::span<const RobotState> states, int l,
                        Vec2* grad_pos, int* step, ConstraintKind* kind, int* person) {
  const int h = p.horizon();
  const int per_step = p.num_persons() + (p.map ? 1 : 0);
  if (l >= h * per_step) {
    const Vec2 pos = states[static_cast<std::size_t>(h)].head<2>();
    const Vec2 d = pos - p.goal.center;
    const double n = d.norm();
    if (grad_pos) *grad_pos = n > 1e-12 ? Vec2(-d / n) : Vec2::Zero();
    if (step) *step = h;
    if (kind) *kind = ConstraintKind::kGoal;
    if (person) *person = -1;
    return p.goal.radius_m - n;
  }
  const int j = l / per_step + 1;
  const int i = l % per_step;
  const Vec2 pos = states[static_cast<std::size_t>(j)].head<2>();
  if (step) *step = j;
  if (i < p.num_persons()) {
    const PredictedDisc& f = p.persons[static_cast<std::size_t>(i)];
    const Vec2 d = pos - f.positions[static_cast<std::size_t>(j)];
    const double n = d.norm();
    if (grad_pos) *grad_pos = n > 1e-12 ? Vec2(d / n) : Vec2(1.0, 0.0);
    if (kind) *kind = ConstraintKind::kPerson;
    if (person) *person = i;
    return n - (p.robot.radius_m + f.radius_m + p.config.person_margin_m);
  }
  if (kind) *kind = ConstraintKind::kStatic;
  if (person) *person = -1;
  const double dist = grad_pos ? p.map->distance(pos, grad_pos) : p.map->distance(pos);
  return dist - p.robot.radius_m - p.config.static_margin_m;
}

MpcEvaluation evaluate(const MpcProblem& p, std::span<const RobotInput> inputs,
                       std::span<RobotState> states, std::span<RobotLocation> locations) {
  MpcEvaluation ev;
  const int h = p.horizon();
  const double dt = p.config.dt_s;
  const double wh = p.config.heading_weight;
  const double rho = p.config.input_rate_weight;
  const RobotInput lo = p.robot.input_min(), hi = p.robot.input_max();
  auto note = [&ev](double amount, ConstraintKind kind, int person, int step) {
    if (amount > ev.max_violation) {
      ev.max_violation = amount;
      ev.worst = {kind, person, step, amount};
    }
  };
  auto check_state = [&](const RobotState& x, int j) {
    const Vec2 pos = x.head<2>();
    for (int i = 0; i < p.num_persons(); ++i) {
      const PredictedDisc& f = p.persons[static_cast<std::size_t>(i)];
      const double slack = (pos - f.positions[static_cast<std::size_t>(j)]).norm() -
                           (p.robot.radius_m + f.radius_m + p.config.person_margin_m);
      note(-slack, ConstraintKind::kPerson, i, j);
    }
    if (p.map) {
      note(-(p.map->distance(pos) - p.robot.radius_m - p.config.static_margin_m),
           ConstraintKind::kStatic, -1, j);
    }
  };
  RobotState x = p.x0;
  RobotLocation z = p.z0;
  if (!states.empty()) states[0] = x;
  if (!locations.empty()) locations[0] = z;
  check_state(x, 0);
  RobotInput prev = p.previous_input;
  for (int j = 0; j < h; ++j) {
    const RobotInput& u = inputs[static_cast<std::size_t>(j)];
    if (!u.allFinite()) {
      ev.finite = false;
      note(std::numeric_limits<double>::infinity(), ConstraintKind::kInvalid, -1, j);
      ev.cost = std::numeric_limits<double>::infinity();
      return ev;
    }
    for (int c = 0; c < 2; ++c) {
      note(std::max(lo[c] - u[c], u[c] - hi[c]), ConstraintKind::kInputBound, -1, j);
    }
    if (rho > 0.0) ev.cost += rho * (u - prev).squaredNorm();
    prev = u;
    x = robot_flow(z, x, u, dt);
    const RobotState& y = p.reference[static_cast<std::size_t>(j)];
    const double e_phi = wrap_angle(x[2] - y[2]);
    ev.cost += (x[0] - y[0]) * (x[0] - y[0]) + (x[1] - y[1]) * (x[1] - y[1]) + wh * e_phi * e_phi;
    z = location_at_step(p, x.head<2>(), j + 1);
    if (!states.empty()) states[static_cast<std::size_t>(j + 1)] = x;
    if (!locations.empty()) locations[static_cast<std::size_t>(j + 1)] = z;
    check_state(x, j + 1);
  }
  if (p.has_goal) {
    note((x.head<2>() - p.goal.center).norm() - p.goal.radius_m, ConstraintKind::kGoal, -1, h);
  }
  ev.finite = std::isfinite(ev.cost) && x.allFinite();
  return ev;
}

void braking_fallback(const MpcProblem& p, std::span<RobotInput> out) {
  const RobotInput u(clamp_toward_zero(p.robot.speed_min_m_s, p.robot.speed_max_m_s),
                     clamp_toward_zero(p.robot.turn_rate_min_rad_s, p.robot.turn_rate_max_rad_s));
  std::fill(out.begin(), out.end(), u);
}

std::vector<RobotInput> braking_fallback(const MpcProblem& p) {
  std::vector<RobotInput> out(static_cast<std::size_t>(std::max(p.horizon(), 0)));
  braking_fallback(p, out);
  return out;
}

void reference_guess(const MpcProblem& p, std::span<RobotInput> out) {
  const int h = p.horizon();
  const double dt = p.config.dt_s;
  const RobotInput lo = p.robot.input_min(), hi = p.robot.input_max();
  RobotState prev = p.x0;
  for (int j = 0; j < h; ++j) {
    const RobotState& y = p.reference[static_cast<std::size_t>(j)];
    const Vec2 d = y.head<2>() - prev.head<2>();
    // Speed along the current heading; the paper's φ: direction (sin φ, cos φ).
    const double v = (std::sin(prev[2]) * d[0] + std::cos(prev[2]) * d[1]) / dt;
    const double w = wrap_angle(y[2] - prev[2]) / dt;
    RobotInput u(v, w);
    u = u.cwiseMax(lo).cwiseMin(hi);
    if (!u.allFinite()) u.setZero();
    out[static_cast<std::size_t>(j)] = u;
    prev = y;
  }
}

void shift_inputs(const MpcProblem& p, std::span<const RobotInput> previous,
                  std::span<RobotInput> out) {
  const std::size_t h = out.size();
  if (previous.empty()) {
    reference_guess(p, out);
    return;
  }
  const RobotInput lo = p.robot.input_min(), hi = p.robot.input_max();
  for (std::size_t j = 0; j < h; ++j) {
    const std::size_t src = std::min(j + 1, previous.size() - 1);
    RobotInput u = previous[src].cwiseMax(lo).cwiseMin(hi);
    if (!u.allFinite()) u.setZero();
    out[j] = u;
  }
}

bool inputs_within_bounds(const MpcProblem& p, std::span<const RobotInput> inputs) {
  const RobotInput lo = p.robot.input_min(), hi = p.robot.input_max();
  for (const RobotInput& u : inputs) {
    if (!u.allFinite()) return false;
    if ((u.array() < lo.array()).any() || (u.array() > hi.array()).any()) return false;
  }
  return true;
}

}  // namespace strata
