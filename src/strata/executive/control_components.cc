// The control layer's components: person_tracker (identification), mpc
// (ExperienceGuidedMpc with a solver from the registry) and hold_position.
// This file includes the control headers only (the planning layer's stay in
// planner_component.cc).

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "strata/control/experience_policy.h"
#include "strata/control/mpc_problem.h"
#include "strata/control/mpc_solver.h"
#include "strata/control/passive_safety.h"
#include "strata/control/person_prediction.h"
#include "strata/executive/components.h"
#include "strata/executive/evasion.h"
#include "strata/executive/fault_solver.h"
#include "strata/executive/person_trails.h"
#include "strata/executive/planning_layer.h"
#include "strata/knowledge/knowledge_base.h"

namespace strata {

EvasionSettings evasion_settings(const MissionContext& ctx) {
  const ExecutiveConfig& e = *ctx.config;
  return {.dt_s = ctx.scenario->control.dt_s,
          .horizon_s = e.evade_horizon_s,
          .margin_m = e.evade_margin_m,
          .growth_m_s = e.evade_growth_m_s,
          .walking_speed_m_s = 0.15,
          .static_margin_m = ctx.scenario->control.static_margin_m};
}

namespace {
MovingDisc disc_of(const PersonTrack& t) {
  return {.position = t.position, .velocity = t.velocity, .radius_m = t.radius_m};
}

}  // namespace

void person_forecasts(const MissionContext& ctx, const PersonTracks& tracks, double t,
                      std::vector<ForecastPath>& out) {
  out.clear();
  const EvasionSettings s = evasion_settings(ctx);
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const int person = tracks[i].id >= 0 ? tracks[i].id : static_cast<int>(i);
    if (ctx.trails != nullptr && ctx.config->evade_trail_hypotheses > 0 &&
        ctx.trails->estimate(person) != nullptr) {
      ctx.trails->forecasts(person, t, s, out);
    } else {
      out.push_back(constant_velocity_forecast(person, disc_of(tracks[i]), s));
    }
  }
}

// The pace assumed of a person not yet seen walking, m/s.
constexpr double kUnknownWalkSpeedMS = 0.7;
// Trail samples (one per 0.2 s walking) after which a person's ways are known.
constexpr std::size_t kKnownWalkSamples = 10;
// How long after a person came into view it gets the fan of unknown ways, s.
constexpr double kFanS = 5.0;
// A person turns back this far (beyond its radius) before a wall, m, after
// standing there this long, s (the shortest dwell of the kitchen's persons).
constexpr double kWallGapM = 0.1;
constexpr double kTurnDwellS = 0.5;

