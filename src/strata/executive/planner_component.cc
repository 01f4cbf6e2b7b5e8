// The planning layer in the executive: PlanningLayer (Σ and the static
// solutions per goal) and the rl_planner component that plans every leg,
// replans on the triggers of SPEC §3 and feeds the control layer its
// reference window. This file includes the planning headers only (the
// control layer's headers stay in control_components.cc).

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "strata/core/error.h"
#include "strata/core/rng.h"
#include "strata/executive/components.h"
#include "strata/executive/lattice_route.h"
#include "strata/executive/mission_experience.h"
#include "strata/executive/person_trails.h"
#include "strata/executive/planning_layer.h"
#include "strata/planning/abstraction.h"
#include "strata/planning/learners.h"
#include "strata/planning/person_penalty.h"
#include "strata/planning/planner.h"
#include "strata/planning/q_experience.h"
#include "strata/planning/replanner.h"
#include "strata/planning/value_iteration.h"

namespace strata {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The goal set of a place: the cells near its approach pose (every heading),
// else the cell nearest to it.
std::vector<StateId> goal_states(const Abstraction& a, const Pose2& place, double radius_m) {
  std::vector<StateId> goals = a.states_near(place.position(), radius_m);
  if (goals.empty()) {
    const StateId s = a.nearest_state(place);
    if (s != kNoState) goals = a.states_of_cell(a.cell_of_state(s));
  }
  std::sort(goals.begin(), goals.end());
  return goals;
}

}  // namespace

// Per goal: Σ with that goal set and the static solution.
struct GoalModel {
  TransitionSystem system;
  ValueIterationResult static_solution;
  std::vector<signed char> reachable;  // per state: −1 not yet known, 0 no, 1 yes
  std::string experience_key;          // empty until a mission with experience asks
};

struct PlanningLayer::Impl {
  const Scenario* scenario;
  PlanningConfig config;
  AbstractionParams params;
  std::unique_ptr<Abstraction> abstraction;
  double build_s = 0.0;
  std::map<std::vector<StateId>, std::unique_ptr<GoalModel>> goals;

  // The last place asked for (path_cost is asked once per manoeuvre).
  Pose2 last_place{};
  GoalModel* last_model = nullptr;

  GoalModel& goal_model(const Pose2& place) {
    if (last_model != nullptr && place.x == last_place.x && place.y == last_place.y &&
        place.phi == last_place.phi) {
      return *last_model;
    }
    GoalModel& m = find_goal_model(place);
    last_place = place;
    last_model = &m;
    return m;
  }

  GoalModel& find_goal_model(const Pose2& place) {
    std::vector<StateId> g = goal_states(*abstraction, place, config.goal_radius_m);
    auto it = goals.find(g);
    if (it != goals.end()) return *it->second;
    auto model = std::make_unique<GoalModel>();
    model->system = abstraction->system().with_goals(g);
    const PlanningProblem problem{.system = &model->system,
                                  .start = kNoState,
                                  .blocked = {},
                                  .penalties = nullptr,
                                  .blocked_reward = params.obstacle_reward,
                                  .max_steps = config.max_steps,
                                  .initial_q = {},
                                  .greedy_evaluator = {}};
    model->static_solution = value_iteration(problem, config.gamma);
    GoalModel& ref = *model;
    goals.emplace(std::move(g), std::move(model));
    return ref;
  }
};

PlanningLayer::PlanningLayer(const Scenario& scenario) : impl_(std::make_unique<Impl>()) {
  const auto t0 = std::chrono::steady_clock::now();
  impl_->scenario = &scenario;
  impl_->config = scenario.planning;
  // Σ is the scenario's planning.abstraction (the lattice by default): a
  // lattice plan is walked and driven through its representatives
  // (lattice_route.h), a grid plan is grounded from the robot's pose.
  impl_->params = AbstractionParams::from(scenario.planning);
  try {
    impl_->params.check();
  } catch (const std::invalid_argument& e) {
    throw InputError({scenario.source, 0, 0}, "planning", e.what());
  }
  impl_->abstraction =
      std::make_unique<Abstraction>(scenario.distance_field, scenario.robot, impl_->params,
                                    lattice_seeds(scenario.robot_start, scenario.places));
  impl_->build_s = seconds_since(t0);
}

PlanningLayer::~PlanningLayer() = default;

double PlanningLayer::path_cost(const Pose2& from, const Pose2& to) {
  GoalModel& g = impl_->goal_model(to);
  const StateId s = impl_->abstraction->nearest_state(from);
  if (s == kNoState) return std::numeric_limits<double>::infinity();
  if (g.reachable.empty()) g.reachable.assign(static_cast<std::size_t>(num_states()), -1);
  signed char& r = g.reachable[static_cast<std::size_t>(s)];
  if (r < 0) r = goal_reachable(g.system, s, {}) ? 1 : 0;
  if (r == 0) return std::numeric_limits<double>::infinity();
  return -g.static_solution.values[static_cast<std::size_t>(s)];
}

