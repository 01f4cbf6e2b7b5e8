#include "strata/planning/abstraction.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

#include "strata/core/error.h"

namespace strata {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// The interpolated distance field has a gradient of norm at most √2 (each
// axis difference of neighbouring samples is at most one cell), so a disc
// with clearance c cannot touch an obstacle within c/√2 of travel.
constexpr double kLipschitz = 1.4143;

}  // namespace

AbstractionParams AbstractionParams::from(const PlanningConfig& c) {
  AbstractionParams p;
  p.cell_size_m = c.cell_size_m;
  p.heading_bins = c.heading_bins;
  p.primitive_time_s = c.primitive_time_s;
  p.speed_factor_m_s = c.speed_factor_m_s;
  p.turn_rate_factor_rad_s = c.turn_rate_factor_rad_s;
  p.integration_dt_s = c.integration_dt_s;
  p.position_samples = c.position_samples;
  p.heading_samples = c.heading_samples;
  p.step_reward = c.step_reward;
  p.obstacle_reward = c.obstacle_reward;
  p.kind = c.abstraction;
  p.merge_distance_m = c.merge_distance_m;
  p.merge_heading_rad = c.merge_heading_rad;
  return p;
}

namespace {

// A number as a user wrote it (%g: 0.35, 2, 1e+06), not std::to_string's 0.350000.
std::string plain_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

void AbstractionParams::check() const {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("abstraction: ") + what);
  };
  need(cell_size_m > 0 && std::isfinite(cell_size_m), "cell_size_m must be positive");
  need(heading_bins >= 1 && heading_bins <= 64, "heading_bins must lie in [1, 64]");
  need(primitive_time_s > 0 && std::isfinite(primitive_time_s),
       "primitive_time_s must be positive");
  need(integration_dt_s > 0 && std::isfinite(integration_dt_s),
       "integration_dt_s must be positive");
  if (!(primitive_time_s / integration_dt_s <= kMaxIntegrationStepsPerPrimitive)) {
    throw InputError({}, "planning.integration_dt_s",
                     "more than " +
                         std::to_string(static_cast<int>(kMaxIntegrationStepsPerPrimitive)) +
                         " integration steps per primitive (primitive_time_s / integration_dt_s)");
  }
  need(std::isfinite(speed_factor_m_s) && std::isfinite(turn_rate_factor_rad_s),
       "speed and turn-rate factors must be finite");
  need(position_samples >= 1 && position_samples <= 16, "position_samples must lie in [1, 16]");
  need(heading_samples >= 1 && heading_samples <= 16, "heading_samples must lie in [1, 16]");
  need(std::isfinite(step_reward) && std::isfinite(obstacle_reward), "rewards must be finite");
  need(kind == "grid" || kind == "lattice", "kind must be grid or lattice");
  need(merge_distance_m > 0 && std::isfinite(merge_distance_m),
       "merge_distance_m must be positive");
  need(merge_heading_rad > 0 && merge_heading_rad <= std::numbers::pi,
       "merge_heading_rad must lie in (0, π]");
}

Abstraction::Abstraction(const DistanceField& field, const RobotParams& robot,
                         const AbstractionParams& params)
    : Abstraction(field, robot, params, {}) {}

