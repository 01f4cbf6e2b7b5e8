// The `route` person model: straight towards the waypoint at the drawn pace,
// landing exactly on it, blind to walls, persons and the robot (the first
// round's walker, the stress case).

#include "strata/hybrid/person.h"
#include "strata/hybrid/person_model.h"

namespace strata {
namespace {

class RouteWalker final : public PersonModel {
 public:
  std::string_view name() const override { return "route"; }

  WalkStep walk(const WalkState& s, const PersonSurroundings&, double dt_s) const override {
    const Vec2 to = s.target - s.position;
    const double reach = s.velocity.norm() * dt_s;
    if (to.norm() <= reach) return {.position = s.target, .velocity = s.velocity, .arrived = true};
    return {.position = s.position + s.velocity * dt_s, .velocity = s.velocity, .arrived = false};
  }
};

}  // namespace

std::unique_ptr<PersonModel> make_route_walker(const PersonParams&) {
  return std::make_unique<RouteWalker>();
}

}  // namespace strata