int PlanningLayer::num_states() const {
  return impl_->abstraction->system().num_states();
}
int PlanningLayer::num_actions() const {
  return impl_->abstraction->system().num_actions();
}
std::size_t PlanningLayer::num_transitions() const {
  return impl_->abstraction->system().num_transitions();
}
double PlanningLayer::build_time_s() const {
  return impl_->build_s;
}

namespace {

PortSpec in(std::string name, PortType type, bool required, std::string description) {
  return input_port(std::move(name), type, required, std::move(description));
}
PortSpec out(std::string name, PortType type, std::string description) {
  return output_port(std::move(name), type, std::move(description));
}

PortSpecs planner_ports() {
  return {.inputs = {in("pose", PortType::kPose, true, "robot pose"),
                     in("goal", PortType::kPose, true, "the place driven to"),
                     in("tracks", PortType::kPersonTracks, false, "tracked persons"),
                     in("mpc", PortType::kMpcResult, false, "the control layer's last solve")},
          .outputs = {out("plan", PortType::kPlan, "the action plan (feasible or why not)"),
                      out("reference", PortType::kReferenceTrajectory,
                          "y(t_k) .. y(t_k+H), the window the MPC tracks"),
                      out("paused", PortType::kFlag,
                          "y is held: a walking person's forecast crosses the way ahead")}};
}

// A reference that moves less than this over a tick turns on the spot, m.
constexpr double kOnTheSpotM = 0.02;
// The crossing check holds a robot whose way ahead comes this much closer to
// a person's way than it is now, m.
constexpr double kDeeperM = 0.1;

// A plan's end this close to the goal is joined to it by a straight
// final approach (one goal cell and its neighbour), m.
constexpr double kFinalApproachMaxM = 1.0;

// The persons' observed ways enter planning as standing persons this far
// apart (their penalty discs, robot + person radius + margin, overlap).
constexpr double kWaySpacingM = 0.6;

// The rl_planner component (see components.h).
class PlannerComponent final : public Component {
 public:
  explicit PlannerComponent(MissionContext& ctx) : Component(planner_ports()), ctx_(ctx) {
    rng_ = Rng(ctx.seed).derive(101);
  }

 private:
  void do_activate(std::string_view algorithm) override {
    learner_ = algorithm.empty() ? ctx_.scenario->planning.learner : std::string(algorithm);
    if (has_leg_) resume_ = true;
  }

  void do_step(ComponentContext& c) override {
    const Pose2* pose = c.input_as<Pose2>("pose");
    const Pose2* goal = c.input_as<Pose2>("goal");
    if (pose == nullptr || goal == nullptr) return;
    const double t = c.time_s();
    const PersonTracks* tracks = c.input_as<PersonTracks>("tracks");
    const MpcResultMessage* mpc =
        c.input_updated("mpc") ? c.input_as<MpcResultMessage>("mpc") : nullptr;
    const ExecutiveConfig& cfg = *ctx_.config;

    std::string trigger;
    const bool new_goal =
        !has_leg_ || goal->x != goal_.x || goal->y != goal_.y || goal->phi != goal_.phi;
    const bool may_replan = t - last_plan_s_ >= cfg.replan_interval_s - 1e-9;
    if (new_goal) {
      trigger = "new_goal";
    } else if (resume_) {
      trigger = "resume";
    } else if (mpc != nullptr && !mpc->feasible && may_replan) {
      trigger = "mpc_infeasible";
    } else if (!reference_.empty() && may_replan) {
      const Pose2& y = reference_[std::min(index(), reference_.size() - 1)];
      if ((pose->position() - y.position()).norm() > cfg.deviation_m) {
        trigger = "deviation";
      } else if (index() + 1 >= reference_.size() &&
                 (pose->position() - goal_.position()).norm() > cfg.goal_tolerance_m) {
        if (ended_s_ < 0) ended_s_ = t;
        if (t - ended_s_ >= cfg.stall_s) trigger = "stalled";
      }
    } else if (reference_.empty() && plan_feasible_ && may_replan) {
      trigger = "stalled";
    }
    resume_ = false;
    if (!trigger.empty()) plan(*pose, *goal, tracks, trigger, t);
    if (ctx_.experience != nullptr) observe_execution(*pose, tracks, mpc);

    PlanMessage msg{.feasible = plan_feasible_,
                    .goal = goal_name_,
                    .actions = actions_,
                    .waypoints = {},
                    .reason = reason_};
    c.send("plan", std::move(msg));
    if (!plan_feasible_ || reference_.empty()) return;
    // The window y(t_k) .. y(t_k+H). Time along y runs at the robot's speed
    // factor (half in z2), so slowing down near a person is no deviation;
    // it is compressed by up to executive.reference_speedup where the next
    // steps' speed and turn rate stay within reference_limit_fraction of the
    // robot's bounds (the plan's primitives are timed for a slow robot).
    const double factor = in_z2(*pose, tracks) ? 0.5 : 1.0;
    const int h = ctx_.scenario->control.horizon;
    double rate = factor * time_rate(h);
    // Wait on the spot (it is safe, or person_threat would have switched to
    // yield) while a walking person's forecast crosses the way ahead.
    const bool paused =
        cfg.pause_for_persons && tracks != nullptr && way_ahead_threatened(*pose, *tracks, rate, t);
    if (paused) held_s_ += ctx_.scenario->control.dt_s;

    if (paused && !turns_on_the_spot(rate)) rate = 0.0;
    ReferenceTrajectory window{.dt_s = ctx_.scenario->control.dt_s, .poses = {}};
    window.poses.reserve(static_cast<std::size_t>(h) + 1);
    for (int j = 0; j <= h; ++j) {
      const auto i = static_cast<std::size_t>(std::floor(progress_ + j * rate + 1e-9));
      window.poses.push_back(reference_[std::min(i, reference_.size() - 1)]);
    }
    c.send("reference", std::move(window));
    c.send("paused", paused);
    progress_ += rate;
  }

