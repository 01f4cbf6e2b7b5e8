#include "strata/hybrid/person.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace strata {
namespace {

// Indices into the person's continuous state.
constexpr int kPx = 0, kPy = 1, kVx = 2, kVy = 3, kTimer = 4, kTarget = 5, kPace = 6, kArrived = 7,
              kHalted = 8, kClock = 9, kDim = 10;
constexpr LocationId kWalk = static_cast<LocationId>(PersonLocation::kWalk);
constexpr LocationId kStand = static_cast<LocationId>(PersonLocation::kStand);
constexpr LocationId kAway = static_cast<LocationId>(PersonLocation::kAway);

bool valid_range(double lo, double hi) {
  return std::isfinite(lo) && std::isfinite(hi) && lo >= 0.0 && lo <= hi;
}

void check(const PersonParams& p) {
  const std::string who = "person '" + p.name + "': ";
  if (p.route.empty()) throw std::invalid_argument(who + "empty route");
  if (p.model == kRecordedPersonModel) check_recorded_path(p.recording, who);
  for (const Vec2& w : p.route) {
    if (!w.allFinite()) throw std::invalid_argument(who + "non-finite waypoint");
  }
  if (!valid_range(p.speed_min_m_s, p.speed_max_m_s) || !(p.speed_min_m_s > 0.0)) {
    throw std::invalid_argument(who + "bad speed range");
  }
  if (!valid_range(p.dwell_min_s, p.dwell_max_s))
    throw std::invalid_argument(who + "bad dwell range");
  const auto prob = [](double q) { return std::isfinite(q) && q >= 0.0 && q <= 1.0; };
  if (!prob(p.skip_probability) || !prob(p.turn_back_probability) ||
      p.skip_probability + p.turn_back_probability > 1.0) {
    throw std::invalid_argument(who + "bad waypoint probabilities");
  }
  if (!std::isfinite(p.pace_change_mean_s) || p.pace_change_mean_s < 0.0) {
    throw std::invalid_argument(who + "bad pace change time");
  }
  if (!prob(p.sees_robot)) throw std::invalid_argument(who + "bad sees_robot probability");
  if (!std::isfinite(p.alert_distance_m) || p.alert_distance_m < 0.0) {
    throw std::invalid_argument(who + "bad alert distance");
  }
  const SocialForceParams& f = p.social_force;
  for (double v : {f.relaxation_time_s, f.interaction_strength_m_s2, f.interaction_lambda,
                   f.interaction_gamma, f.interaction_n, f.interaction_n_prime,
                   f.wall_strength_m2_s2, f.wall_range_m, f.max_speed_factor, f.arrival_radius_m}) {
    if (!std::isfinite(v) || v < 0.0)
      throw std::invalid_argument(who + "bad social force parameter");
  }
  if (!(f.relaxation_time_s > 0.0) || !(f.wall_range_m > 0.0) || !(f.max_speed_factor >= 1.0)) {
    throw std::invalid_argument(who + "bad social force parameter");
  }
}

}  // namespace

const char* to_string(PersonLocation z) {
  switch (z) {
    case PersonLocation::kStand:
      return "stand";
    case PersonLocation::kAway:
      return "away";
    case PersonLocation::kWalk:
      break;
  }
  return "walk";
}

struct PersonAutomaton::Impl {
  PersonParams params;
  Rng rng;
  std::unique_ptr<PersonModel> model;
  bool sees = false;
  HybridAutomaton ha{"person", kDim, 0};
  HybridState state;
  SharedVariables no_shared;                // a person reads no shared variables
  const PersonSurroundings* env = nullptr;  // set for the duration of step()
  double step_s = 0.0;                      // Δt of the step in progress

  Impl(PersonParams p, Rng r, bool sees_robot)
      : params(std::move(p)), rng(r), model(make_person_model(params)), sees(sees_robot) {
    build();
  }

