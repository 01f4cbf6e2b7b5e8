#include "strata/executive/mission.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "strata/adaptation/mode_controller.h"
#include "strata/adaptation/mode_switch_diagram.h"
#include "strata/core/cpu_time.h"
#include "strata/core/geometry.h"
#include "strata/executive/components.h"
#include "strata/executive/faults.h"
#include "strata/executive/mission_experience.h"
#include "strata/executive/person_trails.h"
#include "strata/executive/planning_layer.h"
#include "strata/executive/simulator.h"
#include "strata/executive/social_metrics.h"
#include "strata/executive/task_list.h"
#include "strata/executive/trajectory_csv.h"
#include "strata/knowledge/knowledge_base.h"
#include "strata/world/connectivity.h"

namespace strata {

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// Smallest clearance of the robot's disc to static obstacles along its
// straight motion from a to b, from the distance field at points no farther
// apart than a quarter of the map resolution.
double swept_static_clearance(const DistanceField& field, const Vec2& a, const Vec2& b,
                              double radius_m, double resolution_m) {
  const double len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / (0.25 * resolution_m))));
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i) {
    const Vec2 p = a + (b - a) * (static_cast<double>(i) / n);
    best = std::min(best, field.distance(p) - radius_m);
  }
  return best;
}

std::vector<std::uint8_t> presence(const WorldSimulator& world) {
  std::vector<std::uint8_t> out;
  for (const PersonAutomaton& p : world.persons()) out.push_back(p.present() ? 1 : 0);
  return out;
}

}  // namespace

std::string_view default_adaptation_yaml() {
  return builtin_kitchen_yaml();
}