Abstraction::Abstraction(const DistanceField& field, const RobotParams& robot,
                         const AbstractionParams& params, std::span<const Pose2> seeds)
    : field_(&field), robot_(robot), params_(params) {
  params_.check();
  const OccupancyGrid& g = field.grid();
  if (g.size() == 0) throw InputError({}, "planning", "the map is empty");
  const double c = params_.cell_size_m;
  const double cols = std::floor(g.width_m() / c + 1e-9),
               rows = std::floor(g.height_m() / c + 1e-9);
  if (cols < 1 || rows < 1 || cols * rows > 64.0 * 1024 * 1024) {
    throw InputError({}, "planning.cell_size_m",
                     "cell size " + plain_number(c) + " m does not fit the " +
                         plain_number(g.width_m()) + " x " + plain_number(g.height_m()) +
                         " m map (" + plain_number(cols) + " x " + plain_number(rows) + " cells)");
  }
  columns_ = static_cast<int>(cols);
  rows_ = static_cast<int>(rows);
  origin_x_ = g.origin().x;
  origin_y_ = g.origin().y;
  cos_yaw_ = std::cos(g.origin().yaw);
  sin_yaw_ = std::sin(g.origin().yaw);
  substeps_ = std::max(
      1, static_cast<int>(std::lround(params_.primitive_time_s / params_.integration_dt_s)));
  cell_rank_.assign(static_cast<std::size_t>(columns_) * rows_, -1);
  for (int iy = 0; iy < rows_; ++iy) {
    for (int ix = 0; ix < columns_; ++ix) {
      const int lin = iy * columns_ + ix;
      if (field.disc_is_free(cell_center(lin), robot_.radius_m)) {
        cell_rank_[lin] = static_cast<int>(cell_index_.size());
        cell_index_.push_back(lin);
      }
    }
  }
  if (cell_index_.empty()) {
    throw InputError({}, "planning",
                     "no abstraction cell is drivable for a robot of radius " +
                         plain_number(robot_.radius_m) + " m");
  }
  // Each state keeps its successors, the learners a row of Q per time
  // layer: beyond a million states a build takes gigabytes.
  if (const double states = static_cast<double>(cell_index_.size()) * params_.heading_bins;
      states > kMaxAbstractionStates) {
    throw InputError({}, "planning.cell_size_m",
                     std::to_string(static_cast<long long>(states)) + " states (" +
                         std::to_string(cell_index_.size()) + " drivable cells x " +
                         std::to_string(params_.heading_bins) + " heading bins), more than " +
                         std::to_string(static_cast<long long>(kMaxAbstractionStates)) +
                         "; use larger cells or fewer heading bins");
  }
  if (is_lattice()) {
    build_lattice(seeds);
    return;
  }
  if (static_cast<double>(cell_index_.size()) * params_.heading_bins * kPrimitives.size() *
          params_.position_samples * params_.position_samples * params_.heading_samples >
      2.0e9) {
    throw InputError({}, "planning", "the abstraction would be too large for this map");
  }
  build();
}

Vec2 Abstraction::cell_center(int lin) const {
  const double lx = (lin % columns_ + 0.5) * params_.cell_size_m;
  const double ly = (lin / columns_ + 0.5) * params_.cell_size_m;
  return {origin_x_ + cos_yaw_ * lx - sin_yaw_ * ly, origin_y_ + sin_yaw_ * lx + cos_yaw_ * ly};
}

double Abstraction::heading_center(int bin) const {
  return wrap_angle(kTwoPi * bin / params_.heading_bins);
}

int Abstraction::cell_linear_of(const Vec2& p) const {
  const double dx = p.x() - origin_x_, dy = p.y() - origin_y_;
  const double lx = (cos_yaw_ * dx + sin_yaw_ * dy) / params_.cell_size_m;
  const double ly = (-sin_yaw_ * dx + cos_yaw_ * dy) / params_.cell_size_m;
  if (!(lx >= 0 && ly >= 0 && lx < columns_ && ly < rows_)) return -1;
  return static_cast<int>(ly) * columns_ + static_cast<int>(lx);
}

StateId Abstraction::state_of(const Pose2& pose) const {
  if (is_lattice()) {
    if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.phi) ||
        !field_->disc_is_free(pose.position(), robot_.radius_m)) {
      return kNoState;
    }
    return lattice_find(pose, 2.0);
  }
  const int lin = cell_linear_of(pose.position());
  if (lin < 0 || cell_rank_[lin] < 0 || !std::isfinite(pose.phi)) return kNoState;
  const double w = kTwoPi / params_.heading_bins;
  double phi = std::fmod(pose.phi, kTwoPi);
  if (phi < 0) phi += kTwoPi;
  const int bin = static_cast<int>(std::floor(phi / w + 0.5)) % params_.heading_bins;
  return cell_rank_[lin] * params_.heading_bins + bin;
}