  // Does following y at `rate` over the evasion horizon bring the robot
  // closer to a walking person's forecast than the margin (growing with lead
  // time), while standing where it is would not?
  bool way_ahead_threatened(const Pose2& pose, const PersonTracks& tracks, double rate, double t) {
    person_forecasts(ctx_, tracks, t, forecasts_);
    const EvasionSettings s = evasion_settings(ctx_);
    const double rr = ctx_.scenario->robot.radius_m;
    if (standing_threat(pose.position(), rr, forecasts_, s).threat) return false;
    if (crossing_threatened(pose, tracks, rate, t)) return true;
    const bool relaxed = patience_over();
    for (std::size_t j = 0; j < forecasts_.size(); ++j) {
      const ForecastPath& f = forecasts_[j];
      if (!f.walking) continue;
      // After the patience: each person's first hypothesis (constant velocity) only.
      if (relaxed && j > 0 && forecasts_[j - 1].person == f.person) continue;
      const double now = (f.positions.front() - pose.position()).norm() - f.radius_m - rr;
      for (std::size_t k = 1; k < f.positions.size(); ++k) {
        const auto i =
            static_cast<std::size_t>(std::floor(progress_ + static_cast<double>(k) * rate + 1e-9));
        const Vec2 at = reference_[std::min(i, reference_.size() - 1)].position();
        const double c = (f.positions[k] - at).norm() - f.radius_m - rr -
                         s.growth_m_s * static_cast<double>(k) * s.dt_s;
        if (c < s.margin_m && c < now - 0.05) return true;
      }
    }
    return false;
  }

  // Whether y over the next tick at `rate` only turns on the spot: a paused
  // robot turns to where it will set off, so that the crossing takes less.
  bool turns_on_the_spot(double rate) const {
    const std::size_t last = reference_.size() - 1;
    const std::size_t i0 = std::min(index(), last);
    const auto i1 = std::min(static_cast<std::size_t>(std::floor(progress_ + rate + 1e-9)), last);
    const Vec2 here = reference_[i0].position();
    for (std::size_t i = i0; i <= i1; ++i) {
      if ((reference_[i].position() - here).norm() > kOnTheSpotM) return false;
    }
    return i1 > i0;
  }

  // The crossing check: a robot off every person's way (way_map.h) waits
  // there while following y over executive.cross_horizon_s — at its rate or
  // down to half of it (z2 near a person) — would bring it closer to a
  // person's crossing forecast than the evasion margin. Once on a way it
  // does not stop for this (standing there is what gets it walked into).
  bool crossing_threatened(const Pose2& pose, const PersonTracks& tracks, double rate, double t) {
    const ExecutiveConfig& cfg = *ctx_.config;
    if (cfg.cross_horizon_s <= 0.0 || rate <= 0.0) return false;
    const int h = ctx_.scenario->control.horizon;
    const WayMap* ways = ctx_.trails != nullptr ? ctx_.trails->way_map() : nullptr;
    const double rr = ctx_.scenario->robot.radius_m;
    EvasionSettings s = evasion_settings(ctx_);
    s.horizon_s = cfg.cross_horizon_s;
    // Where y will be: its progress per tick halves while a person's
    // constant-velocity forecast is within the slow radius (z2).
    const std::size_t last = reference_.size() - 1;
    const int steps = s.steps();
    const double slow2 = ctx_.scenario->robot.slow_radius_m * ctx_.scenario->robot.slow_radius_m;
    cross_index_.assign(static_cast<std::size_t>(steps) + 1, std::min(index(), last));
    double progress = progress_;
    for (int k = 1; k <= steps; ++k) {
      const Vec2 at = reference_[cross_index_[static_cast<std::size_t>(k - 1)]].position();
      bool near = false;
      for (const PersonTrack& p : tracks) {
        near = near || (p.position + p.velocity * ((k - 1) * s.dt_s) - at).squaredNorm() < slow2;
      }
      const double r = time_rate_at(cross_index_[static_cast<std::size_t>(k - 1)], h);
      progress += near ? 0.5 * r : r;
      cross_index_[static_cast<std::size_t>(k)] =
          std::min(static_cast<std::size_t>(std::floor(progress + 1e-9)), last);
    }
    if (ways != nullptr && !ways->empty()) {
      // Only before going deeper into a way: leaving one is not held up.
      const double here = ways->clearance(pose.position(), rr);
      double ahead = here;
      for (const std::size_t i : cross_index_) {
        ahead = std::min(ahead, ways->clearance(reference_[i].position(), rr));
      }
      if (ahead >= std::min(here - kDeeperM, cfg.way_margin_m)) return false;
    }
    // Only the stretch on the ways counts: off them the robot is no more
    // in a person's way than anywhere (and person_threat watches it there).
    cross_on_way_.assign(cross_index_.size(), 1);
    if (ways != nullptr && !ways->empty()) {
      for (std::size_t k = 0; k < cross_index_.size(); ++k) {
        cross_on_way_[k] =
            ways->clearance(reference_[cross_index_[k]].position(), rr) < cfg.way_margin_m ? 1 : 0;
      }
    }
    if (patience_over()) {
      // The robot has waited long (persons who pass often and turn back at
      // once kept every hypothesis of the check from clearing, and missions
      // timed out at a way): it crosses when the persons' present motion
      // keeps the crossing clear; person_threat and yield still watch it.
      cross_forecasts_.clear();
      for (std::size_t i = 0; i < tracks.size(); ++i) {
        const MovingDisc* est =
            ctx_.trails != nullptr
                ? ctx_.trails->estimate(tracks[i].id >= 0 ? tracks[i].id : static_cast<int>(i))
                : nullptr;
        const MovingDisc d = est != nullptr ? *est
                                            : MovingDisc{.position = tracks[i].position,
                                                         .velocity = tracks[i].velocity,
                                                         .radius_m = tracks[i].radius_m};
        cross_forecasts_.push_back(constant_velocity_forecast(static_cast<int>(i), d, s));
      }
    } else {
      crossing_forecasts(ctx_, tracks, t, s, cross_forecasts_);
    }
    for (const ForecastPath& f : cross_forecasts_) {
      if (!f.walking) continue;
      const double now = (f.positions.front() - pose.position()).norm() - f.radius_m - rr;
      for (std::size_t k = 1; k < f.positions.size(); ++k) {
        if (cross_on_way_[k] == 0) continue;
        const double need = s.margin_m + s.growth_m_s * static_cast<double>(k) * s.dt_s;
        const double c =
            (f.positions[k] - reference_[cross_index_[k]].position()).norm() - f.radius_m - rr;
        if (c < need && c < now - 0.05) return true;
      }
    }
    return false;
  }