void crossing_forecasts(const MissionContext& ctx, const PersonTracks& tracks, double t,
                        const EvasionSettings& s, std::vector<ForecastPath>& out) {
  out.clear();
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const int person = tracks[i].id >= 0 ? tracks[i].id : static_cast<int>(i);
    const std::size_t first = out.size();
    const MovingDisc* est = ctx.trails != nullptr ? ctx.trails->estimate(person) : nullptr;
    const MovingDisc track = est != nullptr ? *est : disc_of(tracks[i]);
    if (est != nullptr) {
      ctx.trails->forecasts(person, t, s, out, true);
    } else {
      out.push_back(constant_velocity_forecast(person, track, s));
    }
    if (out.size() == first) continue;
    const double v = track.velocity.norm();
    // Just after it came into view, a person not yet seen walking far (a
    // few noisy samples aside) may set off any way: fan out.
    if (ctx.trails != nullptr && v < kUnknownWalkSpeedMS &&
        t - ctx.trails->first_seen_s(person) < kFanS &&
        ctx.trails->samples(person) < kKnownWalkSamples) {
      constexpr int kFan = 16;
      for (int j = 0; j < kFan; ++j) {
        const double a = 2.0 * std::numbers::pi * j / kFan;
        MovingDisc d = track;
        d.velocity = kUnknownWalkSpeedMS * Vec2(std::sin(a), std::cos(a));
        out.push_back(constant_velocity_forecast(person, d, s));
      }
    }
    if (!out[first].walking) continue;
    if (ctx.config->cross_turn_back_at_walls) {
      // Persons turn back before a wall: the straight forecast, walked into
      // one, stands there a moment and walks back (on the first leg no way
      // is known yet, and the robot crossed in front of anna's stand at
      // the west wall just before she turned back).
      const ForecastPath& cv = out[first];
      const DistanceField& field = ctx.scenario->distance_field;
      const double need = cv.radius_m + kWallGapM;
      std::size_t stop = 0;
      for (std::size_t k = 1; k < cv.positions.size() && stop == 0; ++k) {
        if (field.distance(cv.positions[k]) < need) stop = k - 1;
      }
      if (stop > 0) {
        ForecastPath back{.person = person,
                          .radius_m = cv.radius_m,
                          .walking = true,
                          .positions = {},
                          .primary = false};
        const auto dwell = static_cast<std::size_t>(std::lround(kTurnDwellS / s.dt_s));
        // Back the way it came, up to where it is now: a person turning at
        // a wall returns along its way, and forecasting it past where it
        // stands now would block ground it does not reach.
        const Vec2 turn = cv.positions[stop];
        for (std::size_t k = 0; k < cv.positions.size(); ++k) {
          if (k <= stop) {
            back.positions.push_back(cv.positions[k]);
          } else if (k <= stop + dwell) {
            back.positions.push_back(turn);
          } else {
            back.positions.push_back(cv.positions[stop - std::min(stop, k - stop - dwell)]);
          }
        }
        out.push_back(std::move(back));
      }
    }
    // Persons change their pace mid-way: a faster and a slower one.
    const double fastest = ctx.trails != nullptr ? ctx.trails->max_speed(person) : 0.0;
    const double faster = std::max(v * ctx.config->cross_speedup, std::min(fastest, 2.0 * v));
    for (const double speed : {faster, 0.6 * v}) {
      MovingDisc d = track;
      d.velocity = track.velocity * (speed / v);
      out.push_back(constant_velocity_forecast(person, d, s));
    }
  }
}

namespace {

PortSpec in(std::string name, PortType type, bool required, std::string description) {
  return input_port(std::move(name), type, required, std::move(description));
}
PortSpec out(std::string name, PortType type, std::string description) {
  return output_port(std::move(name), type, std::move(description));
}

PortSpecs tracker_ports() {
  return {.inputs = {in("pose", PortType::kPose, true, "robot pose"),
                     in("persons", PortType::kPersonTracks, true, "measured person positions")},
          .outputs = {out("tracks", PortType::kPersonTracks, "fitted positions and velocities"),
                      out("min_person_distance", PortType::kNumber,
                          "smallest clearance to a person beyond both radii, m"),
                      out("way_clear", PortType::kFlag,
                          "every person farther than executive.way_clear_distance_m"),
                      out("person_threat", PortType::kFlag,
                          "a walking person's forecast comes too close to the robot's spot "
                          "(executive.evade_*)"),
                      out("forecasts", PortType::kPersonForecasts,
                          "the hypotheses above as one forecast per person, equally weighted")}};
}

// The smallest clearance (beyond both radii) between a robot standing at `c`
// and the persons over the next lookahead_s, by constant-velocity prediction.
double predicted_clearance(const MissionContext& ctx, const Vec2& c, const PersonTracks& tracks) {
  const double rr = ctx.scenario->robot.radius_m;
  const double lookahead = ctx.config->lookahead_s;
  const int steps = std::max(0, static_cast<int>(std::ceil(lookahead / 0.1)));
  double best = std::numeric_limits<double>::infinity();
  for (const PersonTrack& p : tracks) {
    for (int k = 0; k <= steps; ++k) {
      const Vec2 q = p.position + p.velocity * (std::min(k * 0.1, lookahead));
      best = std::min(best, (q - c).norm() - p.radius_m - rr);
    }
  }
  return best;
}

// One Kalman tracker per person name (identification, SPEC §1.3).
class TrackerComponent final : public Component {
 public:
  explicit TrackerComponent(MissionContext& ctx) : Component(tracker_ports()), ctx_(ctx) {}