StateId Abstraction::nearest_state(const Pose2& pose) const {
  if (const StateId s = state_of(pose); s != kNoState) return s;
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.phi)) return kNoState;
  if (is_lattice()) {
    if (const StateId s = lattice_find(pose, 2.0); s != kNoState) return s;
    // Far from every representative: the nearest one, position first (in
    // merge distances) and heading second; ties to the older state.
    StateId best = kNoState;
    double best_d = std::numeric_limits<double>::infinity();
    const double md2 = params_.merge_distance_m * params_.merge_distance_m;
    const auto consider = [&](StateId s) {
      // d ≥ dp², so a state whose position alone is farther than the best d
      // cannot win; the slack covers the rounding of this cheaper bound.
      if ((reps_[s].position() - pose.position()).squaredNorm() > best_d * md2 * (1.0 + 1e-6)) {
        return;
      }
      const double dp = (reps_[s].position() - pose.position()).norm() / params_.merge_distance_m;
      const double dh = std::abs(wrap_angle(reps_[s].phi - pose.phi)) / params_.merge_heading_rad;
      if (const double d = dp * dp + dh * dh; d < best_d || (d == best_d && s < best)) {
        best_d = d;
        best = s;
      }
    };
    // The buckets around the pose first give a small bound for the rest.
    const int cx = bucket_column(pose.x), cy = bucket_row(pose.y);
    for (int iy = std::max(cy - 1, 0); iy <= std::min(cy + 1, bucket_rows_ - 1); ++iy) {
      for (int ix = std::max(cx - 1, 0); ix <= std::min(cx + 1, bucket_columns_ - 1); ++ix) {
        for (StateId s = bucket_head_[static_cast<std::size_t>(iy) * bucket_columns_ + ix];
             s != kNoState; s = bucket_next_[s]) {
          consider(s);
        }
      }
    }
    for (StateId s = 0; s < static_cast<StateId>(reps_.size()); ++s) consider(s);
    return best == kNoState ? 0 : best;
  }
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t r = 0; r < cell_index_.size(); ++r) {
    const double d = (cell_center(cell_index_[r]) - pose.position()).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(r);
    }
  }
  const double w = kTwoPi / params_.heading_bins;
  double phi = std::fmod(pose.phi, kTwoPi);
  if (phi < 0) phi += kTwoPi;
  return best * params_.heading_bins +
         static_cast<int>(std::floor(phi / w + 0.5)) % params_.heading_bins;
}

std::vector<StateId> Abstraction::states_of_cell(int lin) const {
  std::vector<StateId> out;
  if (is_lattice()) {
    if (lin >= 0 && lin < static_cast<int>(reps_.size())) out.push_back(lin);
    return out;
  }
  if (lin < 0 || lin >= static_cast<int>(cell_rank_.size()) || cell_rank_[lin] < 0) return out;
  for (int h = 0; h < params_.heading_bins; ++h)
    out.push_back(cell_rank_[lin] * params_.heading_bins + h);
  return out;
}

std::vector<StateId> Abstraction::states_near(const Vec2& p, double radius_m) const {
  std::vector<StateId> out;
  if (is_lattice()) {
    for (StateId s = 0; s < static_cast<StateId>(reps_.size()); ++s) {
      if ((reps_[s].position() - p).norm() <= radius_m) out.push_back(s);
    }
    return out;
  }
  const int own = cell_linear_of(p);
  for (std::size_t r = 0; r < cell_index_.size(); ++r) {
    const int lin = cell_index_[r];
    if (lin == own || (cell_center(lin) - p).norm() <= radius_m) {
      for (int h = 0; h < params_.heading_bins; ++h) {
        out.push_back(static_cast<StateId>(r) * params_.heading_bins + h);
      }
    }
  }
  return out;
}

RobotInput Abstraction::input(ActionId a) const {
  return {kPrimitives[a].u1 * params_.speed_factor_m_s,
          kPrimitives[a].u2 * params_.turn_rate_factor_rad_s};
}

Pose2 Abstraction::representative(StateId s) const {
  if (is_lattice()) return reps_[s];
  const Vec2 c = state_center(s);
  return {c.x(), c.y(), heading_center(heading_of_state(s))};
}

double Abstraction::grounding_error(const GroundedPlan& plan) const {
  double worst = 0.0;
  for (std::size_t i = 0; i < plan.states.size() && i < plan.poses.size(); ++i) {
    if (plan.states[i] == kNoState) continue;
    worst = std::max(worst, (plan.poses[i].position() - state_center(plan.states[i])).norm());
  }
  return worst;
}