  // How many reference steps one tick advances (before the z2 factor): the
  // speed-up, capped so that the steps over the horizon ahead need at most
  // the limit fraction of the robot's speed and turn rate (z2 halves both
  // the rate and the robot's bounds).
  double time_rate(int h) const { return time_rate_at(index(), h); }
  double time_rate_at(std::size_t i0, int h) const { return time_rate_on(reference_, i0, h); }
  double time_rate_on(const std::vector<Pose2>& ref, std::size_t i0, int h) const {
    const ExecutiveConfig& cfg = *ctx_.config;
    const RobotParams& robot = ctx_.scenario->robot;
    const double dt = ctx_.scenario->control.dt_s;
    double ds = 0.0, dphi = 0.0;
    const std::size_t n = std::min(ref.size(), i0 + static_cast<std::size_t>(h) + 2);
    for (std::size_t i = i0 + 1; i < n; ++i) {
      ds = std::max(ds, (ref[i].position() - ref[i - 1].position()).norm());
      dphi = std::max(dphi, std::abs(wrap_angle(ref[i].phi - ref[i - 1].phi)));
    }
    double rate = std::max(1.0, cfg.reference_speedup);
    const double v = cfg.reference_limit_fraction * robot.speed_max_m_s * dt;
    const double w = cfg.reference_limit_fraction *
                     std::min(robot.turn_rate_max_rad_s, -robot.turn_rate_min_rad_s) * dt;
    if (ds > 1e-12) rate = std::min(rate, v / ds);
    if (dphi > 1e-12) rate = std::min(rate, w / dphi);
    return std::max(1.0, rate);
  }

  // Whether the pause has held the robot longer than executive.cross_patience_s on this leg.
  bool patience_over() const {
    const double p = ctx_.config->cross_patience_s;
    return p > 0.0 && held_s_ >= p;
  }

  std::size_t index() const { return static_cast<std::size_t>(std::floor(progress_ + 1e-9)); }

