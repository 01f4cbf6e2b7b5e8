// The `social_force` person model: the social force model of Helbing &
// Molnár (1995) with the pedestrian interaction of Moussaïd et al. (2009),
// integrated by explicit Euler at the robot's Δt (a person's relaxation time,
// 0.5 s, is five such steps).
//
//   dv/dt = (v0·e − v)/τ + Σ_j f_ij + f_robot + f_wall,   |v| ≤ 1.3·v0
//
// f_ij (Moussaïd et al. 2009, eq. 2.2): with e_ij the direction from i to j,
// D = λ(v_i − v_j) + e_ij, t = D/|D|, B = γ|D|, θ the angle from e_ij to t
// and n the left normal of t,
//   f_ij = −A·exp(−d/B)·[exp(−(n'Bθ)²)·t + K·exp(−(nBθ)²)·n],
// K = −sign(θ), which turns i further to the side it already passes j on
// (and to the right when they meet head-on, θ = 0, as in right-hand
// walking). The robot, when the person sees it, is a body of the same kind
// whose distance is taken from its own edge (a larger disc repels from
// farther). Walls push along the distance field's gradient with the force
// of the potential U0·exp(−d/R) (Helbing & Molnár 1995).
//
// A person never enters a wall: a step that would bring its disc closer into
// an obstacle than it already is slides along the wall, or stops.

#include <algorithm>
#include <cmath>

#include "strata/hybrid/person.h"
#include "strata/hybrid/person_model.h"
#include "strata/world/distance_field.h"

namespace strata {
namespace {

class SocialForce final : public PersonModel {
 public:
  explicit SocialForce(const SocialForceParams& p) : p_(p) {}

  std::string_view name() const override { return "social_force"; }
  bool keeps_velocity() const override { return true; }

  WalkStep walk(const WalkState& s, const PersonSurroundings& env, double dt_s) const override {
    const Vec2 to = s.target - s.position;
    const double dist = to.norm();
    if (dist <= p_.arrival_radius_m)
      return {.position = s.position, .velocity = s.velocity, .arrived = true};
    Vec2 f = (to / dist * s.pace_m_s - s.velocity) / p_.relaxation_time_s;
    for (const PersonBody& o : env.others) {
      f += interaction(s.position, s.velocity, o.position, o.velocity, 0.0);
    }
    if (env.robot && s.sees_robot) {
      f += interaction(s.position, s.velocity, env.robot->position, env.robot->velocity,
                       std::max(0.0, env.robot->radius_m - s.radius_m));
    }
    if (env.walls != nullptr) {
      Vec2 grad = Vec2::Zero();
      const double d = env.walls->distance(s.position, &grad);
      const double g = grad.norm();
      if (g > 0.0) {
        f += grad / g * (p_.wall_strength_m2_s2 / p_.wall_range_m) * std::exp(-d / p_.wall_range_m);
      }
    }
    Vec2 v = s.velocity + f * dt_s;
    const double cap = p_.max_speed_factor * s.pace_m_s;
    if (v.norm() > cap) v *= cap / v.norm();
    Vec2 next = s.position + v * dt_s;
    if (env.walls != nullptr) next = keep_out_of_walls(*env.walls, s.position, next, s.radius_m);
    v = (next - s.position) / dt_s;
    return {.position = next,
            .velocity = v,
            .arrived = (s.target - next).norm() <= p_.arrival_radius_m};
  }

 private:
  Vec2 interaction(const Vec2& pi, const Vec2& vi, const Vec2& pj, const Vec2& vj,
                   double edge_m) const {
    const Vec2 diff = pj - pi;
    const double d = diff.norm() - edge_m;
    if (!(diff.norm() > 1e-9)) return Vec2::Zero();
    const Vec2 e = diff / diff.norm();
    const Vec2 big_d = p_.interaction_lambda * (vi - vj) + e;
    const double len = big_d.norm();
    if (!(len > 1e-9)) return Vec2::Zero();
    const Vec2 t = big_d / len;
    const Vec2 n(-t.y(), t.x());
    const double theta = std::atan2(e.x() * t.y() - e.y() * t.x(), e.dot(t));
    const double b = p_.interaction_gamma * len;
    const double k = theta > 0.0 ? -1.0 : 1.0;
    const double along = std::exp(-std::pow(p_.interaction_n_prime * b * theta, 2));
    const double side = std::exp(-std::pow(p_.interaction_n * b * theta, 2));
    return -p_.interaction_strength_m_s2 * std::exp(-std::max(d, 0.0) / b) *
           (along * t + k * side * n);
  }

  // The disc's clearance may not fall below min(0, its clearance now) at the
  // end of the step nor half-way: first the motion into the wall is taken
  // out (sliding), and if that is not enough the person stays.
  static Vec2 keep_out_of_walls(const DistanceField& walls, const Vec2& from, const Vec2& to,
                                double radius_m) {
    const double floor = std::min(0.0, walls.clearance(from, radius_m));
    const auto ok = [&](const Vec2& q) {
      return walls.clearance(q, radius_m) >= floor &&
             walls.clearance(0.5 * (from + q), radius_m) >= floor;
    };
    if (ok(to)) return to;
    Vec2 grad = Vec2::Zero();
    walls.distance(from, &grad);
    if (grad.norm() > 0.0) {
      const Vec2 n = grad / grad.norm();
      Vec2 step = to - from;
      const double into = step.dot(n);
      if (into < 0.0) step -= into * n;
      if (ok(from + step)) return from + step;
    }
    return from;
  }

  SocialForceParams p_;
};

}  // namespace

std::unique_ptr<PersonModel> make_social_force(const PersonParams& params) {
  return std::make_unique<SocialForce>(params.social_force);
}

}  // namespace strata
