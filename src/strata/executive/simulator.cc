#include "strata/executive/simulator.h"

#include <cmath>
#include <limits>
#include <string>

#include "strata/core/error.h"
#include "strata/hybrid/robot_automaton.h"

namespace strata {
namespace {

constexpr int kStartDraws = 1000;

// A point uniformly along the route (its legs, the closing one of a loop
// included) and the index of the waypoint that leg walks to.
std::pair<Vec2, int> point_on_route(const PersonSpec& p, Rng& rng) {
  const std::size_t n = p.route.size();
  const std::size_t legs = p.loop ? n : n - 1;
  double total = 0.0;
  for (std::size_t k = 0; k < legs; ++k) total += (p.route[(k + 1) % n] - p.route[k]).norm();
  double at = rng.uniform01() * total;
  for (std::size_t k = 0; k < legs; ++k) {
    const Vec2& a = p.route[k];
    const Vec2& b = p.route[(k + 1) % n];
    const double len = (b - a).norm();
    if (at <= len || k + 1 == legs) {
      const double f = len > 0.0 ? std::min(1.0, at / len) : 0.0;
      return {a + (b - a) * f, static_cast<int>((k + 1) % n)};
    }
    at -= len;
  }
  return {p.route.front(), 0};
}

// The bodies of the persons present at t_k, as the robot's guards read them.
Eigen::VectorXd present_positions(std::span<const PersonAutomaton> persons) {
  std::vector<Vec2> out;
  for (const PersonAutomaton& p : persons) {
    if (p.present()) out.push_back(p.position());
  }
  return flatten_positions(out);
}

}  // namespace

WorldSimulator::WorldSimulator(const Scenario& scenario, std::uint64_t seed, double horizon_s)
    : robot_params_(scenario.robot),
      robot_ha_(make_robot_automaton(scenario.robot)),
      sensing_rng_(Rng(seed).derive(0)),
      crowd_start_s_(std::numeric_limits<double>::quiet_NaN()),
      noise_m_(scenario.measurement_noise_m),
      dt_s_(scenario.control.dt_s) {
  const Rng root(seed);
  walls_ = &scenario.distance_field;
  const Pose2& start = scenario.robot_start;
  persons_.reserve(scenario.persons.size());
  for (std::size_t i = 0; i < scenario.persons.size(); ++i) {
    const PersonSpec& spec = scenario.persons[i];
    persons_.emplace_back(spec, root.derive(1 + i));
    const auto clear = [&](const Vec2& q) {
      const double reach = (robot_params_.speed_max_m_s + spec.speed_max_m_s) * dt_s_;
      if ((q - start.position()).norm() < robot_params_.radius_m + spec.radius_m + reach) {
        return false;
      }
      for (std::size_t j = 0; j < i; ++j) {
        const double rj = scenario.persons[j].radius_m;
        const double reach_j = (scenario.persons[j].speed_max_m_s + spec.speed_max_m_s) * dt_s_;
        if ((q - persons_[j].position()).norm() < rj + spec.radius_m + reach_j) return false;
      }
      return true;
    };
    if (clear(persons_.back().position())) continue;
    Rng draw = root.derive(1 + i).derive(2);
    bool placed = false;
    for (int t = 0; t < kStartDraws && !placed; ++t) {
      const auto [q, target] = point_on_route(spec, draw);
      if (clear(q)) {
        persons_.back().start_at(q, target);
        placed = true;
      }
    }
    if (!placed) {
      throw InputError({scenario.source, 0, 0}, "persons",
                       "no point of the route of '" + spec.name +
                           "' is clear of the robot's start and the other persons");
    }
  }
  if (scenario.crowd) {
    const double horizon = horizon_s > 0.0 ? horizon_s : scenario.duration_s;
    const Rng crowd = root.derive(kCrowdStream);
    crowd_start_s_ = draw_crowd_start_s(*scenario.crowd, horizon, crowd);
    std::vector<PersonParams> recorded = crowd_persons(*scenario.crowd, crowd_start_s_, horizon);
    for (std::size_t j = 0; j < recorded.size(); ++j) {
      persons_.emplace_back(std::move(recorded[j]), crowd.derive(1 + j));
    }
  }
  robot_.x = Eigen::Vector3d(start.x, start.y, start.phi);
  shared_.set(kPersonPositionsVar, present_positions(persons_));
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
  for (std::size_t i = 0; i < out.size(); ++i) {
    Vec2& p = out[i];
    if (!persons_[i].present()) {
      p = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    const double nx = sensing_rng_.normal(0.0, noise_m_);
    const double ny = sensing_rng_.normal(0.0, noise_m_);
    p += Vec2(nx, ny);
  }
  return out;
}

StepResult WorldSimulator::step(const RobotInput& u) {
  shared_.set(kPersonPositionsVar, present_positions(persons_));
  const PersonBody robot{.position = robot_pose().position(),
                         .velocity = robot_velocity_,
                         .radius_m = robot_params_.radius_m};
  input_ = limit_input_rate(robot_params_, input_, u, dt_s_);
  StepResult result = robot_ha_.step(robot_, Eigen::VectorXd(input_), shared_, dt_s_);
  result.input_saturated = result.input_saturated || (input_.array() != u.array()).any();
  robot_velocity_ = (robot_pose().position() - robot.position) / dt_s_;
  bodies_.clear();
  for (const PersonAutomaton& p : persons_) {
    bodies_.push_back(
        {.position = p.position(), .velocity = p.velocity(), .radius_m = p.params().radius_m});
  }
  for (std::size_t i = 0; i < persons_.size(); ++i) {
    others_.clear();
    for (std::size_t j = 0; j < bodies_.size(); ++j) {
      if (j != i && persons_[j].present()) others_.push_back(bodies_[j]);
    }
    persons_[i].step(dt_s_, PersonSurroundings{.walls = walls_, .others = others_, .robot = robot});
  }
  ++steps_;
  return result;
}

}  // namespace strata
