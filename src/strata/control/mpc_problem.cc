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
    case ConstraintKind::kInputRate:
      return "input_rate";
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
  // Infinity is allowed: the paper's robot without acceleration limits.
  if (!(r.accel_limit_m_s2 > 0.0) || !(r.turn_accel_limit_rad_s2 > 0.0)) {
    return "acceleration limits must be positive";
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
  const RobotInput rate_step = p.robot.input_step_limit(dt);
  const bool rate_v = std::isfinite(rate_step[0]), rate_w = std::isfinite(rate_step[1]);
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
    if (rate_v) note(std::abs(u[0] - prev[0]) - rate_step[0], ConstraintKind::kInputRate, -1, j);
    if (rate_w) note(std::abs(u[1] - prev[1]) - rate_step[1], ConstraintKind::kInputRate, -1, j);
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
  const RobotInput rest(
      clamp_toward_zero(p.robot.speed_min_m_s, p.robot.speed_max_m_s),
      clamp_toward_zero(p.robot.turn_rate_min_rad_s, p.robot.turn_rate_max_rad_s));
  if (!p.robot.has_rate_limit()) {
    std::fill(out.begin(), out.end(), rest);
    return;
  }
  // An unknown current input (a problem that failed validation): stand still.
  RobotInput prev = p.previous_input.allFinite() ? p.previous_input : rest;
  for (RobotInput& u : out) {
    u = limit_input_rate(p.robot, prev, rest, p.config.dt_s);
    prev = u;
  }
}

std::vector<RobotInput> braking_fallback(const MpcProblem& p) {
  std::vector<RobotInput> out(static_cast<std::size_t>(std::max(p.horizon(), 0)));
  braking_fallback(p, out);
  return out;
}

void reference_guess(const MpcProblem& p, std::span<RobotInput> out) {
  const int h = p.horizon();
  const double dt = p.config.dt_s;
  const bool rate = p.robot.has_rate_limit();
  RobotInput u_prev = p.previous_input;
  RobotState prev = p.x0;
  for (int j = 0; j < h; ++j) {
    const RobotState& y = p.reference[static_cast<std::size_t>(j)];
    const Vec2 d = y.head<2>() - prev.head<2>();
    // Speed along the current heading; the paper's φ: direction (sin φ, cos φ).
    const double v = (std::sin(prev[2]) * d[0] + std::cos(prev[2]) * d[1]) / dt;
    const double w = wrap_angle(y[2] - prev[2]) / dt;
    RobotInput u = limit_input_rate(p.robot, u_prev, RobotInput(v, w), dt);
    if (!u.allFinite()) {
      u = rate ? limit_input_rate(p.robot, u_prev, RobotInput::Zero(), dt) : RobotInput::Zero();
    }
    out[static_cast<std::size_t>(j)] = u;
    u_prev = u;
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
  const bool rate = p.robot.has_rate_limit();
  const double dt = p.config.dt_s;
  RobotInput u_prev = p.previous_input;
  for (std::size_t j = 0; j < h; ++j) {
    const std::size_t src = std::min(j + 1, previous.size() - 1);
    RobotInput u = limit_input_rate(p.robot, u_prev, previous[src], dt);
    if (!u.allFinite()) {
      u = rate ? limit_input_rate(p.robot, u_prev, RobotInput::Zero(), dt) : RobotInput::Zero();
    }
    out[j] = u;
    u_prev = u;
  }
}

void make_rate_feasible(const MpcProblem& p, std::span<RobotInput> inputs) {
  const double dt = p.config.dt_s;
  RobotInput u_prev = p.previous_input;
  for (RobotInput& u : inputs) {
    u = limit_input_rate(p.robot, u_prev, u.allFinite() ? u : RobotInput::Zero(), dt);
    if (!u.allFinite()) u = limit_input_rate(p.robot, u_prev, RobotInput::Zero(), dt);
    u_prev = u;
  }
}

bool inputs_within_bounds(const MpcProblem& p, std::span<const RobotInput> inputs,
                          double rate_tolerance) {
  const RobotInput lo = p.robot.input_min(), hi = p.robot.input_max();
  const RobotInput step = p.robot.input_step_limit(p.config.dt_s);
  RobotInput prev = p.previous_input;
  for (const RobotInput& u : inputs) {
    if (!u.allFinite()) return false;
    if ((u.array() < lo.array()).any() || (u.array() > hi.array()).any()) return false;
    for (int c = 0; c < 2; ++c) {
      if (std::isfinite(step[c]) && std::abs(u[c] - prev[c]) > step[c] + rate_tolerance) {
        return false;
      }
    }
    prev = u;
  }
  return true;
}

}  // namespace strata