  WalkState walk_state(const Eigen::VectorXd& x) const {
    return {.time_s = x[kClock],
            .position = Vec2(x[kPx], x[kPy]),
            .velocity = Vec2(x[kVx], x[kVy]),
            .target = waypoint(x[kTarget]),
            .pace_m_s = x[kPace],
            .radius_m = params.radius_m,
            .sees_robot = sees};
  }
  bool halts(const Eigen::VectorXd& x) const {
    return env != nullptr && model->halts_for_robot(walk_state(x), *env);
  }

  Vec2 waypoint(double index) const { return params.route[static_cast<std::size_t>(index)]; }
  int last() const { return static_cast<int>(params.route.size()) - 1; }

  bool finished(const Eigen::VectorXd& x) const {
    return params.route.size() < 2 || (!params.loop && static_cast<int>(x[kTarget]) == last());
  }

  int next_waypoint(int i) {
    const int n = static_cast<int>(params.route.size());
    const double draw = rng.uniform01();
    int step = 1;
    if (draw < params.skip_probability) {
      step = 2;
    } else if (draw < params.skip_probability + params.turn_back_probability) {
      step = -1;
    }
    int next = i + step;
    if (params.loop) {
      next = ((next % n) + n) % n;
      // A two-waypoint loop would "skip" onto the waypoint it stands at.
      if (next == i) next = (i + 1) % n;
    } else {
      next = std::clamp(next, 0, last());
      if (next == i) next = std::min(i + 1, last());
    }
    return next;
  }

  double draw_pace_timer() {
    if (params.pace_change_mean_s <= 0.0) return std::numeric_limits<double>::infinity();
    return -params.pace_change_mean_s * std::log(1.0 - rng.uniform01());
  }

  // The velocity of walking at the pace straight towards the target.
  void head_for_target(Eigen::VectorXd& x) const {
    const Vec2 d = waypoint(x[kTarget]) - Vec2(x[kPx], x[kPy]);
    const double len = d.norm();
    const Vec2 v = len > 0.0 ? Vec2(d / len * x[kPace]) : Vec2::Zero();
    x[kVx] = v.x();
    x[kVy] = v.y();
  }

  // Draws a fresh pace (and the velocity towards the target with it, unless
  // the model's forces carry the velocity) and the next pace change.
  void set_velocity(Eigen::VectorXd& x, bool keep_velocity) {
    x[kPace] = rng.uniform(params.speed_min_m_s, params.speed_max_m_s);
    if (!keep_velocity) head_for_target(x);
    x[kTimer] = draw_pace_timer();
  }