std::vector<Pose2> Abstraction::sample_poses(StateId s) const {
  if (is_lattice()) return {reps_[s]};
  const Vec2 centre = state_center(s);
  const double w = kTwoPi / params_.heading_bins;
  const double phi0 = heading_center(heading_of_state(s));
  const int n = params_.position_samples, m = params_.heading_samples;
  const double c = params_.cell_size_m;
  std::vector<Pose2> out;
  for (int j = 0; j < m; ++j) {
    const double phi = wrap_angle(phi0 + ((j + 0.5) / m - 0.5) * w);
    for (int iy = 0; iy < n; ++iy) {
      for (int ix = 0; ix < n; ++ix) {
        const double lx = ((ix + 0.5) / n - 0.5) * c, ly = ((iy + 0.5) / n - 0.5) * c;
        const Vec2 p = centre + Vec2(cos_yaw_ * lx - sin_yaw_ * ly, sin_yaw_ * lx + cos_yaw_ * ly);
        // A sample whose own disc is not free is no pose the robot can be in.
        if (field_->disc_is_free(p, robot_.radius_m)) out.push_back({p.x(), p.y(), phi});
      }
    }
  }
  if (out.empty()) out.push_back({centre.x(), centre.y(), phi0});
  return out;
}

PrimitiveOutcome Abstraction::simulate_swept(const Pose2& from, ActionId a) const {
  const RobotInput u = input(a);
  // robot_flow's Euler step in z1, x' = x + k·(sin φ, cos φ)·u1, φ' = φ + k·u2,
  // written out with the same arithmetic so that the end poses are the same
  // to the last bit: a straight primitive keeps its heading (one sin/cos),
  // a turn on the spot keeps its position (none).
  const double k = location_speed_factor(RobotLocation::kZ1) * substep_s();
  // The chord of every step is k·|u1| long (a bound on the distance between
  // two vertices is all that the tracing below needs).
  const double step = std::abs(k * u[0]);
  double px = from.x, py = from.y, phi = from.phi;
  double sin_phi = std::sin(phi), cos_phi = std::cos(phi);
  PrimitiveOutcome out;
  // Sphere tracing as in build(): a lookup only once the travel since the
  // last one could have used up its clearance.
  double travelled = 0.0;
  double safe_until = field_->clearance(from.position(), robot_.radius_m) / kLipschitz;
  if (safe_until < 0) out.hit = true;
  for (int i = 0; i < substeps_ && !out.hit; ++i) {
    if (u[0] != 0.0) {
      if (u[1] != 0.0 && i > 0) {
        sin_phi = std::sin(phi);
        cos_phi = std::cos(phi);
      }
      px = px + k * sin_phi * u[0];
      py = py + k * cos_phi * u[0];
    }
    phi = phi + k * u[1];
    travelled += step;
    if (travelled < safe_until) continue;
    const double cl = field_->clearance(Vec2(px, py), robot_.radius_m);
    if (cl < 0) out.hit = true;
    safe_until = travelled + cl / kLipschitz;
  }
  out.end = {px, py, wrap_angle(phi)};
  return out;
}

PrimitiveOutcome Abstraction::simulate(const Pose2& from, ActionId a,
                                       std::vector<Pose2>* trajectory) const {
  const RobotInput u = input(a);
  const double h = substep_s();
  RobotState x(from.x, from.y, from.phi);
  PrimitiveOutcome out;
  for (int i = 0; i < substeps_; ++i) {
    x = robot_flow(RobotLocation::kZ1, x, u, h);
    if (trajectory) trajectory->push_back({x[0], x[1], x[2]});
    if (!field_->disc_is_free(Vec2(x[0], x[1]), robot_.radius_m)) out.hit = true;
  }
  out.end = {x[0], x[1], x[2]};
  out.state = state_of(out.end);
  if (out.state == kNoState) out.hit = true;
  return out;
}