 private:
  void do_step(ComponentContext& c) override {
    const Pose2* pose = c.input_as<Pose2>("pose");
    const PersonTracks* measured = c.input_as<PersonTracks>("persons");
    if (pose == nullptr || measured == nullptr) return;
    const double t = c.time_s();
    const double dt = last_s_ < 0 ? ctx_.scenario->control.dt_s : t - last_s_;
    last_s_ = t;
    PersonTracks tracks;
    tracks.reserve(measured->size());
    double min_clearance = std::numeric_limits<double>::infinity();
    for (const PersonTrack& m : *measured) {
      auto it = trackers_.find(m.name);
      if (it == trackers_.end()) {
        it = trackers_
                 .emplace(m.name, PersonTracker(ctx_.scenario->control.prediction,
                                                std::max(ctx_.scenario->measurement_noise_m, 1e-4),
                                                m.radius_m))
                 .first;
      }
      const auto id = ids_.try_emplace(m.name, static_cast<int>(ids_.size())).first->second;
      // A measurement that is not finite (not measured, or a NaN: faults.h)
      // is rejected; the track coasts at its fitted velocity from the last
      // one accepted, and the next one is fused over the whole gap.
      Coast& k = coast_[m.name];
      const double gap = k.coasting ? t - k.accepted_s : dt;
      if (it->second.update(m.position, gap > 0 ? gap : ctx_.scenario->control.dt_s)) {
        k = {.accepted_s = t, .coasting = false};
      } else {
        k.coasting = it->second.initialised();
      }
      if (!it->second.initialised()) continue;
      PersonTrack tr{.name = m.name,
                     .id = id,
                     .position = it->second.position(),
                     .velocity = it->second.velocity(),
                     .radius_m = m.radius_m};
      if (k.coasting) tr.position += tr.velocity * (t - k.accepted_s);
      min_clearance = std::min(min_clearance, (tr.position - pose->position()).norm() -
                                                  tr.radius_m - ctx_.scenario->robot.radius_m);
      tracks.push_back(std::move(tr));
    }
    if (!std::isfinite(min_clearance)) min_clearance = 1e6;
    tracks_ = tracks;
    c.send("tracks", std::move(tracks));
    c.send("min_person_distance", min_clearance);
    c.send("way_clear", predicted_clearance(ctx_, pose->position(), tracks_) >
                            ctx_.config->way_clear_distance_m);
    const EvasionSettings s = evasion_settings(ctx_);
    if (ctx_.trails != nullptr) {
      for (std::size_t i = 0; i < measured->size(); ++i) {
        const PersonTrack& m = (*measured)[i];
        if (!m.position.allFinite()) continue;  // rejected above
        ctx_.trails->observe(ids_.at(m.name), m.position, m.radius_m, t, s);
      }
    }
    person_forecasts(ctx_, tracks_, t, forecasts_);
    if (ctx_.record_horizons) {
      ForecastRecord rec{.time_s = t, .step_s = s.dt_s, .hypotheses = {}};
      for (const ForecastPath& f : forecasts_) {
        rec.hypotheses.push_back({.person = f.person,
                                  .walking = f.walking,
                                  .primary = f.primary,
                                  .positions = f.positions});
      }
      ctx_.trace->forecasts.push_back(std::move(rec));
    }
    c.send("person_threat",
           standing_threat(pose->position(), ctx_.scenario->robot.radius_m, forecasts_, s).threat);
    c.send("forecasts", as_person_forecasts(forecasts_, tracks_, t, s.dt_s));
  }

  // One PersonForecast per person from its hypotheses (ForecastPath), each
  // weighted alike: the evasion forecasts carry no probabilities.
  static PersonForecasts as_person_forecasts(const std::vector<ForecastPath>& paths,
                                             const PersonTracks& tracks, double t, double dt) {
    PersonForecasts out(tracks.size());
    std::map<int, std::size_t> index;
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      index[tracks[i].id] = i;
      out[i].person = tracks[i].id;
      out[i].name = tracks[i].name;
      out[i].radius_m = tracks[i].radius_m;
      out[i].t0_s = t;
      out[i].step_s = dt;
    }
    for (const ForecastPath& f : paths) {
      const auto it = index.find(f.person);
      if (it == index.end()) continue;
      out[it->second].hypotheses.push_back(
          {.kind = HypothesisKind::kConstantVelocity, .weight = 1.0, .positions = f.positions});
    }
    for (PersonForecast& f : out) {
      for (ForecastHypothesis& h : f.hypotheses)
        h.weight = 1.0 / static_cast<double>(f.hypotheses.size());
    }
    return out;
  }