  // The persons' penalties on the executive's time axis: step k covers
  // (axis[k−1], axis[k]], the times at which the robot following y is at the
  // plan's states k−1 and k (SPEC §5: the time axis the robot follows). The
  // tracks' constant-velocity forecast is linear in time, so the penalty
  // sampling between two steps' positions (person_penalty.h) stays exact.
  StepPenalties penalties_now(const PersonTracks* tracks, const std::vector<double>& axis) const {
    const Abstraction& a = *layer().abstraction;
    const PlanningConfig& pc = ctx_.scenario->planning;
    const double step = a.params().primitive_time_s;
    const std::size_t steps = axis.size() > 1 ? axis.size() - 1 : 1;
    if (tracks == nullptr || tracks->empty() || axis.size() < 2) {
      StepPenalties learned;
      if (ctx_.experience != nullptr) {
        ctx_.experience->add_costs(a, static_cast<int>(steps) + 1, learned);
      }
      return learned;
    }
    std::vector<RouteForecast> forecasts;
    for (const PersonTrack& p : *tracks) {
      RouteForecast f{.positions = {}, .step_s = step, .radius_m = p.radius_m};
      for (std::size_t k = 0; k <= steps; ++k) {
        const double tk = std::min(axis[k], ctx_.config->person_forecast_s);
        f.positions.push_back(p.position + p.velocity * tk);
      }
      forecasts.push_back(std::move(f));
    }
    if (ctx_.config->avoid_person_ways && ctx_.trails != nullptr) {
      const double radius = tracks->front().radius_m;
      for (const Vec2& w : ctx_.trails->ways(kWaySpacingM)) {
        forecasts.push_back(
            {.positions = std::vector<Vec2>(steps + 1, w), .step_s = step, .radius_m = radius});
      }
    }
    StepPenalties pen = person_penalties(a, forecasts, pc.person_penalty, pc.person_margin_m);
    // Where persons really got in the way, learned from earlier legs.
    if (ctx_.experience != nullptr) ctx_.experience->add_costs(a, static_cast<int>(steps) + 1, pen);
    return pen;
  }

  // A grounded plan's reference y from `pose`, every substep, and the index
  // in y of every state of the plan (start first). Lattice: through the
  // representatives (lattice_route.h). Grid: a straight segment from `pose`
  // to `from` (the centre of its state, when the pose is off the drivable
  // cells), then the primitives integrated from `from`.
  std::vector<Pose2> reference_of(const Pose2& pose, const Pose2& from, const GroundedPlan& g,
                                  std::vector<std::size_t>& knots) const {
    const Abstraction& a = *layer().abstraction;
    std::vector<Pose2> ref;
    std::size_t first = 0;
    if (a.is_lattice()) {
      ref = lattice_reference(a, pose, g);
    } else {
      const double gap = (from.position() - pose.position()).norm();
      const int n =
          static_cast<int>(std::ceil(gap / (a.params().speed_factor_m_s * a.substep_s())));
      for (int i = 0; i < n; ++i) {
        const Vec2 q = pose.position() + (from.position() - pose.position()) * (double(i) / n);
        ref.push_back({q.x(), q.y(), pose.phi});
      }
      first = ref.size();
      for (const RobotState& y : reference_trajectory(a, from, g.actions)) {
        ref.push_back({y[0], y[1], y[2]});
      }
    }
    knots.clear();
    for (std::size_t k = 0; k <= g.actions.size(); ++k) {
      knots.push_back(first + k * static_cast<std::size_t>(a.substeps()));
    }
    return ref;
  }

  // When the executive, following `ref` from now, reaches each knot, s from
  // now: do_step's progress law, with its z2 factor where a track's
  // constant-velocity forecast (held after executive.person_forecast_s)
  // comes within the slow radius of y. The pause cannot be foreseen.
  std::vector<double> knot_times(const std::vector<Pose2>& ref,
                                 const std::vector<std::size_t>& knots,
                                 const PersonTracks* tracks) const {
    const int h = ctx_.scenario->control.horizon;
    const double dt = ctx_.scenario->control.dt_s;
    const double slow = ctx_.scenario->robot.slow_radius_m;
    std::vector<double> out;
    double progress = 0.0, t = 0.0;
    for (std::size_t knot : knots) {
      while (static_cast<std::size_t>(std::floor(progress + 1e-9)) < knot) {
        const auto i = static_cast<std::size_t>(std::floor(progress + 1e-9));
        double factor = 1.0;
        if (tracks != nullptr) {
          const double tk = std::min(t, ctx_.config->person_forecast_s);
          for (const PersonTrack& p : *tracks) {
            if ((p.position + p.velocity * tk - ref[i].position()).norm() < slow) factor = 0.5;
          }
        }
        progress += factor * time_rate_on(ref, i, h);
        t += dt;
      }
      out.push_back(t);
    }
    return out;
  }

  // The planning layer's time axis for a plan from `pose`: axis[k] is when
  // the executive will be at the plan's state k, for the plan the static
  // solution grounds from there (the learned plan differs only where the
  // persons' penalties make it), extended by that plan's mean step (or, if
  // there is none, T over the reference speed-up) over the persons' forecast
  // horizon, planning.person_forecast_s, at most planning.max_steps steps.
  std::vector<double> time_axis(const Pose2& pose, StateId start,
                                const PersonTracks* tracks) const {
    const PlanningLayer::Impl& L = layer();
    const Abstraction& a = *L.abstraction;
    const PlanningConfig& pc = ctx_.scenario->planning;
    std::vector<double> axis{0.0};
    if (!ctx_.config->plan_on_executive_time) {
      const double t = a.params().primitive_time_s;
      while (axis.back() < pc.person_forecast_s && static_cast<int>(axis.size()) <= pc.max_steps) {
        axis.push_back(axis.back() + t);
      }
      return axis;
    }
    if (start != kNoState && model_ != nullptr) {
      const PlanningProblem nominal{.system = &model_->system,
                                    .start = start,
                                    .blocked = {},
                                    .penalties = nullptr,
                                    .blocked_reward = L.params.obstacle_reward,
                                    .max_steps = pc.max_steps,
                                    .initial_q = {},
                                    .greedy_evaluator = {}};
      Pose2 from = pose;
      GroundedPlan g;
      if (a.is_lattice()) {
        g = lattice_plan(a, nominal, model_->static_solution.q, start);
      } else {
        if (a.state_of(pose) == kNoState) {
          const Vec2 c = a.state_center(start);
          from = {c.x(), c.y(), pose.phi};
        }
        g = ground_greedy_plan(a, nominal, model_->static_solution.q, from);
      }
      if (g.reached_goal && !g.actions.empty()) {
        std::vector<std::size_t> knots;
        const std::vector<Pose2> ref = reference_of(pose, from, g, knots);
        axis = knot_times(ref, knots, tracks);
      }
    }
    const double mean = axis.size() > 1 ? axis.back() / static_cast<double>(axis.size() - 1)
                                        : a.params().primitive_time_s /
                                              std::max(1.0, ctx_.config->reference_speedup);
    while (axis.back() < pc.person_forecast_s && static_cast<int>(axis.size()) <= pc.max_steps) {
      axis.push_back(axis.back() + mean);
    }
    return axis;
  }