void Abstraction::build() {
  const int nb = params_.heading_bins, m = params_.heading_samples, n = params_.position_samples;
  const int na = static_cast<int>(kPrimitives.size());
  const int ns = substeps_;
  const double h = substep_s();
  const double radius = robot_.radius_m;
  // The flow is invariant under translation, so each (heading bin, heading
  // sample, action) has one relative path; only its offsets are integrated.
  struct Vertex {
    double dx, dy, phi, travelled;
  };
  std::vector<Vertex> rel(static_cast<std::size_t>(nb) * m * na * ns);
  const double w = kTwoPi / nb;
  for (int b = 0; b < nb; ++b) {
    for (int j = 0; j < m; ++j) {
      const double phi0 = wrap_angle(heading_center(b) + ((j + 0.5) / m - 0.5) * w);
      for (int a = 0; a < na; ++a) {
        const RobotInput u = input(a);
        RobotState x(0.0, 0.0, phi0);
        double travelled = 0.0;
        Vertex* out = &rel[((static_cast<std::size_t>(b) * m + j) * na + a) * ns];
        for (int i = 0; i < ns; ++i) {
          const RobotState nx = robot_flow(RobotLocation::kZ1, x, u, h);
          travelled += std::hypot(nx[0] - x[0], nx[1] - x[1]);
          x = nx;
          out[i] = {x[0], x[1], x[2], travelled};
        }
      }
    }
  }
  // Offsets of the position samples inside a cell, in the world frame.
  std::vector<Vec2> offsets;
  const double c = params_.cell_size_m;
  for (int iy = 0; iy < n; ++iy) {
    for (int ix = 0; ix < n; ++ix) {
      const double lx = ((ix + 0.5) / n - 0.5) * c, ly = ((iy + 0.5) / n - 0.5) * c;
      offsets.emplace_back(cos_yaw_ * lx - sin_yaw_ * ly, sin_yaw_ * lx + cos_yaw_ * ly);
    }
  }

  const int num_states = num_drivable_cells() * nb;
  TransitionSystemBuilder builder(num_states, na);
  for (ActionId a = 0; a < na; ++a) builder.set_action_name(a, kPrimitives[a].name);
  builder.reserve(static_cast<std::size_t>(num_states) * na * 3);
  // Outcome counts of one (state, action): successor (kNoState = hit) → samples.
  std::vector<std::pair<StateId, int>> counts;
  std::vector<Vec2> starts;
  std::vector<double> start_clearance;
  const double wrap_w = kTwoPi / nb;
  for (int rank = 0; rank < num_drivable_cells(); ++rank) {
    const Vec2 centre = cell_center(cell_index_[rank]);
    starts.clear();
    start_clearance.clear();
    for (const Vec2& o : offsets) {
      const Vec2 p = centre + o;
      const double cl = field_->clearance(p, radius);
      if (cl >= 0) {
        starts.push_back(p);
        start_clearance.push_back(cl);
      }
    }
    if (starts.empty()) {
      starts.push_back(centre);
      start_clearance.push_back(field_->clearance(centre, radius));
    }
    for (int b = 0; b < nb; ++b) {
      const StateId s = rank * nb + b;
      for (int a = 0; a < na; ++a) {
        counts.clear();
        int total = 0;
        for (int j = 0; j < m; ++j) {
          const Vertex* path = &rel[((static_cast<std::size_t>(b) * m + j) * na + a) * ns];
          for (std::size_t k = 0; k < starts.size(); ++k) {
            const Vec2& p0 = starts[k];
            // Sphere tracing along the integration vertices: a vertex needs a
            // distance lookup only once the travel since the last lookup
            // could have used up that lookup's clearance.
            bool hit = false;
            double safe_until = start_clearance[k] / kLipschitz;
            for (int i = 0; i < ns; ++i) {
              if (path[i].travelled < safe_until) continue;
              const double cl = field_->clearance(p0 + Vec2(path[i].dx, path[i].dy), radius);
              if (cl < 0) {
                hit = true;
                break;
              }
              safe_until = path[i].travelled + cl / kLipschitz;
            }
            StateId next = kNoState;
            if (!hit) {
              const Vertex& e = path[ns - 1];
              const int lin = cell_linear_of(p0 + Vec2(e.dx, e.dy));
              if (lin >= 0 && cell_rank_[lin] >= 0) {
                double phi = std::fmod(e.phi, kTwoPi);
                if (phi < 0) phi += kTwoPi;
                const int bin = static_cast<int>(std::floor(phi / wrap_w + 0.5)) % nb;
                next = cell_rank_[lin] * nb + bin;
              }
            }
            ++total;
            auto it = std::find_if(counts.begin(), counts.end(),
                                   [next](const auto& cnt) { return cnt.first == next; });
            if (it == counts.end()) {
              counts.emplace_back(next, 1);
            } else {
              ++it->second;
            }
          }
        }
        std::sort(counts.begin(), counts.end());
        for (const auto& [next, count] : counts) {
          const double p = static_cast<double>(count) / total;
          if (next == kNoState) {
            builder.add(s, a, s, p, params_.obstacle_reward);
          } else {
            builder.add(s, a, next, p, params_.step_reward);
          }
        }
      }
    }
  }
  system_ = std::move(builder).build(1e-9);
}

int Abstraction::bucket_column(double x) const {
  const double c = std::floor((x - bucket_x0_) / bucket_m_);
  return static_cast<int>(std::clamp(c, 0.0, static_cast<double>(bucket_columns_ - 1)));
}