  MissionContext& ctx_;
  std::map<std::string, PersonTracker, std::less<>> trackers_;
  std::map<std::string, int, std::less<>> ids_;  // PersonTrack::id by name
  PersonTracks tracks_;
  std::vector<ForecastPath> forecasts_;
  struct Coast {
    double accepted_s = -1.0;  ///< time of the last accepted measurement
    bool coasting = false;     ///< the measurements since were rejected
  };
  std::map<std::string, Coast, std::less<>> coast_;
  double last_s_ = -1.0;
};

// The MPC problem at the current tick from the component's inputs.
void fill_problem(const MissionContext& ctx, const Pose2& pose, const PersonTracks* tracks,
                  MpcProblem& p) {
  const Scenario& sc = *ctx.scenario;
  p.robot = sc.robot;
  p.config = sc.control;
  p.x0 = RobotState(pose.x, pose.y, pose.phi);
  p.map = &sc.distance_field;
  const int h = sc.control.horizon;
  const double dt = sc.control.dt_s;
  p.persons.resize(tracks ? tracks->size() : 0);
  bool near = false;
  for (std::size_t i = 0; i < p.persons.size(); ++i) {
    const PersonTrack& tr = (*tracks)[i];
    PredictedDisc& f = p.persons[i];
    f.radius_m = tr.radius_m;
    f.positions.resize(static_cast<std::size_t>(h) + 1);
    for (int j = 0; j <= h; ++j)
      f.positions[static_cast<std::size_t>(j)] = tr.position + tr.velocity * (j * dt);
    near = near || (tr.position - pose.position()).norm() < sc.robot.slow_radius_m;
  }
  p.z0 = near ? RobotLocation::kZ2 : RobotLocation::kZ1;
}

void record(MissionContext& ctx, double t, const char* component, const std::string& solver,
            const MpcProblem& p, const MpcResult& r, const char* kb) {
  RunTrace& trace = *ctx.trace;
  if (r.status == MpcStatus::kInfeasible) {
    ++trace.infeasible_solves;
  }
  if (!r.ok()) {
    spdlog::debug("{} seed {}: t {:.1f} s: {} ({}) {}: {}{}", ctx.scenario->name, ctx.seed, t,
                  component, solver, to_string(r.status), to_string(r.cause.kind),
                  r.cause.person >= 0 ? fmt::format(" (person {})", r.cause.person) : "");
  }
  MpcSolveRecord rec{.time_s = t,
                     .component = component,
                     .solver = solver,
                     .status = to_string(r.status),
                     .cause = r.ok() ? "" : to_string(r.cause.kind),
                     .cause_person = r.ok() ? -1 : r.cause.person,
                     .solve_time_us = r.solve_time_us,
                     .iterations = r.iterations,
                     .cost = r.cost,
                     .kb = kb,
                     .used_fallback = r.used_fallback};
  if (ctx.record_horizons) {
    MpcHorizonRecord& h = rec.horizon;
    for (const RobotState& x : r.states) h.predicted.emplace_back(x[0], x[1]);
    for (const RobotState& y : p.reference) h.reference.emplace_back(y[0], y[1]);
    for (std::size_t i = 0; i < p.persons.size(); ++i) {
      const PredictedDisc& f = p.persons[i];
      h.forbidden.push_back(
          {.person = static_cast<int>(i),
           .radius_m = p.robot.radius_m + f.radius_m + p.config.person_margin_m,
           .centres = f.positions.size() > 1
                          ? std::vector<Vec2>(f.positions.begin() + 1, f.positions.end())
                          : std::vector<Vec2>{}});
    }
  }
  trace.mpc.push_back(std::move(rec));
}

MpcResultMessage command_of(const MpcResult& r, bool feasible) {
  return {.feasible = feasible,
          .braking = false,
          .speed_m_s = r.inputs.empty() ? 0.0 : r.inputs.front()[0],
          .turn_rate_rad_s = r.inputs.empty() ? 0.0 : r.inputs.front()[1],
          .cost = r.cost,
          .solve_time_us = r.solve_time_us,
          .iterations = r.iterations};
}

