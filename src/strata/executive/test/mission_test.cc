// The executive's closed loop (issue 5): the scripted passage, re-wiring on
// mode switches, determinism, and the kitchen mission's summary.

#include "strata/executive/mission.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "strata/adaptation/mode_switch_diagram.h"
#include "strata/core/error.h"
#include "strata/executive/components.h"
#include "strata/executive/run_json.h"
#include "strata/executive/settings.h"
#include "strata/executive/test/wall_clock.h"

namespace strata {
namespace {

const std::string kPassage = std::string(STRATA_SOURCE_DIR) + "/tests/data/passage/passage.yaml";

MissionOptions passage_options() {
  MissionOptions o;
  o.executive.max_mission_s = 120.0;
  return o;
}

// Index of the first event of `kind` at or after `from`, or -1.
int find_event(const RunTrace& t, const std::string& kind, int from = 0) {
  for (int i = from; i < static_cast<int>(t.events.size()); ++i) {
    if (t.events[static_cast<std::size_t>(i)].kind == kind) return i;
  }
  return -1;
}

TEST(PassageIssue5, InfeasibleReplanNoPlanWaitResumeDelivered) {
  const Scenario sc = load_scenario_file(kPassage);
  const MissionResult r = run_mission(sc, passage_options());
  const RunTrace& t = r.trace;
  const int infeasible = find_event(t, "mpc_infeasible");
  ASSERT_GE(infeasible, 0) << "the person in the passage never made control infeasible";
  const int replan = find_event(t, "replan", infeasible);
  ASSERT_GE(replan, 0);
  EXPECT_EQ(t.events[static_cast<std::size_t>(replan)].detail, "mpc_infeasible");
  const int no_plan = find_event(t, "no_plan", replan);
  ASSERT_GE(no_plan, 0);
  const double no_plan_s = t.events[static_cast<std::size_t>(no_plan)].time_s;
  // The adaptation layer answers "no plan" by switching to wait ...
  auto wait = std::find_if(t.mode_switches.begin(), t.mode_switches.end(),
                           [&](const auto& m) { return m.to == "wait" && m.time_s >= no_plan_s; });
  ASSERT_NE(wait, t.mode_switches.end());
  EXPECT_EQ(wait->predicate, "!plan_feasible");
  EXPECT_EQ(wait->values.at("plan_feasible"), 0.0);
  // ... and leaves it when the way is clear: resume with a plan ...
  auto back =
      std::find_if(wait + 1, t.mode_switches.end(), [](const auto& m) { return m.from == "wait"; });
  ASSERT_NE(back, t.mode_switches.end());
  EXPECT_EQ(back->to, "drive");
  EXPECT_EQ(back->values.at("way_clear"), 1.0);
  const int resume = find_event(t, "resume", no_plan);
  ASSERT_GE(resume, 0);
  EXPECT_EQ(t.events[static_cast<std::size_t>(resume)].detail, "plan");
  // ... and the delivery is done after that.
  const int done = find_event(t, "delivery_done", resume);
  ASSERT_GE(done, 0);
  EXPECT_EQ(r.summary.deliveries_done, 1);
  EXPECT_EQ(r.summary.collisions_person, 0);
  EXPECT_EQ(r.summary.collisions_static, 0);
  EXPECT_EQ(r.summary.final_mode, "done");
}

TEST(Mission, ModeSwitchRewiresActiveComponentsAndChannels) {
  const Scenario sc = load_scenario_file(kPassage);
  // The same diagram the mission parses, for the expected sets.
  ExecutiveConfig cfg;
  MissionContext ctx{.scenario = &sc, .config = &cfg};
  const ComponentRegistry registry = make_executive_registry(ctx);
  const ModeSwitchDiagram diagram = ModeSwitchDiagram::parse(sc.adaptation, sc.source, registry);

  MissionOptions o = passage_options();
  std::vector<std::string> visited;
  o.on_switch = [&](const ModeSwitchRecord& sw, const System& system) {
    visited.push_back(sw.to);
    std::vector<std::string> expected;
    for (const auto& [name, algorithm] : diagram.configuration(sw.to).components) {
      expected.push_back(name);
    }
    std::vector<std::string> active = system.active_components();
    std::sort(active.begin(), active.end());
    EXPECT_EQ(active, expected) << "after the switch to " << sw.to;
    EXPECT_EQ(system.active_channels(), diagram.channels(sw.to)) << "after the switch to " << sw.to;
    const bool driving = sw.to == "drive";
    EXPECT_EQ(system.is_active("planner"), driving);
    EXPECT_EQ(system.is_active("mpc"), driving);
    EXPECT_EQ(system.is_active("holder"), sw.to == "wait" || sw.to == "handle");
    const auto& channels = system.active_channels();
    EXPECT_EQ(std::count(channels.begin(), channels.end(), "reference"), driving ? 1 : 0);
  };
  const MissionResult r = run_mission(sc, o);
  for (const char* mode : {"wait", "drive", "handle", "done"}) {
    EXPECT_NE(std::find(visited.begin(), visited.end(), mode), visited.end()) << mode;
  }
  EXPECT_EQ(static_cast<int>(visited.size()), r.summary.mode_switches);
}

using test::strip_wall_times;

TEST(Mission, SameSeedSameRunJson) {
  const Scenario sc = load_scenario_file(kPassage);
  nlohmann::json a = run_json(run_mission(sc, passage_options()));
  nlohmann::json b = run_json(run_mission(sc, passage_options()));
  strip_wall_times(a);
  strip_wall_times(b);
  EXPECT_EQ(a.dump(), b.dump());
  MissionOptions other = passage_options();
  other.seed = 8;
  nlohmann::json c = run_json(run_mission(sc, other));
  strip_wall_times(c);
  EXPECT_NE(a.dump(), c.dump());
}

// The map of dynamics learns from the tracker's tracks during the mission,
// with or without a store: the passage's person walks, so its cells hold
// walking observations and the map has observed the whole mission.
TEST(Mission, TheMapOfDynamicsLearnsFromTheTracks) {
  const MissionResult r = run_mission(load_scenario_file(kPassage), passage_options());
  ASSERT_FALSE(r.flow_map.empty());
  EXPECT_NEAR(r.flow_map.observed_s(), r.summary.sim_time_s, 0.2);
  double walking = 0.0;
  const FlowMap& m = r.flow_map;
  for (int row = m.first_row(); row < m.first_row() + m.rows(); ++row) {
    for (int col = m.first_col(); col < m.first_col() + m.cols(); ++col) {
      walking += m.count(m.cell_centre(col, row));
    }
  }
  EXPECT_GT(walking, 10.0);
}

// The safety filter's counters reach the summary and run.json: with PMB2's
// limits the robot cannot stop at once, and in the kitchen the persons'
// forecasts make the filter brake. The summary says which base ran, and how
// long the robot failed to progress.
TEST(Mission, TheSafetyFilterBrakesAndTheSummarySaysSo) {
  Scenario sc = load_scenario_file(std::string(STRATA_SOURCE_DIR) + "/scenarios/kitchen.yaml");
  sc.robot.accel_limit_m_s2 = kPmb2AccelLimitMS2;
  sc.robot.turn_accel_limit_rad_s2 = kPmb2TurnAccelLimitRadS2;
  MissionOptions o;
  o.record_samples = false;
  const MissionResult r = run_mission(sc, o);
  const MissionSummary& s = r.summary;
  EXPECT_GT(s.braking_ticks, 0);
  EXPECT_EQ(s.braking_ticks, r.trace.braking_ticks);
  EXPECT_EQ(s.braking_ics_entered, r.trace.braking_ics_entered);
  const nlohmann::json j = run_json(r);
  EXPECT_EQ(j.at("summary").at("braking_ticks").get<std::int64_t>(), s.braking_ticks);
  EXPECT_EQ(j.at("summary").at("robot_accel_limit").get<double>(), kPmb2AccelLimitMS2);
  EXPECT_EQ(j.at("summary").at("robot_turn_accel_limit").get<double>(), kPmb2TurnAccelLimitRadS2);
  // The robot waits for persons on its way: time without progress.
  EXPECT_GT(s.stalled_s, 0.0);
  EXPECT_LE(s.stalled_s, s.sim_time_s);
  EXPECT_NEAR(j.at("summary").at("stalled_fraction").get<double>(), s.stalled_s / s.sim_time_s,
              1e-12);
  // The paper's robot stops at once: its limits are null.
  const MissionResult paper = run_mission(load_scenario_file(kPassage), passage_options());
  EXPECT_TRUE(run_json(paper).at("summary").at("robot_accel_limit").is_null());
}

// The built-in kitchen's mission (`strata run`), held to issue 5's figures:
// every delivery, no contact of either kind, clearance to persons of at
// least 0.2 m. Persons do not yield; in the randomised campaign some still
// walk into the standing robot, but not in this one.
TEST(Mission, KitchenSummaryRobotNeverMovesIntoAnyone) {
  Scenario sc = builtin_kitchen();
  // Issue 5's figures are the grid Σ's. On the lattice (the scenario's
  // default since issue 12) this mission's last leg ends in a yield loop at
  // the persons' corridor north of the table: every replan's greedy path
  // goes through it, and anna walks into the waiting robot (issue 12's
  // report); the lattice's figures are the campaign's.
  sc.planning.abstraction = "grid";
  MissionOptions o;
  o.record_samples = false;
  const MissionResult r = run_mission(sc, o);
  const MissionSummary& s = r.summary;
  EXPECT_EQ(s.deliveries_total, static_cast<int>(sc.tasks.size()));
  EXPECT_EQ(s.deliveries_done, s.deliveries_total);
  EXPECT_EQ(s.collisions_static, 0);
  EXPECT_EQ(s.collisions_person, 0);
  EXPECT_EQ(s.collisions_person_moving, 0);
  EXPECT_EQ(s.braking_ics_entered, 0);
  EXPECT_GE(s.min_person_clearance_m, 0.2);
  EXPECT_LT(s.sim_time_s, 300.0);
  int picks = 0;
  for (const TraceEvent& e : r.trace.events) picks += e.kind == "pick" ? 1 : 0;
  EXPECT_GE(picks, s.deliveries_done);
  for (const ModeSwitchRecord& m : r.trace.mode_switches) EXPECT_FALSE(m.predicate.empty());
  EXPECT_GE(static_cast<int>(r.trace.plans.size()), 2 * s.deliveries_done);
  EXPECT_GT(s.kb_lookups, 0);
  EXPECT_GT(s.kb_hits, 0);
  EXPECT_GT(s.mpc_solves, 0);
}

// The goal cells of a place reach farther than the executive's goal
// tolerance: a plan ends in the first goal cell it enters, and a replan from
// there has no action. The reference goes on to the place in a straight line,
// so the robot gets within the tolerance and delivers (it used to stand in
// the goal cell for good).
TEST(Mission, APlanEndingBeyondTheGoalToleranceApproachesThePlace) {
  const char* kWide = R"(name: wide_goal
seed: 2
map: {size: [6.0, 3.0], resolution: 0.05, border_walls: 0.1}
places:
  shelf: {x: 1.0, y: 1.5, phi: 1.5707963267948966}
  desk: {x: 5.0, y: 1.5, phi: 1.5707963267948966}
robot: {radius: 0.3, speed: [-0.2, 1.0], turn_rate: [-1.0, 1.0], slow_radius: 0.8,
        start: {x: 1.0, y: 1.5, phi: 1.5707963267948966}}
persons: []
tasks:
  - {object: box, from: shelf, to: desk}
planning: {cell_size_m: 0.35, heading_bins: 4, primitive_time_s: 2.0, speed_factor_m_s: 0.175,
           goal_radius_m: 0.7}
)";
  const Scenario sc = load_scenario_text(kWide, "wide_goal.yaml");
  MissionOptions o;
  o.executive.goal_tolerance_m = 0.15;
  o.executive.max_mission_s = 120.0;
  o.record_samples = false;
  const MissionResult r = run_mission(sc, o);
  EXPECT_EQ(r.summary.deliveries_done, 1);
  EXPECT_LT(r.summary.sim_time_s, 60.0);
  ASSERT_FALSE(r.trace.plans.empty());
  // The leg to the desk: its greedy plan stops short of the place, its
  // reference ends at the place.
  const PlanRecord* leg = nullptr;
  for (const PlanRecord& p : r.trace.plans) {
    if (p.goal == "desk" && p.trigger == "new_goal") leg = &p;
  }
  ASSERT_NE(leg, nullptr);
  ASSERT_FALSE(leg->reference.empty());
  EXPECT_NEAR(leg->reference.back().x, 5.0, 1e-9);
  EXPECT_NEAR(leg->reference.back().y, 1.5, 1e-9);
}

// One default per parameter: hold_position solves with control.solver, as
// mpc does, not with a solver of its own.
TEST(Mission, HoldPositionSolvesWithTheControlSolver) {
  Scenario sc = load_scenario_file(kPassage);
  ExecutiveConfig unused;
  apply_setting("control.solver=mppi", sc, unused);
  const MissionResult r = run_mission(sc, passage_options());
  int holder = 0;
  for (const MpcSolveRecord& m : r.trace.mpc) {
    if (m.component != "holder") continue;
    ++holder;
    EXPECT_EQ(m.solver, "mppi");
  }
  EXPECT_GT(holder, 0) << "hold_position never ran";
}

// The robot's defaults are the kitchen's: a scenario that leaves slow_radius
// out drives like the shipped one.
TEST(Defaults, TheRobotsSlowRadiusDefaultIsTheKitchens) {
  EXPECT_EQ(RobotParams{}.slow_radius_m, builtin_kitchen().robot.slow_radius_m);
}

TEST(Settings, SetAssignsThroughTheParamVisitor) {
  Scenario sc = load_scenario_file(kPassage);
  ExecutiveConfig cfg;
  apply_setting("control.horizon=12", sc, cfg);
  apply_setting("control.native.max_iterations=7", sc, cfg);
  apply_setting("planning.learner=q-learning", sc, cfg);
  apply_setting("executive.goal_tolerance_m=0.3", sc, cfg);
  apply_setting("robot.radius=0.25", sc, cfg);
  apply_setting("duration_s=30", sc, cfg);
  EXPECT_EQ(sc.control.horizon, 12);
  EXPECT_EQ(sc.control.native.max_iterations, 7);
  EXPECT_EQ(sc.planning.learner, "q-learning");
  EXPECT_DOUBLE_EQ(cfg.goal_tolerance_m, 0.3);
  EXPECT_DOUBLE_EQ(sc.robot.radius_m, 0.25);
  EXPECT_DOUBLE_EQ(sc.duration_s, 30.0);
  for (const char* bad : {"control.horizon=0", "control.horizon=1.5", "planning.learner=dqn",
                          "nothing.here=1", "control.horizon", "control.dt_s=nan"}) {
    try {
      apply_setting(bad, sc, cfg);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--set"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace strata