int Abstraction::bucket_row(double y) const {
  const double r = std::floor((y - bucket_y0_) / bucket_m_);
  return static_cast<int>(std::clamp(r, 0.0, static_cast<double>(bucket_rows_ - 1)));
}

StateId Abstraction::lattice_find(const Pose2& pose, double reach, StateId exclude) const {
  const double d = params_.merge_distance_m;
  // Every state within `reach` merge distances lies in these buckets; which
  // of them are near enough is decided per state, so the result does not
  // depend on the buckets.
  const double span = reach * d;
  const double far2 = span * span * (1.0 + 1e-6);
  const int x_first = bucket_column(pose.x - span), x_last = bucket_column(pose.x + span);
  const int y_first = bucket_row(pose.y - span), y_last = bucket_row(pose.y + span);
  StateId best = kNoState;
  double best_d = std::numeric_limits<double>::infinity();
  for (int iy = y_first; iy <= y_last; ++iy) {
    for (int ix = x_first; ix <= x_last; ++ix) {
      for (StateId s = bucket_head_[static_cast<std::size_t>(iy) * bucket_columns_ + ix];
           s != kNoState; s = bucket_next_[s]) {
        if (s == exclude) continue;
        // A cheap test first that only drops states well beyond reach; the
        // exact tests below decide.
        const double dx = reps_[s].x - pose.x, dy = reps_[s].y - pose.y;
        if (dx * dx + dy * dy > far2) continue;
        const double ep = (reps_[s].position() - pose.position()).norm() / d;
        if (ep > reach) continue;
        const double eh = std::abs(wrap_angle(reps_[s].phi - pose.phi)) / params_.merge_heading_rad;
        if (eh > reach) continue;
        // Ties go to the older state: the order of the build, deterministic.
        if (const double e = ep * ep + eh * eh; e < best_d || (e == best_d && s < best)) {
          best_d = e;
          best = s;
        }
      }
    }
  }
  return best;
}

void Abstraction::build_lattice(std::span<const Pose2> seeds) {
  reps_.clear();
  bucket_next_.clear();
  // The buckets cover the map's bounding box (a rotated map's too), one
  // merge distance wide, coarser only if that would take more than 2^22
  // buckets (16 MB), plus one on each side.
  const OccupancyGrid& g = field_->grid();
  double x_lo = origin_x_, x_hi = origin_x_, y_lo = origin_y_, y_hi = origin_y_;
  for (const auto& [lx, ly] : {std::pair{g.width_m(), 0.0}, std::pair{0.0, g.height_m()},
                               std::pair{g.width_m(), g.height_m()}}) {
    const double x = origin_x_ + cos_yaw_ * lx - sin_yaw_ * ly;
    const double y = origin_y_ + sin_yaw_ * lx + cos_yaw_ * ly;
    x_lo = std::min(x_lo, x);
    x_hi = std::max(x_hi, x);
    y_lo = std::min(y_lo, y);
    y_hi = std::max(y_hi, y);
  }
  constexpr double kMaxBuckets = 4194304.0;
  bucket_m_ =
      std::max(params_.merge_distance_m, std::sqrt((x_hi - x_lo) * (y_hi - y_lo) / kMaxBuckets));
  bucket_x0_ = x_lo - bucket_m_;
  bucket_y0_ = y_lo - bucket_m_;
  bucket_columns_ = static_cast<int>(std::ceil((x_hi - x_lo) / bucket_m_)) + 2;
  bucket_rows_ = static_cast<int>(std::ceil((y_hi - y_lo) / bucket_m_)) + 2;
  bucket_head_.assign(static_cast<std::size_t>(bucket_columns_) * bucket_rows_, kNoState);
  auto add_state = [&](const Pose2& p) {
    const StateId id = static_cast<StateId>(reps_.size());
    reps_.push_back({p.x, p.y, wrap_angle(p.phi)});
    StateId& head = bucket_head_[static_cast<std::size_t>(bucket_row(p.y)) * bucket_columns_ +
                                 bucket_column(p.x)];
    bucket_next_.push_back(head);
    head = id;
    return id;
  };
  for (const Pose2& p : seeds) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.phi)) continue;
    if (!field_->disc_is_free(p.position(), robot_.radius_m)) continue;
    if (lattice_find(p, 1.0) == kNoState) add_state(p);
  }
  if (reps_.empty()) {
    throw InputError({}, "planning",
                     "the lattice has no seed pose where the robot's disc is free (start and "
                     "task places' approach poses)");
  }
  struct Edge {
    StateId from;
    ActionId action;
    StateId to;
    bool hit;
  };
  std::vector<Edge> edges;
  const int na = static_cast<int>(kPrimitives.size());
  // Breadth first from the seeds: states get their ids in the order they are
  // found, so the same map and seeds give the same Σ.
  for (StateId s = 0; s < static_cast<StateId>(reps_.size()); ++s) {
    const Pose2 from = reps_[s];
    for (ActionId a = 0; a < na; ++a) {
      const PrimitiveOutcome o = simulate_swept(from, a);
      if (o.hit) {
        edges.push_back({s, a, s, true});
        continue;
      }
      // A primitive that does not hit has moved the robot: it never merges
      // back into its own state (a step no longer than the merge distance
      // would otherwise be a self-loop).
      StateId t = lattice_find(o.end, 1.0, s);
      if (t == kNoState) {
        if (static_cast<double>(reps_.size()) >= kMaxAbstractionStates) {
          throw InputError({}, "planning.merge_distance_m",
                           "the lattice exceeds " +
                               std::to_string(static_cast<long long>(kMaxAbstractionStates)) +
                               " states; use larger merge tolerances");
        }
        t = add_state(o.end);
      }
      edges.push_back({s, a, t, false});
    }
  }
  TransitionSystemBuilder builder(static_cast<int>(reps_.size()), na);
  for (ActionId a = 0; a < na; ++a) builder.set_action_name(a, kPrimitives[a].name);
  builder.reserve(edges.size());
  for (const Edge& e : edges) {
    builder.add(e.from, e.action, e.to, 1.0, e.hit ? params_.obstacle_reward : params_.step_reward);
  }
  system_ = std::move(builder).build(1e-9);
}