// Every command leaves the robot a braking manoeuvre clear of the persons'
// forecasts (control/passive_safety.h), or it brakes. `now` is the input
// applied now (the robot's odometry, or the last one this component sent).
void send_safe(MissionContext& ctx, ComponentContext& c, const Pose2& pose, RobotInput& now,
               MpcResultMessage cmd) {
  const Scenario& sc = *ctx.scenario;
  if (const RobotVelocity* v = c.input_as<RobotVelocity>("velocity")) {
    now = RobotInput(v->speed_m_s, v->turn_rate_rad_s);
  }
  const PersonForecasts* forecasts = c.input_as<PersonForecasts>("forecasts");
  const BrakingCheckConfig bc{.dt_s = sc.control.dt_s,
                              .min_weight = sc.control.hypothesis_min_weight,
                              .slow_radius_m = sc.robot.slow_radius_m,
                              .substeps = 10,
                              .margin_m = 0.0,
                              .map = &sc.distance_field};
  const SafeCommand safe =
      passive_safety(sc.robot, RobotState(pose.x, pose.y, pose.phi), now,
                     RobotInput(cmd.speed_m_s, cmd.turn_rate_rad_s),
                     forecasts != nullptr ? std::span<const PersonForecast>(*forecasts)
                                          : std::span<const PersonForecast>(),
                     c.time_s(), bc);
  RunTrace& trace = *ctx.trace;
  if (safe.braking) ++trace.braking_ticks;
  if (safe.ics) {
    ++trace.braking_ics_entered;
    trace.event(c.time_s(), "braking_ics", "no braking manoeuvre stays clear of the forecasts");
  }
  cmd.speed_m_s = safe.input[0];
  cmd.turn_rate_rad_s = safe.input[1];
  cmd.braking = safe.braking;
  now = safe.input;
  c.send("command", cmd);
}

PortSpec safety_input(const char* name) {
  return std::string_view(name) == "forecasts"
             ? in("forecasts", PortType::kPersonForecasts, false,
                  "the persons' forecasts of the braking check")
             : in("velocity", PortType::kVelocity, false, "the input applied now (odometry)");
}

PortSpecs mpc_ports() {
  return {.inputs = {in("pose", PortType::kPose, true, "robot pose"),
                     in("reference", PortType::kReferenceTrajectory, true,
                        "y(t_k) .. y(t_k+H) from the planning layer"),
                     in("tracks", PortType::kPersonTracks, false, "tracked persons"),
                     safety_input("forecasts"), safety_input("velocity")},
          .outputs = {out("command", PortType::kMpcResult,
                          "the first input of the solve and whether it was feasible")}};
}

// MPC with the knowledge base; the terminal region around y(t_k+H) makes
// "cannot follow the plan" an infeasible problem that the planner answers.
class MpcComponent final : public Component {
 public:
  explicit MpcComponent(MissionContext& ctx) : Component(mpc_ports()), ctx_(ctx) {}

 private:
  void do_activate(std::string_view algorithm) override {
    const std::string name =
        algorithm.empty() ? ctx_.scenario->control.solver : std::string(algorithm);
    if (name == solver_name_) return;
    solver_name_ = name;
    guided_.reset();
    solver_ = with_solver_faults(make_mpc_solver(name, ctx_.scenario->control), ctx_);  // faults
    if (ctx_.kb != nullptr) guided_ = std::make_unique<ExperienceGuidedMpc>(*solver_, *ctx_.kb);
    previous_.clear();
  }
  void do_deactivate() override { previous_.clear(); }