namespace strata {

// Clamped in floating point first: a far query must not overflow the int.
int DiscGrid::cell_x(double x) const {
  return static_cast<int>(std::clamp(std::floor((x - origin_.x()) / cell_), 0.0, nx_ - 1.0));
}
int DiscGrid::cell_y(double y) const {
  return static_cast<int>(std::clamp(std::floor((y - origin_.y()) / cell_), 0.0, ny_ - 1.0));
}

void DiscGrid::build(std::span<const PredictedDisc> discs, double cell_m, int max_cells_per_axis) {
  boxes_.resize(discs.size());
  unbounded_.clear();
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i = 0; i < discs.size(); ++i) {
    Box b{Vec2::Constant(std::numeric_limits<double>::infinity()),
          Vec2::Constant(-std::numeric_limits<double>::infinity())};
    bool finite = !discs[i].positions.empty();
    for (const Vec2& q : discs[i].positions) {
      finite = finite && q.allFinite();
      b.lo = b.lo.cwiseMin(q);
      b.hi = b.hi.cwiseMax(q);
    }
    if (!finite) b.lo = b.hi = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
    boxes_[i] = b;
    // A disc with a non-finite position is not indexed but reported by
    // every query, so that the problem's validation still sees it.
    if (!b.lo.allFinite() || !b.hi.allFinite()) {
      unbounded_.push_back(static_cast<int>(i));
      continue;
    }
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  stamp_.assign(discs.size(), 0);
  query_id_ = 0;
  if (discs.empty() || !lo.allFinite() || !hi.allFinite()) {
    nx_ = ny_ = 0;
    cell_start_.assign(1, 0);
    entries_.clear();
    return;
  }
  const double span = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  cell_ = std::max(cell_m, span / std::max(max_cells_per_axis, 1) + 1e-9);
  origin_ = lo;
  nx_ = static_cast<int>(std::floor((hi.x() - lo.x()) / cell_)) + 1;
  ny_ = static_cast<int>(std::floor((hi.y() - lo.y()) / cell_)) + 1;
  const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  cell_start_.assign(cells + 1, 0);
  // Two passes (count, then fill): every disc in every cell its box covers.
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 0; i < boxes_.size(); ++i) {
      if (!boxes_[i].lo.allFinite() || !boxes_[i].hi.allFinite()) continue;
      const int x0 = cell_x(boxes_[i].lo.x()), x1 = cell_x(boxes_[i].hi.x());
      const int y0 = cell_y(boxes_[i].lo.y()), y1 = cell_y(boxes_[i].hi.y());
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
          const std::size_t c = static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) +
                                static_cast<std::size_t>(x);
          if (pass == 0) {
            ++cell_start_[c + 1];
          } else {
            entries_[static_cast<std::size_t>(cell_start_[c]++)] = static_cast<int>(i);
          }
        }
      }
    }
    if (pass == 0) {
      for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
      entries_.resize(static_cast<std::size_t>(cell_start_[cells]));
    } else {
      // The fill advanced every start to the next cell's: shift back.
      for (std::size_t c = cells; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
      cell_start_[0] = 0;
    }
  }
}