std::vector<Pose2> lattice_seeds(const Pose2& robot_start, std::span<const Place> places) {
  std::vector<Pose2> out{robot_start};
  for (const Place& p : places) out.push_back(p.approach);
  return out;
}

std::vector<RobotState> reference_trajectory(const Abstraction& abstraction, const Pose2& start,
                                             std::span<const ActionId> plan) {
  std::vector<RobotState> out;
  RobotState x(start.x, start.y, start.phi);
  out.push_back(x);
  const double h = abstraction.substep_s();
  for (ActionId a : plan) {
    const RobotInput u = abstraction.input(a);
    for (int i = 0; i < abstraction.substeps(); ++i) {
      x = robot_flow(RobotLocation::kZ1, x, u, h);
      out.push_back(x);
    }
  }
  return out;
}

namespace {

// The pose one grounded search node holds, and how it was reached.
struct SearchNode {
  Pose2 pose;
  StateId state = kNoState;
  int parent = -1;
  ActionId action = -1;
  int depth = 0;
  double cost = 0.0;  // −(reward so far): steps and person penalties
};

// Best-first search over the continuous poses that primitives reach from
// `start`, one pose per state (the first expanded), ordered by cost so far
// plus the table's value-to-go. Following the greedy policy from a pose whose
// heading lies far from its bin's centre can cycle: the continuous outcome of
// the greedy primitive is not the successor Σ's values assumed (a turn left
// and a turn right in turn, for ever). The search tries every primitive
// instead, and returns the cheapest grounded sequence it finds to a goal.
GroundedPlan search_grounded_plan(const Abstraction& abstraction, const PlanningProblem& problem,
                                  std::span<const double> q, const Pose2& start,
                                  std::span<const std::uint8_t> refused) {
  GroundedPlan plan;
  const TransitionSystem& ts = *problem.system;
  const int na = ts.num_actions();
  const int layers = static_cast<int>(q.size() / (static_cast<std::size_t>(ts.num_states()) * na));
  auto value_to_go = [&](StateId s, int k) {
    const double* qs = q.data() + q_layer_offset(k, layers, ts.num_states(), na) +
                       static_cast<std::size_t>(s) * na;
    double best = -std::numeric_limits<double>::infinity();
    for (ActionId a : ts.available_actions(s)) best = std::max(best, qs[a]);
    return std::isfinite(best) ? std::max(0.0, -best) : 0.0;
  };
  std::vector<SearchNode> nodes;
  std::vector<std::uint8_t> expanded(static_cast<std::size_t>(ts.num_states()), 0);
  using Entry = std::pair<double, int>;  // (cost + value-to-go, node): ties by node, deterministic
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  nodes.push_back({.pose = start, .state = abstraction.state_of(start)});
  open.push({value_to_go(nodes[0].state, 0), 0});
  int goal_node = -1;
  while (!open.empty()) {
    const int i = open.top().second;
    open.pop();
    const SearchNode n = nodes[i];
    if (ts.is_goal(n.state)) {
      goal_node = i;
      break;
    }
    if (expanded[n.state] || n.depth >= problem.max_steps) continue;
    expanded[n.state] = 1;
    for (ActionId a : ts.available_actions(n.state)) {
      const PrimitiveOutcome o = abstraction.simulate(n.pose, a);
      if (o.hit || o.state == kNoState || refused[o.state] || expanded[o.state]) continue;
      const double cost = n.cost - abstraction.params().step_reward +
                          (problem.penalties ? problem.penalties->at(n.depth + 1, o.state) : 0.0);
      nodes.push_back({.pose = o.end,
                       .state = o.state,
                       .parent = i,
                       .action = a,
                       .depth = n.depth + 1,
                       .cost = cost});
      open.push({cost + value_to_go(o.state, n.depth + 1), static_cast<int>(nodes.size()) - 1});
    }
  }
  if (goal_node < 0) {
    plan.message = "no sequence of primitives from the pose reaches the goal within " +
                   std::to_string(problem.max_steps) + " actions";
    return plan;
  }
  for (int i = goal_node; i >= 0; i = nodes[i].parent) {
    plan.states.push_back(nodes[i].state);
    plan.poses.push_back(nodes[i].pose);
    if (nodes[i].parent >= 0) plan.actions.push_back(nodes[i].action);
  }
  std::reverse(plan.states.begin(), plan.states.end());
  std::reverse(plan.poses.begin(), plan.poses.end());
  std::reverse(plan.actions.begin(), plan.actions.end());
  plan.total_reward = -nodes[goal_node].cost;
  plan.reached_goal = true;
  return plan;
}

}  // namespace

