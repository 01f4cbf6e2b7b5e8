// The `stop_and_go` person model: walks like `route` and stands while the
// robot's body is within alert_distance_m of its own in front of it (the
// "surprised" pedestrian of HuNavSim, Pérez-Higueras et al. 2023), then walks
// on once the robot has passed (is behind it or farther away).

#include <cmath>

#include "strata/hybrid/person.h"
#include "strata/hybrid/person_model.h"

namespace strata {
namespace {

class StopAndGo final : public PersonModel {
 public:
  explicit StopAndGo(double alert_distance_m) : alert_m_(alert_distance_m) {}

  std::string_view name() const override { return "stop_and_go"; }

  WalkStep walk(const WalkState& s, const PersonSurroundings&, double dt_s) const override {
    const Vec2 to = s.target - s.position;
    const double reach = s.velocity.norm() * dt_s;
    if (to.norm() <= reach) return {.position = s.target, .velocity = s.velocity, .arrived = true};
    return {.position = s.position + s.velocity * dt_s, .velocity = s.velocity, .arrived = false};
  }

  // "In front": the robot's centre lies ahead of the person along its way to
  // the waypoint (it stands, so its velocity gives no heading).
  bool halts_for_robot(const WalkState& s, const PersonSurroundings& env) const override {
    if (!env.robot) return false;
    const Vec2 way = s.target - s.position;
    if (way.norm() == 0.0) return false;
    const Vec2 to_robot = env.robot->position - s.position;
    const double gap = to_robot.norm() - s.radius_m - env.robot->radius_m;
    return gap < alert_m_ && to_robot.dot(way) > 0.0;
  }

 private:
  double alert_m_;
};

}  // namespace

std::unique_ptr<PersonModel> make_stop_and_go(const PersonParams& params) {
  return std::make_unique<StopAndGo>(params.alert_distance_m);
}

}  // namespace strata