  void do_step(ComponentContext& c) override {
    const Pose2* pose = c.input_as<Pose2>("pose");
    const ReferenceTrajectory* ref = c.input_as<ReferenceTrajectory>("reference");
    if (pose == nullptr || !solver_) return;
    if (ref == nullptr || ref->poses.empty()) {
      // No plan to follow (the planner found none this tick): stop. Sending
      // nothing would leave the last command on the output, and the robot
      // would go on driving it, into a wall if it must.
      // Nothing was solved, so nothing infeasible is reported.
      previous_.clear();
      send_safe(ctx_, c, *pose, sent_, MpcResultMessage{.feasible = true});
      return;
    }
    fill_problem(ctx_, *pose, c.input_as<PersonTracks>("tracks"), problem_);
    const int h = problem_.horizon();
    problem_.reference.resize(static_cast<std::size_t>(h));
    for (int j = 1; j <= h; ++j) {
      const Pose2& y =
          ref->poses[std::min<std::size_t>(static_cast<std::size_t>(j), ref->poses.size() - 1)];
      problem_.reference[static_cast<std::size_t>(j - 1)] = RobotState(y.x, y.y, y.phi);
    }
    problem_.has_goal = true;
    problem_.goal = {.center = problem_.reference.back().head<2>(),
                     .radius_m = ctx_.config->terminal_radius_m};
    // u_{-1} of the rate bounds is the input the base applies now.
    if (const RobotVelocity* v = c.input_as<RobotVelocity>("velocity")) {
      problem_.previous_input = RobotInput(v->speed_m_s, v->turn_rate_rad_s);
    } else {
      problem_.previous_input = sent_;
    }
    const char* kb = "";
    if (guided_) {
      if (ctx_.kb->config().enabled && ctx_.kb->size() > 0) ++ctx_.trace->kb_lookups;
      const KbStepResult k = guided_->solve(problem_, previous_, result_);
      kb = to_string(k.outcome);
      if (k.outcome == KbOutcome::kHit) ++ctx_.trace->kb_hits;
      if (k.outcome == KbOutcome::kWarm) ++ctx_.trace->kb_warm;
    } else {
      solver_->solve_into(problem_, previous_, workspace_, result_);
    }
    record(ctx_, c.time_s(), "mpc", solver_name_, problem_, result_, kb);
    const bool feasible = result_.ok();
    if (!feasible) {
      ctx_.trace->event(
          c.time_s(), "mpc_infeasible",
          std::string(to_string(result_.cause.kind)) +
              (result_.cause.person >= 0 ? " (person " + std::to_string(result_.cause.person) + ")"
                                         : ""));
      // The plan cannot be followed; until the planner answers, move only
      // for safety: the same problem without the terminal region.
      problem_.has_goal = false;
      solver_->solve_into(problem_, {}, workspace_, safe_);
      record(ctx_, c.time_s(), "mpc_safety", solver_name_, problem_, safe_, "");
      const MpcResult& applied = safe_.ok() ? safe_ : result_;
      previous_ = applied.inputs;
      send_safe(ctx_, c, *pose, sent_, command_of(applied, false));
      return;
    }
    previous_ = result_.inputs;
    send_safe(ctx_, c, *pose, sent_, command_of(result_, true));
  }

  MissionContext& ctx_;
  std::string solver_name_;
  std::unique_ptr<MpcSolver> solver_;
  std::unique_ptr<ExperienceGuidedMpc> guided_;
  std::unique_ptr<MpcWorkspace> workspace_;
  MpcProblem problem_;
  MpcResult result_;
  MpcResult safe_;
  std::vector<RobotInput> previous_;
  RobotInput sent_ = RobotInput::Zero();
};

PortSpecs holder_ports() {
  return {.inputs = {in("pose", PortType::kPose, true, "robot pose"),
                     in("tracks", PortType::kPersonTracks, false, "tracked persons"),
                     safety_input("forecasts"), safety_input("velocity")},
          .outputs = {out("command", PortType::kMpcResult, "the input that holds the pose"),
                      out("holding", PortType::kFlag, "a pose is being held")}};
}

// Holds a safe pose: where it was activated while no person is predicted to
// come near it; otherwise the nearest spot (rings up to 1.5 m around the
// robot, reachable in a straight line) that the persons' predictions keep
// clear of, or the best one there is. Persons do not yield, so a robot that
// only stood still would be walked into. The robot drives there by MPC with
// the persons' forbidden regions.
class HoldComponent final : public Component {
 public:
  explicit HoldComponent(MissionContext& ctx) : Component(holder_ports()), ctx_(ctx) {}

 private:
  // The solver is control.solver unless the mode names one, as for `mpc`.
  void do_activate(std::string_view algorithm) override {
    has_hold_ = false;
    const std::string name =
        algorithm.empty() ? ctx_.scenario->control.solver : std::string(algorithm);
    if (name == solver_name_) return;
    solver_name_ = name;
    solver_ = with_solver_faults(make_mpc_solver(name, ctx_.scenario->control), ctx_);  // faults
    workspace_.reset();
    previous_.clear();
  }