void DiscGrid::query(const Vec2& center, double radius_m, std::vector<int>& out) {
  const std::size_t first = out.size();
  out.insert(out.end(), unbounded_.begin(), unbounded_.end());
  if (nx_ == 0 || !center.allFinite()) {
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
    return;
  }
  const Vec2 lo = center.array() - radius_m, hi = center.array() + radius_m;
  const Vec2 grid_hi = origin_ + Vec2(nx_ * cell_, ny_ * cell_);
  if (hi.x() < origin_.x() || hi.y() < origin_.y() || lo.x() > grid_hi.x() ||
      lo.y() > grid_hi.y()) {
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
    return;
  }
  ++query_id_;
  const double r2 = radius_m * radius_m;
  for (int y = cell_y(lo.y()); y <= cell_y(hi.y()); ++y) {
    for (int x = cell_x(lo.x()); x <= cell_x(hi.x()); ++x) {
      const std::size_t c =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(x);
      for (int e = cell_start_[c]; e < cell_start_[c + 1]; ++e) {
        const int i = entries_[static_cast<std::size_t>(e)];
        int& seen = stamp_[static_cast<std::size_t>(i)];
        if (seen == query_id_) continue;
        seen = query_id_;
        // Distance from the centre to the disc's box.
        const Box& b = boxes_[static_cast<std::size_t>(i)];
        const Vec2 d = (b.lo - center).cwiseMax(center - b.hi).cwiseMax(Vec2::Zero());
        if (d.squaredNorm() <= r2) out.push_back(i);
      }
    }
  }
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
}

namespace {
// Per thread, so that keep_reachable_discs stays allocation-free after its first call.
std::vector<double>& reach_scratch() {
  thread_local std::vector<double> reach;
  return reach;
}
}  // namespace

int keep_reachable_discs(MpcProblem& p, DiscGrid& grid, std::vector<int>& scratch) {
  const int h = p.horizon();
  const double v_max = std::max(std::abs(p.robot.speed_min_m_s), std::abs(p.robot.speed_max_m_s));
  const double step_reach = p.config.dt_s * v_max;
  // reach[j]: how far the robot can get in j steps. With a finite
  // acceleration limit its speed after k + 1 steps is at most
  // |v_{−1}| + (k + 1)·a·Δt; without one the paper's j·Δt·max|u1| (computed
  // as before, so that the answer is the same bit for bit).
  const double dv = p.robot.accel_limit_m_s2 * p.config.dt_s;
  const bool accel = std::isfinite(dv) && p.previous_input.allFinite();
  auto& reach = reach_scratch();
  reach.assign(static_cast<std::size_t>(std::max(h, 0)) + 1, 0.0);
  for (int j = 1; j <= h; ++j) {
    reach[static_cast<std::size_t>(j)] =
        accel ? reach[static_cast<std::size_t>(j - 1)] +
                    p.config.dt_s * std::min(v_max, std::abs(p.previous_input[0]) + j * dv)
              : j * step_reach;
  }
  double clear_max = p.robot.slow_radius_m;
  for (const PredictedDisc& f : p.persons) {
    clear_max = std::max(clear_max, p.robot.radius_m + f.radius_m + p.config.person_margin_m);
  }
  // A small tolerance: a disc exactly at the bound is kept.
  constexpr double kTol = 1e-9;
  const Vec2 x0 = p.x0.head<2>();
  grid.build(p.persons);
  scratch.clear();
  grid.query(x0, reach[static_cast<std::size_t>(std::max(h, 0))] + clear_max + kTol, scratch);
  std::size_t kept = 0;
  for (const int i : scratch) {
    PredictedDisc& f = p.persons[static_cast<std::size_t>(i)];
    const double clear =
        std::max(p.robot.slow_radius_m, p.robot.radius_m + f.radius_m + p.config.person_margin_m);
    // A disc of the wrong length or with a non-finite position is kept: the
    // solver's validation refuses the problem rather than the query hiding it.
    bool near = static_cast<int>(f.positions.size()) != h + 1;
    for (int j = 0; j <= h && j < static_cast<int>(f.positions.size()) && !near; ++j) {
      const double r = reach[static_cast<std::size_t>(j)] + clear + kTol;
      const Vec2& q = f.positions[static_cast<std::size_t>(j)];
      near = !q.allFinite() || (q - x0).squaredNorm() <= r * r;
    }
    if (!near) continue;
    if (static_cast<std::size_t>(i) != kept) std::swap(p.persons[kept], f);
    ++kept;
  }
  p.persons.resize(kept);
  return static_cast<int>(kept);
}

}  // namespace strata