MissionResult run_mission(const Scenario& sc, const MissionOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0_us = thread_cpu_us();
  MissionResult result;
  result.scenario = sc.name;
  result.seed = opt.seed.value_or(sc.seed);
  result.robot_radius_m = sc.robot.radius_m;
  RunTrace& trace = result.trace;

  const double limit_s = sc.tasks.empty() ? sc.duration_s : opt.executive.max_mission_s;
  WorldSimulator world(sc, result.seed, limit_s);
  // The world's persons: the scenario's, then the recorded ones this run meets.
  for (const PersonAutomaton& p : world.persons()) {
    result.person_names.push_back(p.params().name);
    result.person_radii.push_back(p.params().radius_m);
  }
  result.crowd_start_s = world.crowd_start_s();
  TaskList tasks(sc.tasks, sc.places);
  std::unique_ptr<PlanningLayer> own_planning;
  PlanningLayer* planning = opt.planning;
  if (planning == nullptr) {
    own_planning = std::make_unique<PlanningLayer>(sc);
    planning = own_planning.get();
  }
  std::unique_ptr<KnowledgeBase> kb;
  if (sc.knowledge_base.enabled) kb = std::make_unique<KnowledgeBase>(sc.knowledge_base);
  MissionExperience experience(opt.experience, !opt.experience_read_only, sc);
  std::size_t situations_loaded = 0;
  if (kb && experience.enabled()) situations_loaded = experience.load_situations(*kb);

  PersonTrails trails;
  trails.set_max_hypotheses(opt.executive.evade_trail_hypotheses);
  trails.set_way_bound(opt.executive.forecast_way_bound_m);
  trails.set_way_bound_min_cos(opt.executive.forecast_way_bound_min_cos);
  {
    const GridOrigin& o = sc.grid.origin();
    const double res = sc.grid.resolution();
    trails.enable_way_map(Vec2(o.x, o.y), Vec2(sc.grid.width() * res, sc.grid.height() * res));
  }
  std::vector<FaultSpec> fault_specs = sc.faults;
  fault_specs.insert(fault_specs.end(), opt.faults.begin(), opt.faults.end());
  FaultSchedule faults(std::move(fault_specs), world.dt_s(), result.seed);
  MissionContext ctx{.scenario = &sc,
                     .config = &opt.executive,
                     .world = &world,
                     .tasks = &tasks,
                     .kb = kb.get(),
                     .planning = planning,
                     .trace = &trace,
                     .trails = &trails,
                     .experience = experience.enabled() ? &experience : nullptr,
                     .faults = faults.empty() ? nullptr : &faults,
                     .seed = result.seed,
                     .record_mpc = true,
                     .record_horizons = opt.record_samples};
  const ComponentRegistry registry = make_executive_registry(ctx);
  const bool has_block = sc.adaptation.IsDefined() && !sc.adaptation.IsNull();
  const ModeSwitchDiagram diagram =
      has_block ? ModeSwitchDiagram::parse(sc.adaptation, sc.source, registry)
                : parse_mode_switch_diagram_text(std::string(default_adaptation_yaml()),
                                                 "scenarios/kitchen.yaml (built in)", registry);
  result.modes = diagram.leaf_modes();
  System system = build_system(diagram.system_spec(), registry);
  ModeController controller(diagram, system, 0.0);

  // The actuators: components with a `command` output of MPC results.
  std::vector<std::string> actuators;
  for (const std::string& name : system.step_order()) {
    const PortSpecs& ports = system.component(name)->ports();
    const int i = ports.output_index("command");
    if (i >= 0 && ports.outputs[static_cast<std::size_t>(i)].type == PortType::kMpcResult) {
      actuators.push_back(name);
    }
  }
  // The trackers: components with a `tracks` output. What they track feeds
  // the map of dynamics (control/flow_map.h), read off the channel as the
  // actuators' commands are.
  std::vector<std::string> trackers;
  for (const std::string& name : system.step_order()) {
    const PortSpecs& ports = system.component(name)->ports();
    const int i = ports.output_index("tracks");
    if (i >= 0 && ports.outputs[static_cast<std::size_t>(i)].type == PortType::kPersonTracks) {
      trackers.push_back(name);
    }
  }
  double tracks_s = -1.0;  // when the tracks last observed

  std::unique_ptr<TrajectoryCsvWriter> csv;
  if (opt.trajectory_csv != nullptr) {
    csv = std::make_unique<TrajectoryCsvWriter>(*opt.trajectory_csv, world);
    csv->write_row(world);
  }

  // Log lines name the mission: a campaign runs several at once.
  const std::string label = fmt::format("{} seed {}", sc.name, result.seed);
  spdlog::info("{}: {} tasks, at most {} s simulated", label, sc.tasks.size(), limit_s);
  int logged_leg = tasks.leg();
  const PlaceSpec* logged_goal = tasks.goal();
  double leg_start_s = 0.0;
  const auto max_steps = static_cast<std::int64_t>(std::ceil(limit_s / world.dt_s() - 1e-9));
  const double dt = world.dt_s();
  const double rr = sc.robot.radius_m;
  const double resolution = sc.grid.resolution();
  bool static_contact = false;
  MissionSummary& s = result.summary;
  SocialMetrics metrics(world.persons().size());
  // Failure to progress is judged on the static path length to the goal,
  // one field per place the mission drives to (places recur across legs).
  StallMeter stall;
  int goal_serial = 0;  // changes with every new goal
  std::map<const PlaceSpec*, PathLengthField> path_to;
  const std::vector<double>& radii = result.person_radii;
  // Presence at t_k and over the tick; the samples show an absent person
  // nowhere (NaN), never where it left or will appear.
  std::vector<std::uint8_t> present_before = presence(world), present_tick;
  const auto shown = [](std::vector<Vec2> positions, const std::vector<std::uint8_t>& present) {
    for (std::size_t i = 0; i < positions.size(); ++i) {
      if (present[i] == 0) positions[i] = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
    }
    return positions;
  };

  std::vector<Vec2> before = world.person_positions();
  // slow_tick (faults.h): the control loop runs at next_control_s; between
  // control ticks no fresh command comes, and the base brakes.
  double next_control_s = 0.0;
  for (std::int64_t k = 0; k < max_steps && !tasks.done(); ++k) {
    const double t = world.time_s();
    faults.advance(t, trace);
    const bool control_tick = t >= next_control_s - 1e-9;
    if (control_tick) next_control_s = t + faults.tick_factor(t) * dt;
    if (control_tick) system.step(t);
    if (tasks.leg() != logged_leg || tasks.goal() != logged_goal) {
      if (logged_goal != nullptr) {
        spdlog::info("{}: t {:.1f} s: leg {} ends at {} after {:.1f} s", label, t, logged_leg + 1,
                     logged_goal->name, t - leg_start_s);
      }
      if (const PlaceSpec* goal = tasks.goal()) {
        const bool to_pick = tasks.phase() == TaskList::Phase::kToPickup;
        spdlog::info("{}: t {:.1f} s: leg {} starts: to {} to {} the {}", label, t, tasks.leg() + 1,
                     goal->name, to_pick ? "pick" : "place",
                     tasks.records()[static_cast<std::size_t>(tasks.current())].object);
      }
      logged_leg = tasks.leg();
      logged_goal = tasks.goal();
      leg_start_s = t;
      ++goal_serial;
    }
    for (const std::string& name : trackers) {
      if (!control_tick) break;
      const Message* m = system.fresh_output(name, "tracks");
      if (m == nullptr) continue;
      const double seen_dt = tracks_s < 0.0 ? sc.control.dt_s : t - tracks_s;
      tracks_s = t;
      experience.add_person_observation_time(seen_dt);
      for (const PersonTrack& p : std::get<PersonTracks>(*m)) {
        experience.observe_person(p.position, p.velocity, seen_dt);
      }
    }
    // Only a command sent in this tick is applied: an actuator that returned
    // without one (no pose yet, no solver) leaves the base braking.
    RobotInput u = RobotInput::Zero();
    for (const std::string& a : actuators) {
      if (!control_tick) break;
      if (const Message* m = system.fresh_output(a, "command")) {
        const auto& cmd = std::get<MpcResultMessage>(*m);
        u = RobotInput(cmd.speed_m_s, cmd.turn_rate_rad_s);
      }
    }
    // The last guard: a command that is not finite is never applied.
    if (!u.allFinite()) {
      trace.event(t, "nonfinite_command", "replaced by braking");
      u = RobotInput::Zero();
    }
    if (auto sw = control_tick ? controller.update(t) : std::nullopt) {
      spdlog::info("{}: t {:.1f} s: mode {} -> {} ({})", label, t, sw->from, sw->to, sw->predicate);
      if (opt.on_switch) opt.on_switch(*sw, system);
    }
    if (opt.record_samples) {
      result.samples.push_back({.time_s = t,
                                .robot = world.robot_pose(),
                                .persons = shown(before, present_before),
                                .mode = controller.current_mode(),
                                .location = world.robot_location(),
                                .command = u});
    }

    const Pose2 pose0 = world.robot_pose();
    const PlaceSpec* goal = tasks.goal();
    const bool en_route =
        goal != nullptr &&
        (pose0.position() - goal->approach.position()).norm() >= opt.executive.goal_tolerance_m;
    world.step(u);
    const Pose2 pose1 = world.robot_pose();
    const Vec2 r0 = pose0.position();
    const Vec2 r1 = pose1.position();
    const std::vector<Vec2> after = world.person_positions();
    const std::vector<std::uint8_t> present_after = presence(world);
    present_tick.resize(present_after.size());
    for (std::size_t i = 0; i < present_after.size(); ++i) {
      present_tick[i] = present_before[i] & present_after[i];
    }
    if (csv) csv->write_row(world);

    const std::vector<ContactStart> started = metrics.add({.dt_s = dt,
                                                           .robot_before = pose0,
                                                           .robot_after = pose1,
                                                           .robot_radius_m = rr,
                                                           .persons_before = before,
                                                           .persons_after = after,
                                                           .person_radii = radii,
                                                           .present = present_tick,
                                                           .en_route = en_route});
    for (const ContactStart& c : started) {
      trace.event(world.time_s(), "collision_person",
                  result.person_names[c.person] +
                      (c.robot_on_person ? " (robot_on_person" : " (person_on_robot") +
                      (c.robot_moving ? ", robot moving)" : ", robot stopped)"));
    }
    const bool contact = swept_static_clearance(sc.distance_field, r0, r1, rr, resolution) < 0.0;
    if (contact && !static_contact) {
      ++s.collisions_static;
      trace.event(world.time_s(), "collision_static", "");
    }
    static_contact = contact;
    if (en_route) {
      auto it = path_to.find(goal);
      if (it == path_to.end()) {
        it =
            path_to.emplace(goal, path_lengths_to(sc.distance_field, goal->approach.position(), rr))
                .first;
      }
      stall.add(world.time_s(), true, goal_serial, it->second.length_from(r1));
    } else {
      stall.add(world.time_s(), false, -1, 0.0);
    }
    before = after;
    present_before = present_after;
  }
  if (opt.record_samples) {
    result.samples.push_back({.time_s = world.time_s(),
                              .robot = world.robot_pose(),
                              .persons = shown(before, present_before),
                              .mode = controller.current_mode(),
                              .location = world.robot_location()});
  }

  result.faults = faults.faults();
  for (const AppliedFault& f : result.faults) {
    if (f.start_s >= 0) s.faults.push_back(f.spec.text());
  }
  trace.mode_switches = controller.log();
  trace.deliveries = tasks.records();
  s.deliveries_done = tasks.delivered();
  s.deliveries_total = tasks.total();
  s.deliveries_unreachable = tasks.unreachable();
  s.sim_time_s = world.time_s();
  s.mode_switches = static_cast<int>(trace.mode_switches.size());
  s.replans = trace.replans;
  std::vector<double> times;
  times.reserve(trace.mpc.size());
  for (const MpcSolveRecord& m : trace.mpc) times.push_back(m.solve_time_us);
  s.mpc_solves = static_cast<std::int64_t>(times.size());
  s.mpc_median_us = percentile(times, 0.5);
  s.mpc_p99_us = percentile(times, 0.99);
  {
    std::vector<double> by_source[3];  // optimised, kb hit, fallback
    for (const MpcSolveRecord& m : trace.mpc) {
      by_source[m.used_fallback ? 2 : (m.kb == "hit" ? 1 : 0)].push_back(m.solve_time_us);
    }
    MissionSummary::MpcTimes* out[3] = {&s.mpc_optimised, &s.mpc_kb_hit, &s.mpc_fallback};
    for (int k = 0; k < 3; ++k) {
      out[k]->solves = static_cast<std::int64_t>(by_source[k].size());
      for (double t : by_source[k]) out[k]->total_us += t;
      s.mpc_total_us += out[k]->total_us;
      out[k]->median_us = percentile(by_source[k], 0.5);
      out[k]->p99_us = percentile(by_source[k], 0.99);
    }
  }
  s.infeasible_solves = trace.infeasible_solves;
  s.kb_hits = trace.kb_hits;
  s.kb_lookups = trace.kb_lookups;
  for (const PlanRecord& p : trace.plans) s.planning_episodes += p.episodes;
  // What the mission learned is kept only when it ran to its end.
  experience.save(kb.get());
  result.flow_map = experience.flow_map();
  s.experience_tables_loaded = experience.tables_loaded();
  s.experience_situations_loaded = static_cast<std::int64_t>(situations_loaded);
  s.experience_observed_s = experience.observed_s();
  s.distance_m = metrics.path_length_m();
  s.collisions_person = metrics.contacts();
  s.collisions_person_moving = metrics.contacts_robot_moving();
  s.contacts_robot_on_person = metrics.contacts_robot_on_person();
  s.contacts_person_on_robot = metrics.contacts_person_on_robot();
  s.min_person_clearance_m = metrics.min_clearance_m();
  if (!std::isfinite(s.min_person_clearance_m)) s.min_person_clearance_m = 0.0;
  s.intimate_intrusion_s = metrics.intimate_intrusion_s();
  s.personal_intrusion_s = metrics.personal_intrusion_s();
  s.freezing_s = metrics.freezing_s();
  s.freezing_fraction = metrics.freezing_fraction();
  s.stalled_s = stall.stalled_s();
  s.stalled_fraction = s.sim_time_s > 0.0 ? s.stalled_s / s.sim_time_s : 0.0;
  s.braking_ticks = trace.braking_ticks;
  s.braking_ics_entered = trace.braking_ics_entered;
  s.robot_accel_limit_m_s2 = sc.robot.accel_limit_m_s2;
  s.robot_turn_accel_limit_rad_s2 = sc.robot.turn_accel_limit_rad_s2;
  const bool all_done = s.deliveries_done == s.deliveries_total;
  s.time_to_complete_s = all_done ? s.sim_time_s : std::numeric_limits<double>::quiet_NaN();
  s.timeout = !sc.tasks.empty() && !tasks.done();
  s.final_mode = controller.current_mode();
  s.success = all_done && s.collisions_static == 0 && s.collisions_person == 0;
  s.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  s.cpu_time_s = (thread_cpu_us() - cpu0_us) * 1e-6;
  spdlog::info("{}: ended at t {:.1f} s in mode {}: {} of {} delivered, {} replans, {} contacts",
               label, s.sim_time_s, s.final_mode, s.deliveries_done, s.deliveries_total, s.replans,
               s.collisions_person + s.collisions_static);
  return result;
}

}  // namespace strata
