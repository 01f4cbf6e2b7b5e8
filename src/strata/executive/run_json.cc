#include "strata/executive/run_json.h"

#include <cmath>
#include <string>
#include <utility>

namespace strata {

namespace {

nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

nlohmann::json pose_json(const Pose2& p) {
  return nlohmann::json::array({p.x, p.y, p.phi});
}

}  // namespace

nlohmann::json summary_json(const MissionSummary& s) {
  nlohmann::json j;
  j["deliveries_done"] = s.deliveries_done;
  j["deliveries_total"] = s.deliveries_total;
  j["deliveries_unreachable"] = s.deliveries_unreachable;
  j["sim_time_s"] = s.sim_time_s;
  j["wall_time_s"] = s.wall_time_s;
  j["cpu_time_s"] = s.cpu_time_s;
  j["realtime_factor"] =
      s.wall_time_s > 0 ? number(s.sim_time_s / s.wall_time_s) : nlohmann::json();
  j["distance_m"] = s.distance_m;
  j["mode_switches"] = s.mode_switches;
  j["replans"] = s.replans;
  j["collisions_static"] = s.collisions_static;
  j["collisions_person"] = s.collisions_person;
  j["collisions_person_robot_moving"] = s.collisions_person_moving;
  j["min_person_clearance_m"] = number(s.min_person_clearance_m);
  j["contacts_robot_on_person"] = s.contacts_robot_on_person;
  j["contacts_person_on_robot"] = s.contacts_person_on_robot;
  j["timeout"] = s.timeout;
  j["time_to_complete_s"] = number(s.time_to_complete_s);
  j["path_length_m"] = s.distance_m;
  j["intimate_intrusion_s"] = s.intimate_intrusion_s;
  j["personal_intrusion_s"] = s.personal_intrusion_s;
  j["freezing_s"] = s.freezing_s;
  j["freezing_fraction"] = s.freezing_fraction;
  j["stalled_s"] = s.stalled_s;
  j["stalled_fraction"] = s.stalled_fraction;
  j["robot_accel_limit"] = number(s.robot_accel_limit_m_s2);  // null: the paper's instant stop
  j["robot_turn_accel_limit"] = number(s.robot_turn_accel_limit_rad_s2);
  j["min_clearance_m"] = number(s.min_person_clearance_m);
  j["mpc_median_us"] = s.mpc_median_us;
  j["mpc_p99_us"] = s.mpc_p99_us;
  j["mpc_solves"] = s.mpc_solves;
  j["infeasible_solves"] = s.infeasible_solves;
  j["braking_ticks"] = s.braking_ticks;
  j["braking_ics_entered"] = s.braking_ics_entered;
  j["kb_hits"] = s.kb_hits;
  j["kb_lookups"] = s.kb_lookups;
  j["planning_episodes"] = s.planning_episodes;
  j["experience_tables_loaded"] = s.experience_tables_loaded;
  j["experience_situations_loaded"] = s.experience_situations_loaded;
  j["experience_observed_s"] = s.experience_observed_s;
  // Flat keys: every clock figure ends in _us (what differs between two runs).
  const std::pair<const char*, const MissionSummary::MpcTimes*> sources[] = {
      {"mpc_optimised", &s.mpc_optimised},
      {"mpc_kb_hit", &s.mpc_kb_hit},
      {"mpc_fallback", &s.mpc_fallback}};
  for (const auto& [name, t] : sources) {
    const std::string n(name);
    j[n + "_solves"] = t->solves;
    j[n + "_median_us"] = t->median_us;
    j[n + "_p99_us"] = t->p99_us;
    j[n + "_total_us"] = t->total_us;
  }
  j["mpc_total_us"] = s.mpc_total_us;
  j["success"] = s.success;
  j["final_mode"] = s.final_mode;
  j["faults"] = s.faults;
  return j;
}

nlohmann::json run_json(const MissionResult& r) {
  nlohmann::json j;
  j["scenario"] = r.scenario;
  j["seed"] = r.seed;
  j["summary"] = summary_json(r.summary);
  j["modes"] = r.modes;
  j["persons"] = r.person_names;
  if (std::isfinite(r.crowd_start_s)) j["crowd_start_s"] = r.crowd_start_s;

  nlohmann::json switches = nlohmann::json::array();
  for (const ModeSwitchRecord& m : r.trace.mode_switches) {
    nlohmann::json values = nlohmann::json::object();
    for (const auto& [k, v] : m.values) values[k] = number(v);
    switches.push_back({{"time_s", m.time_s},
                        {"from", m.from},
                        {"to", m.to},
                        {"predicate", m.predicate},
                        {"declared_in", m.declared_in},
                        {"priority", m.priority},
                        {"values", values}});
  }
  j["mode_switches"] = switches;

  nlohmann::json plans = nlohmann::json::array();
  for (const PlanRecord& p : r.trace.plans) {
    nlohmann::json ref = nlohmann::json::array();
    for (const Pose2& y : p.reference) ref.push_back(pose_json(y));
    plans.push_back({{"time_s", p.time_s},
                     {"leg", p.leg},
                     {"trigger", p.trigger},
                     {"goal", p.goal},
                     {"learner", p.learner},
                     {"status", p.status},
                     {"message", p.message},
                     {"actions", p.actions},
                     {"episodes", p.episodes},
                     {"blocked_states", p.blocked_states},
                     {"wall_time_s", p.wall_time_s},
                     {"episode_returns", p.episode_returns},
                     {"plan_states", p.plan_states},
                     {"step_times_s", p.step_times_s},
                     {"reference", ref}});
  }
  j["plans"] = plans;

  nlohmann::json mpc = nlohmann::json::array();
  for (const MpcSolveRecord& m : r.trace.mpc) {
    mpc.push_back({{"time_s", m.time_s},
                   {"component", m.component},
                   {"solver", m.solver},
                   {"status", m.status},
                   {"cause", m.cause},
                   {"cause_person", m.cause_person},
                   {"solve_time_us", m.solve_time_us},
                   {"iterations", m.iterations},
                   {"cost", number(m.cost)},
                   {"kb", m.kb},
                   {"used_fallback", m.used_fallback}});
  }
  j["mpc_solves"] = mpc;
  j["knowledge_base"] = {
      {"lookups", r.trace.kb_lookups}, {"hits", r.trace.kb_hits}, {"warm_starts", r.trace.kb_warm}};

  nlohmann::json events = nlohmann::json::array();
  for (const TraceEvent& e : r.trace.events) {
    events.push_back({{"time_s", e.time_s}, {"kind", e.kind}, {"detail", e.detail}});
  }
  j["events"] = events;

  nlohmann::json deliveries = nlohmann::json::array();
  for (const DeliveryRecord& d : r.trace.deliveries) {
    deliveries.push_back(
        {{"object", d.object},
         {"from", d.from},
         {"to", d.to},
         {"picked_s", d.picked_s >= 0 ? nlohmann::json(d.picked_s) : nlohmann::json()},
         {"placed_s", d.placed_s >= 0 ? nlohmann::json(d.placed_s) : nlohmann::json()}});
  }
  j["deliveries"] = deliveries;

  // Every fault of the mission (faults.h): start_s/end_s null when the
  // mission ended before it began or while it lasted.
  nlohmann::json faults = nlohmann::json::array();
  for (const AppliedFault& f : r.faults) {
    nlohmann::json e = {{"fault", f.spec.text()},
                        {"kind", to_string(f.spec.kind)},
                        {"at_s", f.spec.at_s},
                        {"applied", f.start_s >= 0},
                        {"start_s", f.start_s >= 0 ? nlohmann::json(f.start_s) : nlohmann::json()},
                        {"end_s", f.end_s >= 0 ? nlohmann::json(f.end_s) : nlohmann::json()}};
    if (f.spec.duration_s > 0) e["duration_s"] = f.spec.duration_s;
    if (f.spec.kind == FaultKind::kPersonJump) {
      e["offset_m"] = f.spec.offset_m;
      e["person"] = f.person >= 0 && static_cast<std::size_t>(f.person) < r.person_names.size()
                        ? nlohmann::json(r.person_names[static_cast<std::size_t>(f.person)])
                        : nlohmann::json();
    }
    if (f.spec.kind == FaultKind::kSlowTick) e["factor"] = f.spec.factor;
    faults.push_back(std::move(e));
  }
  j["faults"] = faults;
  return j;
}

}  // namespace strata