  Pose2 safe_spot(const Pose2& pose, const PersonTracks& tracks) const {
    const Scenario& sc = *ctx_.scenario;
    const double need = ctx_.config->way_clear_distance_m;
    // A spot's planning cell must stay drivable (the disc at the cell's
    // centre free), or the planner could not start from it: keep half a
    // cell diagonal more clearance.
    const double rr = sc.robot.radius_m + sc.control.static_margin_m +
                      0.5 * std::sqrt(2.0) * sc.planning.cell_size_m;
    auto free_line = [&](const Vec2& a, const Vec2& b) {
      const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.05)));
      for (int i = 0; i <= n; ++i) {
        if (sc.distance_field.distance(a + (b - a) * (static_cast<double>(i) / n)) < rr)
          return false;
      }
      return true;
    };
    const Vec2 here = pose.position();
    const double here_clearance = predicted_clearance(ctx_, here, tracks);
    if (here_clearance > need) return pose;
    Vec2 best = here;
    double best_score = here_clearance;
    for (int ring = 1; ring <= 5; ++ring) {
      const double r = 0.3 * ring;
      for (int k = 0; k < 16; ++k) {
        const double a = k * (std::numbers::pi / 8.0);
        const Vec2 cand = here + r * Vec2(std::sin(a), std::cos(a));
        if (!free_line(here, cand)) continue;
        const double c = predicted_clearance(ctx_, cand, tracks);
        // Safe spots: the nearest wins; otherwise the clearest.
        const double score = c > need ? 100.0 - r : c;
        if (score > best_score) {
          best_score = score;
          best = cand;
        }
      }
      if (best_score > 50.0) break;
    }
    const Vec2 d = best - here;
    const double phi = d.norm() > 0.05 ? std::atan2(d.x(), d.y()) : pose.phi;
    return {best.x(), best.y(), phi};
  }

  void do_step(ComponentContext& c) override {
    const Pose2* pose = c.input_as<Pose2>("pose");
    if (pose == nullptr || !solver_) return;
    const PersonTracks* tracks = c.input_as<PersonTracks>("tracks");
    if (!has_hold_) {
      hold_ = *pose;
      anchor_ = *pose;
      has_hold_ = true;
      previous_.clear();
      chosen_s_ = -1e9;
    }
    if (tracks != nullptr && c.time_s() - chosen_s_ >= 0.5 - 1e-9) {
      // Back to the anchor (where the hold began) once it is safe again.
      hold_ =
          predicted_clearance(ctx_, anchor_.position(), *tracks) > ctx_.config->way_clear_distance_m
              ? anchor_
              : safe_spot(*pose, *tracks);
      chosen_s_ = c.time_s();
    }
    fill_problem(ctx_, *pose, tracks, problem_);
    problem_.reference.assign(static_cast<std::size_t>(problem_.horizon()),
                              RobotState(hold_.x, hold_.y, hold_.phi));
    problem_.has_goal = false;
    // u_{-1} of the rate bounds is the input the base applies now.
    if (const RobotVelocity* v = c.input_as<RobotVelocity>("velocity")) {
      problem_.previous_input = RobotInput(v->speed_m_s, v->turn_rate_rad_s);
    } else {
      problem_.previous_input = sent_;
    }
    solver_->solve_into(problem_, previous_, workspace_, result_);
    record(ctx_, c.time_s(), "holder", solver_name_, problem_, result_, "");
    const bool ok = result_.ok();
    previous_ = result_.inputs;
    send_safe(ctx_, c, *pose, sent_, command_of(result_, ok));
    c.send("holding", true);
  }

  MissionContext& ctx_;
  std::string solver_name_;
  std::unique_ptr<MpcSolver> solver_;
  std::unique_ptr<MpcWorkspace> workspace_;
  MpcProblem problem_;
  MpcResult result_;
  std::vector<RobotInput> previous_;
  RobotInput sent_ = RobotInput::Zero();
  Pose2 hold_{};
  Pose2 anchor_{};
  double chosen_s_ = -1e9;
  bool has_hold_ = false;
};

PortSpecs evader_ports() {
  return {.inputs = {in("pose", PortType::kPose, true, "robot pose"),
                     in("tracks", PortType::kPersonTracks, true, "tracked persons"),
                     safety_input("forecasts"), safety_input("velocity")},
          .outputs = {out("command", PortType::kMpcResult,
                          "the first input of the chosen escape manoeuvre"),
                      out("evading", PortType::kFlag, "the robot moves out of a person's way")}};
}

// Steps out of walking persons' ways (evasion.h): a receding-horizon choice
// among open-loop manoeuvres over executive.evade_horizon_s, standing still
// when that is safe.
class EvadeComponent final : public Component {
 public:
  explicit EvadeComponent(MissionContext& ctx)
      : Component(evader_ports()),
        ctx_(ctx),
        planner_(ctx.scenario->robot, evasion_settings(ctx), &ctx.scenario->distance_field) {
    planner_.set_primary_fallback(ctx.config->evade_primary_fallback);
  }

