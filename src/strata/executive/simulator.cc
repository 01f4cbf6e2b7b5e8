#include "strata/executive/simulator.h"

#include "strata/hybrid/robot_automaton.h"

namespace strata {

WorldSimulator::WorldSimulator(const Scenario& scenario, std::uint64_t seed)
    : robot_params_(scenario.robot),
      robot_ha_(make_robot_automaton(scenario.robot)),
      sensing_rng_(Rng(seed).derive(0)),
      noise_m_(scenario.measurement_noise_m),
      dt_s_(scenario.control.dt_s) {
  const Rng root(seed);
  persons_.reserve(scenario.persons.size());
  for (std::size_t i = 0; i < scenario.persons.size(); ++i) {
    persons_.emplace_back(scenario.persons[i], root.derive(1 + i));
  }
  const Pose2& start = scenario.robot_start;
  robot_.x = Eigen::Vector3d(start.x, start.y, start.phi);
  shared_.set(kPersonPositionsVar, flatten_positions(person_positions()));
  // z1 and z2 partition X, so exactly one invariant holds.
  robot_.location = robot_ha_.initial_location(robot_.x, shared_).value_or(kRobotZ1);
}

std::vector<Vec2> WorldSimulator::person_positions() const {
  std::vector<Vec2> out;
  out.reserve(persons_.size());
  for (const PersonAutomaton& p : persons_) out.push_back(p.position());
  return out;
}

std::vector<Vec2> WorldSimulator::sense_person_positions() {
  std::vector<Vec2> out = person_positions();
  for (Vec2& p : out) {
    const double nx = sensing_rng_.normal(0.0, noise_m_);
    const double ny = sensing_rng_.normal(0.0, noise_m_);
    p += Vec2(nx, ny);
  }
  return out;
}

StepResult WorldSimulator::step(const RobotInput& u) {
  shared_.set(kPersonPositionsVar, flatten_positions(person_positions()));
  const StepResult result = robot_ha_.step(robot_, Eigen::VectorXd(u), shared_, dt_s_);
  for (PersonAutomaton& p : persons_) p.step(dt_s_);
  ++steps_;
  return result;
}

}  // namespace strata