  void build() {
    ha.add_location({.name = "walk",
                     .flow = [this](const Eigen::VectorXd& x, const Eigen::VectorXd&,
                                    const SharedVariables&, double dt) -> Eigen::VectorXd {
                       Eigen::VectorXd n = x;
                       static const PersonSurroundings kNothing{};
                       const WalkStep w =
                           model->walk(walk_state(x), env != nullptr ? *env : kNothing, dt);
                       n[kPx] = w.position.x();
                       n[kPy] = w.position.y();
                       n[kVx] = w.velocity.x();
                       n[kVy] = w.velocity.y();
                       n[kArrived] = w.arrived ? 1.0 : 0.0;
                       n[kTimer] -= dt;
                       n[kClock] += dt;
                       return n;
                     }});
    ha.add_location(
        {.name = "stand",
         .flow = [](const Eigen::VectorXd& x, const Eigen::VectorXd&, const SharedVariables&,
                    double dt) -> Eigen::VectorXd {
           Eigen::VectorXd n = x;
           n[kTimer] -= dt;
           n[kClock] += dt;
           return n;
         },
         .invariant = [](const Eigen::VectorXd& x,
                         const SharedVariables&) { return x[kVx] == 0.0 && x[kVy] == 0.0; }});
    ha.add_location(
        {.name = "away",
         .flow = [](const Eigen::VectorXd& x, const Eigen::VectorXd&, const SharedVariables&,
                    double dt) -> Eigen::VectorXd {
           Eigen::VectorXd n = x;
           n[kClock] += dt;
           return n;
         },
         .invariant = [](const Eigen::VectorXd& x,
                         const SharedVariables&) { return x[kVx] == 0.0 && x[kVy] == 0.0; }});
    const auto gone = [this](const Eigen::VectorXd& x, const SharedVariables&) {
      return !model->present(x[kClock] + step_s);
    };
    const auto stop = [](const Eigen::VectorXd& x, const SharedVariables&) -> Eigen::VectorXd {
      Eigen::VectorXd n = x;
      n[kVx] = n[kVy] = 0.0;
      return n;
    };
    for (const LocationId from : {kWalk, kStand}) {
      ha.add_transition({.name = "leave",
                         .from = from,
                         .to = kAway,
                         .guard = gone,
                         .reset = stop,
                         .priority = 3});
    }
    ha.add_transition({.name = "appear",
                       .from = kAway,
                       .to = kWalk,
                       .guard = [this](const Eigen::VectorXd& x, const SharedVariables&) {
                         return model->present(x[kClock] + step_s);
                       }});
    ha.add_transition(
        {.name = "halt",
         .from = kWalk,
         .to = kStand,
         .guard = [this](const Eigen::VectorXd& x, const SharedVariables&) { return halts(x); },
         .reset = [](const Eigen::VectorXd& x, const SharedVariables&) -> Eigen::VectorXd {
           Eigen::VectorXd n = x;
           n[kVx] = n[kVy] = 0.0;
           n[kHalted] = 1.0;
           return n;
         },
         .priority = 2});
    ha.add_transition(
        {.name = "arrive",
         .from = kWalk,
         .to = kStand,
         .guard = [](const Eigen::VectorXd& x,
                     const SharedVariables&) { return x[kArrived] != 0.0; },
         .reset = [this](const Eigen::VectorXd& x, const SharedVariables&) -> Eigen::VectorXd {
           Eigen::VectorXd n = x;
           n[kVx] = n[kVy] = 0.0;
           n[kArrived] = 0.0;
           n[kTimer] = rng.uniform(params.dwell_min_s, params.dwell_max_s);
           return n;
         },
         .priority = 1});
    ha.add_transition(
        {.name = "change_pace",
         .from = kWalk,
         .to = kWalk,
         .guard = [](const Eigen::VectorXd& x, const SharedVariables&) { return x[kTimer] <= 0.0; },
         .reset = [this](const Eigen::VectorXd& x, const SharedVariables&) -> Eigen::VectorXd {
           Eigen::VectorXd n = x;
           set_velocity(n, model->keeps_velocity());
           return n;
         },
         .priority = 0});
    ha.add_transition(
        {.name = "walk_on",
         .from = kStand,
         .to = kWalk,
         .guard = [this](const Eigen::VectorXd& x,
                         const SharedVariables&) { return x[kHalted] != 0.0 && !halts(x); },
         .reset = [this](const Eigen::VectorXd& x, const SharedVariables&) -> Eigen::VectorXd {
           Eigen::VectorXd n = x;
           n[kHalted] = 0.0;
           head_for_target(n);
           return n;
         }});
    ha.add_transition(
        {.name = "depart",
         .from = kStand,
         .to = kWalk,
         .guard =
             [this](const Eigen::VectorXd& x, const SharedVariables&) {
               return x[kTimer] <= 0.0 && x[kHalted] == 0.0 && !finished(x);
             },
         .reset = [this](const Eigen::VectorXd& x, const SharedVariables&) -> Eigen::VectorXd {
           Eigen::VectorXd n = x;
           n[kTarget] = next_waypoint(static_cast<int>(x[kTarget]));
           set_velocity(n, false);
           return n;
         }});
  }