 private:
  void do_activate(std::string_view) override { planner_.reset(); }

  void do_step(ComponentContext& c) override {
    const Pose2* pose = c.input_as<Pose2>("pose");
    const PersonTracks* tracks = c.input_as<PersonTracks>("tracks");
    if (pose == nullptr || tracks == nullptr) return;
    const auto t0 = std::chrono::steady_clock::now();
    person_forecasts(ctx_, *tracks, c.time_s(), forecasts_);
    const PlaceSpec* goal = ctx_.tasks != nullptr ? ctx_.tasks->goal() : nullptr;
    const RobotState x(pose->x, pose->y, pose->phi);
    RobotInput u;
    if (goal != nullptr && ctx_.planning != nullptr && ctx_.config->evade_towards_goal) {
      // Make way towards the goal while staying clear: the planning layer's
      // static value of each manoeuvre's end (obstacle-aware), then the
      // straight distance within a cell.
      const Pose2 g = goal->approach;
      PlanningLayer* planning = ctx_.planning;
      const WayMap* ways = ctx_.trails != nullptr ? ctx_.trails->way_map() : nullptr;
      const double rr = ctx_.scenario->robot.radius_m;
      const double way_margin = ctx_.config->way_margin_m;
      const double way_weight = ctx_.config->way_weight;
      u = planner_.plan(x, forecasts_, [=](const RobotState& e) {
        const double v = planning->path_cost(Pose2{e[0], e[1], e[2]}, g);
        const double d = (Vec2(e[0], e[1]) - g.position()).norm();
        // Persons do not yield: an escape ending on a person's way is walked
        // into later, so it costs like a long detour.
        const double off = ways != nullptr
                               ? std::max(0.0, way_margin - ways->clearance(Vec2(e[0], e[1]), rr))
                               : 0.0;
        return (std::isfinite(v) ? v : 1e6) + 0.5 * d + way_weight * off;
      });
    } else {
      u = planner_.plan(x, forecasts_);
    }
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    if (planner_.last_braked()) {
      ctx_.trace->event(c.time_s(), "evade_brake", "contact looks unavoidable");
    }
    const bool moving = std::abs(u[0]) > 1e-9 || std::abs(u[1]) > 1e-9;
    send_safe(ctx_, c, *pose, sent_,
              MpcResultMessage{.feasible = !planner_.last_braked(),
                               .braking = false,
                               .speed_m_s = u[0],
                               .turn_rate_rad_s = u[1],
                               .cost = -planner_.last_score(),
                               .solve_time_us = us,
                               .iterations = 1});
    c.send("evading", moving);
  }

  MissionContext& ctx_;
  EvasionPlanner planner_;
  std::vector<ForecastPath> forecasts_;
  RobotInput sent_ = RobotInput::Zero();
};

}  // namespace

void register_control_components(ComponentRegistry& registry, MissionContext& context) {
  registry.add({.type = "person_tracker",
                .description = "identifies each person's motion model (Kalman, constant velocity)",
                .ports = tracker_ports(),
                .algorithms = {},
                .factory = [&context](const ComponentDecl&) {
                  return std::make_unique<TrackerComponent>(context);
                }});
  registry.add({.type = "mpc",
                .description = "model predictive control with the knowledge base",
                .ports = mpc_ports(),
                .algorithms = with_default(mpc_solver_names(), context.scenario->control.solver),
                .factory = [&context](const ComponentDecl&) {
                  return std::make_unique<MpcComponent>(context);
                }});
  registry.add({.type = "hold_position",
                .description = "stands still at a safe pose, stepping aside for persons",
                .ports = holder_ports(),
                .algorithms = with_default(mpc_solver_names(), context.scenario->control.solver),
                .factory = [&context](const ComponentDecl&) {
                  return std::make_unique<HoldComponent>(context);
                }});
  registry.add({.type = "evade_persons",
                .description = "steps out of walking persons' forecast ways (long-horizon escape)",
                .ports = evader_ports(),
                .algorithms = {},
                .factory = [&context](const ComponentDecl&) {
                  return std::make_unique<EvadeComponent>(context);
                }});
}

}  // namespace strata