GroundedPlan ground_greedy_plan(const Abstraction& abstraction, const PlanningProblem& problem,
                                std::span<const double> q, const Pose2& start) {
  GroundedPlan plan;
  const TransitionSystem& ts = *problem.system;
  std::vector<std::uint8_t> refused(ts.forbidden_mask().begin(), ts.forbidden_mask().end());
  for (StateId b : problem.blocked) refused[b] = 1;
  Pose2 pose = start;
  StateId s = abstraction.state_of(pose);
  if (s == kNoState) {
    plan.message = "the start pose is not in a drivable cell";
    return plan;
  }
  plan.states.push_back(s);
  plan.poses.push_back(pose);
  const int na = ts.num_actions();
  std::vector<ActionId> order;
  for (int k = 0; k < problem.max_steps; ++k) {
    if (ts.is_goal(s)) {
      plan.reached_goal = true;
      return plan;
    }
    order.assign(ts.available_actions(s).begin(), ts.available_actions(s).end());
    const int layers =
        static_cast<int>(q.size() / (static_cast<std::size_t>(ts.num_states()) * na));
    const double* qs = q.data() + q_layer_offset(k, layers, ts.num_states(), na) +
                       static_cast<std::size_t>(s) * na;
    std::stable_sort(order.begin(), order.end(),
                     [qs](ActionId x, ActionId y) { return qs[x] > qs[y]; });
    bool moved = false;
    for (ActionId a : order) {
      const PrimitiveOutcome o = abstraction.simulate(pose, a);
      if (o.hit || refused[o.state]) continue;
      pose = o.end;
      s = o.state;
      plan.actions.push_back(a);
      plan.states.push_back(s);
      plan.poses.push_back(pose);
      plan.total_reward += abstraction.params().step_reward -
                           (problem.penalties ? problem.penalties->at(k + 1, s) : 0.0);
      moved = true;
      break;
    }
    if (!moved) break;
  }
  if (ts.is_goal(s)) {
    plan.reached_goal = true;
    return plan;
  }
  // The greedy walk is stuck or cycles (see search_grounded_plan): search.
  GroundedPlan searched = search_grounded_plan(abstraction, problem, q, start, refused);
  if (searched.reached_goal) return searched;
  plan.message = searched.message;
  return plan;
}

}  // namespace strata
