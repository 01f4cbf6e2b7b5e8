#include "strata/hybrid/robot_automaton.h"

namespace strata {
namespace {

bool near_person(const Eigen::VectorXd& x, const SharedVariables& shared, double slow_radius_m) {
  const Eigen::VectorXd* persons = shared.find(kPersonPositionsVar);
  if (!persons) return false;
  const std::vector<Vec2> positions = unflatten_positions(*persons);
  return near_any_person(Vec2(x[0], x[1]), positions, slow_radius_m);
}

LocationFlow flow_of(RobotLocation z) {
  return [z](const Eigen::VectorXd& x, const Eigen::VectorXd& u, const SharedVariables&,
             double dt_s) -> Eigen::VectorXd {
    return robot_flow(z, RobotState(x[0], x[1], x[2]), RobotInput(u[0], u[1]), dt_s);
  };
}

}  // namespace

Eigen::VectorXd flatten_positions(std::span<const Vec2> positions) {
  Eigen::VectorXd flat(2 * static_cast<Eigen::Index>(positions.size()));
  for (std::size_t i = 0; i < positions.size(); ++i) {
    flat[static_cast<Eigen::Index>(2 * i)] = positions[i].x();
    flat[static_cast<Eigen::Index>(2 * i + 1)] = positions[i].y();
  }
  return flat;
}

std::vector<Vec2> unflatten_positions(const Eigen::VectorXd& flat) {
  std::vector<Vec2> out;
  out.reserve(static_cast<std::size_t>(flat.size() / 2));
  for (Eigen::Index i = 0; i + 1 < flat.size(); i += 2) out.emplace_back(flat[i], flat[i + 1]);
  return out;
}

HybridAutomaton make_robot_automaton(const RobotParams& params) {
  HybridAutomaton ha("robot", 3, 2);
  ha.set_input_bounds(params.input_min(), params.input_max());
  const double r = params.slow_radius_m;
  auto near = [r](const Eigen::VectorXd& x, const SharedVariables& s) {
    return near_person(x, s, r);
  };
  auto far = [r](const Eigen::VectorXd& x, const SharedVariables& s) {
    return !near_person(x, s, r);
  };
  // Declared in RobotLocation order, so the ids equal the enum values.
  ha.add_location({.name = "z1", .flow = flow_of(RobotLocation::kZ1), .invariant = far});
  ha.add_location({.name = "z2", .flow = flow_of(RobotLocation::kZ2), .invariant = near});
  ha.add_transition({.name = "slow_down", .from = kRobotZ1, .to = kRobotZ2, .guard = near});
  ha.add_transition({.name = "speed_up", .from = kRobotZ2, .to = kRobotZ1, .guard = far});
  return ha;
}

}  // namespace strata