  PlanningLayer::Impl& layer() const { return ctx_.planning->impl(); }

  // The experience store's key of the leg's table: the scenario, then the
  // map, robot, abstraction and goal states (q_experience.h).
  const std::string& experience_key() {
    if (model_->experience_key.empty()) {
      const Scenario& sc = *ctx_.scenario;
      const PlanningLayer::Impl& L = layer();
      model_->experience_key = ctx_.experience->scope() + "/" +
                               q_table_key(sc.grid, sc.robot, L.params, model_->system.goals(),
                                           lattice_seeds(sc.robot_start, sc.places));
    }
    return model_->experience_key;
  }

  // Whether a tracked person is within the slow radius (z2: half speed).
  bool in_z2(const Pose2& pose, const PersonTracks* tracks) const {
    if (tracks == nullptr) return false;
    const double r = ctx_.scenario->robot.slow_radius_m;
    return std::any_of(tracks->begin(), tracks->end(), [&](const PersonTrack& p) {
      return (p.position - pose.position()).norm() < r;
    });
  }

  // The observed cost of the leg's real execution (mission_experience.h):
  // each tick of following a plan, whether the robot was held up (slowed in
  // z2, stopped, or without a feasible MPC solution) where it is.
  void observe_execution(const Pose2& pose, const PersonTracks* tracks,
                         const MpcResultMessage* mpc) {
    const double dt = ctx_.scenario->control.dt_s;
    const bool following =
        plan_feasible_ && !reference_.empty() &&
        (pose.position() - goal_.position()).norm() > ctx_.config->goal_tolerance_m;
    bool held = (mpc != nullptr && !mpc->feasible) || in_z2(pose, tracks);
    if (has_last_pose_) {
      // Moving slower than this counts as stopped (the contact metrics' threshold).
      constexpr double kStoppedMS = 0.05;
      const double moved = (pose.position() - last_pose_.position()).norm();
      const double turned = std::abs(wrap_angle(pose.phi - last_pose_.phi));
      held = held || (moved < kStoppedMS * dt &&
                      turned < kStoppedMS * dt / std::max(ctx_.scenario->robot.radius_m, 1e-3));
    }
    last_pose_ = pose;
    has_last_pose_ = true;
    if (following) ctx_.experience->observe(pose.position(), dt, held);
  }