  void start() {
    state.x = Eigen::VectorXd::Zero(kDim);
    if (!params.recording.empty()) {
      // Where the recording is at t = 0, and never a pace change.
      const Vec2 p = params.recording.position_at(0.0);
      const Vec2 v = params.recording.velocity_at(0.0);
      state.location = model->present(0.0) ? kWalk : kAway;
      state.x << p.x(), p.y(), state.location == kWalk ? v.x() : 0.0,
          state.location == kWalk ? v.y() : 0.0, std::numeric_limits<double>::infinity(), 0.0,
          v.norm(), 0.0, 0.0, 0.0;
      return;
    }
    state.location = kStand;
    state.x[kPx] = params.route.front().x();
    state.x[kPy] = params.route.front().y();
    state.x[kTimer] = rng.uniform(params.dwell_min_s, params.dwell_max_s);
  }
};

PersonAutomaton::PersonAutomaton(PersonParams params, Rng rng) {
  check(params);
  // From a derived stream, so that the walk's draws are those of a person
  // that never asks.
  const bool sees = rng.derive(1).bernoulli(params.sees_robot);
  impl_ = std::make_unique<Impl>(std::move(params), rng, sees);
  impl_->start();
}

// The flows and resets capture their Impl, so a copy builds its own automaton
// and takes over the state and the generator's position.
PersonAutomaton::PersonAutomaton(const PersonAutomaton& other)
    : impl_(std::make_unique<Impl>(other.impl_->params, other.impl_->rng, other.impl_->sees)) {
  impl_->state = other.impl_->state;
}

PersonAutomaton& PersonAutomaton::operator=(const PersonAutomaton& other) {
  if (this != &other) *this = PersonAutomaton(other);
  return *this;
}

PersonAutomaton::PersonAutomaton(PersonAutomaton&&) noexcept = default;
PersonAutomaton& PersonAutomaton::operator=(PersonAutomaton&&) noexcept = default;
PersonAutomaton::~PersonAutomaton() = default;

void PersonAutomaton::step(double dt_s, const PersonSurroundings& surroundings) {
  impl_->env = &surroundings;
  impl_->step_s = dt_s;
  impl_->ha.step(impl_->state, Eigen::VectorXd(), impl_->no_shared, dt_s);
  impl_->env = nullptr;
}

void PersonAutomaton::start_at(const Vec2& position, int target) {
  if (!position.allFinite() || target < 0 || target > impl_->last()) {
    throw std::invalid_argument("person '" + impl_->params.name + "': bad start");
  }
  Impl& m = *impl_;
  m.state.location = kWalk;
  const double clock = m.state.x[kClock];
  m.state.x = Eigen::VectorXd::Zero(kDim);
  m.state.x[kPx] = position.x();
  m.state.x[kPy] = position.y();
  m.state.x[kTarget] = target;
  m.state.x[kClock] = clock;
  m.set_velocity(m.state.x, false);
}

bool PersonAutomaton::sees_robot() const {
  return impl_->sees;
}
const PersonModel& PersonAutomaton::model() const {
  return *impl_->model;
}

Vec2 PersonAutomaton::position() const {
  return {impl_->state.x[kPx], impl_->state.x[kPy]};
}
Vec2 PersonAutomaton::velocity() const {
  return {impl_->state.x[kVx], impl_->state.x[kVy]};
}
PersonLocation PersonAutomaton::location() const {
  return static_cast<PersonLocation>(impl_->state.location);
}
int PersonAutomaton::target_waypoint() const {
  return static_cast<int>(impl_->state.x[kTarget]);
}
const PersonParams& PersonAutomaton::params() const {
  return impl_->params;
}
const HybridAutomaton& PersonAutomaton::automaton() const {
  return impl_->ha;
}
const HybridState& PersonAutomaton::state() const {
  return impl_->state;
}

}  // namespace strata