  // Plans (new goal) or replans (the other triggers) from `pose`.
  void plan(const Pose2& pose, const Pose2& goal, const PersonTracks* tracks,
            const std::string& trigger, double t) {
    const auto t0 = std::chrono::steady_clock::now();
    PlanningLayer::Impl& L = layer();
    const Abstraction& a = *L.abstraction;
    const PlanningConfig& pc = ctx_.scenario->planning;
    const ExecutiveConfig& cfg = *ctx_.config;
    RunTrace& trace = *ctx_.trace;
    const bool fresh = trigger == "new_goal";
    if (fresh) {
      held_s_ = 0.0;
      goal_ = goal;
      goal_name_ = place_name(goal);
      has_leg_ = true;
      model_ = &L.goal_model(goal);
    } else {
      ++trace.replans;
      trace.event(t, "replan", trigger);
    }
    const StateId start = a.is_lattice() ? lattice_start_state(a, pose) : a.nearest_state(pose);
    const std::vector<double> axis = time_axis(pose, start, tracks);
    const StepPenalties penalties = penalties_now(tracks, axis);
    PlanningProblem problem{.system = &model_->system,
                            .start = start,
                            .blocked = {},
                            .penalties = penalties.empty() ? nullptr : &penalties,
                            .blocked_reward = L.params.obstacle_reward,
                            .max_steps = pc.max_steps,
                            .initial_q = {},
                            .greedy_evaluator = {},
                            .episode_max_steps = pc.episode_max_steps,
                            .max_q_layers = pc.q_time_layers};
    const LearnerOptions lo = learner_options(pc);
    PlanRecord rec{.time_s = t,
                   .leg = ctx_.tasks->leg(),
                   .trigger = trigger,
                   .goal = goal_name_,
                   .learner = learner_};
    PlanResult result;
    // The table the plan is grounded on: the leg's learned one, which a new
    // leg hands on to its replanner (moved: on a plaza's Σ it is tens of MB).
    const std::vector<double>* plan_q = &result.q;
    std::vector<StateId> blocked;
    if (fresh) {
      if (pc.init == "static") problem.initial_q = model_->static_solution.q;
      if (ctx_.experience != nullptr) {
        // The last table learned for this goal, in this or an earlier mission.
        std::vector<double> q = ctx_.experience->q_table(
            experience_key(), model_->system.num_states(), model_->system.num_actions());
        if (!q.empty()) problem.initial_q = std::move(q);
      }
      const int episodes = cfg.leg_episodes >= 0 ? cfg.leg_episodes : pc.episodes;
      result = make_planner(learner_, lo)
                   ->solve(problem, {.max_episodes = episodes, .track_greedy_return = false}, rng_);
      if (!result.q.empty()) {
        replanner_ = std::make_unique<Replanner>(model_->system, make_planner(learner_, lo),
                                                 std::move(result.q), pc.max_steps,
                                                 L.params.obstacle_reward);
        plan_q = &replanner_->q();
      } else {
        replanner_ = std::make_unique<Replanner>(model_->system, make_planner(learner_, lo),
                                                 result.q, pc.max_steps, L.params.obstacle_reward);
      }
      if (ctx_.experience != nullptr && result.status == PlanStatus::kOk) {
        // The stationary (last) time layer: the part that does not depend
        // on this leg's forecasts.
        const int ns = model_->system.num_states(), na = model_->system.num_actions();
        const std::size_t layer = static_cast<std::size_t>(ns) * static_cast<std::size_t>(na);
        if (plan_q->size() >= layer) {
          ctx_.experience->keep_q_table(experience_key(), ns, na,
                                        std::span<const double>(*plan_q).last(layer));
        }
      }
    } else {
      // Cells are blocked only where persons stand now: earlier reports are stale.
      replanner_->clear_blocked();
      ReplanRequest req{.current = start, .newly_blocked = {}, .penalties = problem.penalties};
      if (trigger == "mpc_infeasible" && tracks != nullptr) {
        for (const PersonTrack& p : *tracks) {
          if ((p.position - pose.position()).norm() > cfg.block_radius_m) continue;
          const double r = ctx_.scenario->robot.radius_m + p.radius_m + pc.person_margin_m;
          for (StateId s : a.states_near(p.position, r)) req.newly_blocked.push_back(s);
        }
      }
      if (!req.newly_blocked.empty() && start != kNoState &&
          goal_reachable(model_->system, start, req.newly_blocked)) {
        // The leg's Q knows nothing of the blocked cells; learning restarts
        // from the exact static solution around them, which a short budget
        // then adapts to the persons' penalties.
        PlanningProblem around = problem;
        around.penalties = nullptr;
        for (StateId b : req.newly_blocked) {
          if (b != start) around.blocked.push_back(b);
        }
        replanner_ = std::make_unique<Replanner>(model_->system, make_planner(learner_, lo),
                                                 value_iteration(around, pc.gamma).q, pc.max_steps,
                                                 L.params.obstacle_reward);
      }
      result = replanner_->replan(
          req, rng_, {.max_episodes = cfg.replan_episodes, .track_greedy_return = false});
      for (StateId b : replanner_->blocked()) {
        if (b != start) blocked.push_back(b);
      }
      problem.blocked = blocked;
    }
    rec.episodes = static_cast<int>(result.episodes.size());
    rec.blocked_states = static_cast<int>(blocked.size());
    for (const EpisodeStats& e : result.episodes) rec.episode_returns.push_back(e.total_reward);

    reference_.clear();
    actions_.clear();
    ended_s_ = -1.0;
    progress_ = 0.0;
    last_plan_s_ = t;
    plan_feasible_ = false;
    if (result.status == PlanStatus::kInvalidProblem) {
      reason_ = "invalid planning problem: " + result.message;
    } else if (result.status == PlanStatus::kNoPlan && !fresh) {
      reason_ = result.message;
    } else {
      Pose2 from = pose;
      GroundedPlan g;
      if (a.is_lattice()) {
        // δ is exact from the representatives: the plan is walked on Σ.
        g = lattice_plan(a, problem, *plan_q, start);
        if (!g.reached_goal && blocked.empty()) {
          // As on the grid below: the static solution when the persons'
          // penalties left no plan that reaches the goal.
          PlanningProblem static_problem = problem;
          static_problem.penalties = nullptr;
          g = lattice_plan(a, static_problem, model_->static_solution.q, start);
        }
      } else {
        // A pose off the drivable cells (pushed aside near a wall) starts from
        // the centre of its nearest state, reached by a straight segment.
        if (a.state_of(pose) == kNoState && start != kNoState) {
          const Vec2 c = a.state_center(start);
          from = {c.x(), c.y(), pose.phi};
        }
        g = ground_greedy_plan(a, problem, *plan_q, from);
        if (!g.reached_goal && blocked.empty()) {
          // Ground the static solution when learning with the persons'
          // penalties did not reach the goal in the continuous dynamics
          // — on a new leg and on a replan with no cell blocked by a person:
          // the persons' penalties can make every short replan from a waiting
          // spot loop, so the robot would wait with "no plan" for good.
          PlanningProblem static_problem = problem;
          static_problem.penalties = nullptr;
          g = ground_greedy_plan(a, static_problem, model_->static_solution.q, from);
          if (!g.reached_goal && start != kNoState && from.x == pose.x && from.y == pose.y) {
            // Grounded from a pose close to a wall, the primitives hit it or
            // wander, and the robot waits with "no plan": start from its
            // state's centre, which the abstraction knows to be clear.
            const Vec2 c = a.state_center(start);
            const Pose2 centre{c.x(), c.y(), pose.phi};
            GroundedPlan from_centre =
                ground_greedy_plan(a, static_problem, model_->static_solution.q, centre);
            if (from_centre.reached_goal) {
              g = std::move(from_centre);
              from = centre;
            }
          }
        }
      }
      if (g.reached_goal) {
        plan_feasible_ = true;
        reason_.clear();
        actions_.assign(g.actions.begin(), g.actions.end());
        if (ctx_.record_horizons) rec.plan_poses = g.poses;
        std::vector<std::size_t> knots;
        reference_ = reference_of(pose, from, g, knots);
        rec.plan_states.assign(g.states.begin(), g.states.end());
        rec.step_times_s.assign(axis.begin(), axis.begin() + static_cast<std::ptrdiff_t>(std::min(
                                                                 axis.size(), g.states.size())));
        append_final_approach(a.params().speed_factor_m_s * a.substep_s());
      } else {
        reason_ = "the greedy plan does not reach the goal: " + g.message;
      }
    }
    rec.status = plan_feasible_ ? "ok" : "no_plan";
    rec.message = reason_;
    rec.actions = static_cast<int>(actions_.size());
    rec.reference = reference_;
    rec.wall_time_s = seconds_since(t0);
    if (!plan_feasible_) trace.event(t, "no_plan", reason_);
    if (trigger == "resume") trace.event(t, "resume", plan_feasible_ ? "plan" : "no plan");
    spdlog::info("{} seed {}: t {:.1f} s: {} ({}) to {}: {}", ctx_.scenario->name, ctx_.seed, t,
                 fresh ? "plan" : "replan", trigger, goal_name_,
                 plan_feasible_ ? fmt::format("{} actions", rec.actions) : "no plan: " + reason_);
    trace.plans.push_back(std::move(rec));
  }

  // A plan ends in the goal's cells, which may lie farther from the place
  // than the executive's goal tolerance: a robot that stopped in such a cell
  // (a replan starting in the goal set has no action) stood there for good,
  // replanning the same empty plan, up to half a cell diagonal off.
  // y then goes on in a straight line to the place, `step` metres a substep.
  void append_final_approach(double step) {
    if (reference_.empty() || step <= 0.0) return;
    const Vec2 end = reference_.back().position();
    const Vec2 d = goal_.position() - end;
    const double gap = d.norm();
    if (gap <= ctx_.config->goal_tolerance_m || gap > kFinalApproachMaxM) return;
    const double phi = std::atan2(d.x(), d.y());
    const int n = static_cast<int>(std::ceil(gap / step));
    for (int i = 1; i <= n; ++i) {
      const Vec2 q = end + d * (static_cast<double>(i) / n);
      reference_.push_back({q.x(), q.y(), phi});
    }
  }

  std::string place_name(const Pose2& p) const {
    for (const PlaceSpec& place : ctx_.scenario->places) {
      if (place.approach.x == p.x && place.approach.y == p.y) return place.name;
    }
    return fmt::format("({:.2f}, {:.2f})", p.x, p.y);
  }

  MissionContext& ctx_;
  Rng rng_;
  std::string learner_;
  bool has_leg_ = false;
  bool resume_ = false;
  Pose2 goal_{};
  std::string goal_name_;
  GoalModel* model_ = nullptr;
  std::unique_ptr<Replanner> replanner_;
  std::vector<Pose2> reference_;
  std::vector<ForecastPath> forecasts_;
  std::vector<ForecastPath> cross_forecasts_;
  std::vector<std::size_t> cross_index_;
  std::vector<char> cross_on_way_;
  std::vector<int> actions_;
  bool plan_feasible_ = false;
  std::string reason_;
  double progress_ = 0.0;
  double held_s_ = 0.0;  // time the pause held the robot on this leg
  double last_plan_s_ = -1e9;
  double ended_s_ = -1.0;
  // The pose of the last tick (whether the robot stood still since).
  Pose2 last_pose_{};
  bool has_last_pose_ = false;
};

}  // namespace

void register_planner_component(ComponentRegistry& registry, MissionContext& context) {
  registry.add({.type = "rl_planner",
                .description = "reinforcement-learning planner on the abstraction Σ (plans, "
                               "replans, reference y)",
                .ports = planner_ports(),
                .algorithms = with_default(planner_names(), context.scenario->planning.learner),
                .factory = [&context](const ComponentDecl&) {
                  return std::make_unique<PlannerComponent>(context);
                }});
}

}  // namespace strata
