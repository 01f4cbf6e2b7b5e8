#pragma once
/// @file
/// Parameters of the executive's nested feedback loop (SPEC §3) that belong
/// to no single layer: when a goal counts as reached, how long a pick or a
/// place takes, what triggers a replan, when the way counts as clear again,
/// and the learning budgets of a leg's plan and of a replan. Settable with
/// `strata run --set executive.<name>=<value>`.

#include "strata/core/params.h"

namespace strata {

struct ExecutiveConfig {
  double goal_tolerance_m = 0.4;  ///< a place is reached within this distance of its pose
  double handle_dwell_s = 1.0;    ///< standing time of a pick or a place
  /// Radius of the MPC's terminal goal region around y(t_{k+H}): the robot
  /// must stay this close to the plan, or control reports it infeasible.
  double terminal_radius_m = 0.35;
  double deviation_m = 0.6;        ///< |pos − y| beyond this triggers a replan
  double replan_interval_s = 1.0;  ///< at most one replan per this much simulated time
  double block_radius_m = 1.0;     ///< persons this close to the robot block cells on infeasibility
  double stall_s = 3.0;            ///< y ended but goal not reached for this long: replan
  /// way_clear / safe spot: no person predicted (constant velocity over
  /// lookahead_s) closer than this clearance beyond both radii.
  double way_clear_distance_m = 0.5;
  double lookahead_s = 3.0;  ///< how far the hold and way_clear predictions look ahead
  int leg_episodes = -1;     ///< learning episodes of a leg (−1: planning.episodes)
  /// Episodes of a replan (continued learning from the leg's Q; 20 rather
  /// than 40 halves a replan's wall time with the same campaign figures).
  int replan_episodes = 20;
  double person_forecast_s = 3.0;  ///< planning: persons extrapolated this long, then held
  /// Planning charges the persons' penalty of step k at the time the
  /// executive, following y with its speed-up and caps, will be at the plan's
  /// state k (SPEC §5); false: at k·planning.primitive_time_s, the planner's
  /// own clock (before issue 12), for comparison.
  bool plan_on_executive_time = true;
  double max_mission_s = 900.0;  ///< the mission gives up after this simulated time
  /// person_threat / evade_persons (evasion.h): walking persons forecast
  /// this long; a threat when one comes closer than evade_margin_m plus
  /// evade_growth_m_s per second of lead time to the robot's spot.
  double evade_horizon_s = 3.0;
  double evade_margin_m = 0.2;
  double evade_growth_m_s = 0.02;
  /// Planning: the persons' observed ways (person_trails.h) cost as if a
  /// person stood on them, so plans cross them where they must, not along.
  bool avoid_person_ways = true;
  bool pause_for_persons = true;   ///< drive holds y while a walking person crosses the way ahead
  bool evade_towards_goal = true;  ///< yield makes way towards the goal among safe manoeuvres
  /// With no manoeuvre safe against every hypothesis, yield takes one safe
  /// against the persons' own motion (evasion.h).
  bool evade_primary_fallback = true;
  int evade_trail_hypotheses = 3;  ///< forecasts along each person's observed ways (0: none)
  /// A walking person's straight forecast stops where it leaves a way the
  /// person walked before in that heading by more than this (person_trails.h;
  /// 0: off). (Persons turn back at the ends of their ways; the straight
  /// forecast walked them on into the room, and the robot, fleeing from it,
  /// stepped onto another way and was walked into there.)
  double forecast_way_bound_m = 0.3;
  /// ... only while the cosine between the person's heading and an earlier
  /// pass there is at least this (0.866: within 30°). A person who cuts
  /// across at 45° to a way it walked is not walking that way, and a
  /// forecast that stops it at the way's end sends it into the robot.
  double forecast_way_bound_min_cos = 0.866;
  /// The plan's reference y is timed for planning.speed_factor_m_s; the
  /// executive runs through it up to this many times faster where the
  /// speed and turn rate it needs stay within reference_limit_fraction of
  /// the robot's bounds (1: as planned).
  /// (6 and 1.0: the full speed where the plan runs straight — a robot
  /// crossing a person's way is quickly out of it again.)
  double reference_speedup = 6.0;
  double reference_limit_fraction = 1.0;
  /// The persons' observed ways (way_map.h): yield prefers escapes that end
  /// at least way_margin_m (beyond both radii) off every way, at a cost of
  /// way_weight per metre short of it; drive crosses a way only when the
  /// persons' forecasts over cross_horizon_s (at their own speed and up to
  /// cross_speedup times it) keep the robot's way ahead clear.
  double way_margin_m = 0.15;
  double way_weight = 30.0;
  double cross_horizon_s = 3.0;
  double cross_speedup = 1.5;
  /// Once the pause has held the robot this long on a leg (summed), the
  /// crossing check forecasts each person's present motion only (0: never).
  /// (Persons who pass often and turn back at once kept the full check from
  /// clearing for hundreds of seconds; missions timed out at a way.)
  double cross_patience_s = 35.0;
  /// The crossing check also forecasts a walking person to turn back where
  /// its straight forecast meets a wall.
  bool cross_turn_back_at_walls = true;

  void visit_params(ParamVisitor& v) {
    v.field("goal_tolerance_m", goal_tolerance_m, "a place is reached within this distance, m",
            {.min = 0.01, .max = 10.0});
    v.field("handle_dwell_s", handle_dwell_s, "standing time of a pick or a place, s",
            {.min = 0.0, .max = 600.0});
    v.field("terminal_radius_m", terminal_radius_m, "MPC terminal region radius around y(t_k+H), m",
            {.min = 0.01, .max = 100.0});
    v.field("deviation_m", deviation_m, "deviation from y that triggers a replan, m",
            {.min = 0.01, .max = 100.0});
    v.field("replan_interval_s", replan_interval_s, "smallest time between replans, s",
            {.min = 0.0, .max = 600.0});
    v.field("block_radius_m", block_radius_m,
            "persons this close block cells when control is infeasible, m",
            {.min = 0.0, .max = 100.0});
    v.field("stall_s", stall_s, "replan when y ended without reaching the goal for this long, s",
            {.min = 0.1, .max = 600.0});
    v.field("way_clear_distance_m", way_clear_distance_m,
            "way_clear: predicted clearance of every person beyond this, m",
            {.min = 0.0, .max = 100.0});
    v.field("lookahead_s", lookahead_s, "look-ahead of way_clear and of the safe spot, s",
            {.min = 0.0, .max = 60.0});
    v.field("leg_episodes", leg_episodes, "learning episodes per leg (-1: planning.episodes)",
            {.min = -1, .max = 10000000});
    v.field("replan_episodes", replan_episodes, "learning episodes per replan",
            {.min = 0, .max = 10000000});
    v.field("person_forecast_s", person_forecast_s,
            "planning extrapolates tracked persons this long, s", {.min = 0.0, .max = 600.0});
    v.field("max_mission_s", max_mission_s, "simulated time limit of a mission, s",
            {.min = 0.1, .max = 86400.0});
    v.field("evade_horizon_s", evade_horizon_s,
            "person_threat and evasion forecast walking persons this long, s",
            {.min = 0.1, .max = 60.0});
    v.field("evade_margin_m", evade_margin_m,
            "person_threat: forecast clearance to the robot's spot below this, m",
            {.min = 0.0, .max = 10.0});
    v.field("avoid_person_ways", avoid_person_ways,
            "planning penalises the persons' observed ways like standing persons");
    v.field("evade_towards_goal", evade_towards_goal,
            "yield makes way towards the goal among the safe manoeuvres");
    v.field("evade_primary_fallback", evade_primary_fallback,
            "with no manoeuvre safe against every forecast, yield takes one safe against the "
            "persons' own motion");
    v.field("plan_on_executive_time", plan_on_executive_time,
            "person penalties on the executive's time axis (false: k times T)");
    v.field("pause_for_persons", pause_for_persons,
            "drive holds y while a walking person's forecast crosses the way ahead");
    v.field("evade_trail_hypotheses", evade_trail_hypotheses,
            "forecasts along each person's observed ways (0: constant velocity only)",
            {.min = 0, .max = 20});
    v.field(
        "forecast_way_bound_m", forecast_way_bound_m,
        "a walking person's forecast stops this far off the end of its habitual way (0: off), m",
        {.min = 0.0, .max = 10.0});
    v.field("forecast_way_bound_min_cos", forecast_way_bound_min_cos,
            "the forecast bound applies from this cosine of the heading to an earlier pass",
            {.min = -1.0, .max = 1.0});
    v.field("reference_speedup", reference_speedup,
            "largest time compression of the plan's reference y", {.min = 1.0, .max = 20.0});
    v.field("reference_limit_fraction", reference_limit_fraction,
            "share of the robot's speed and turn rate a compressed y may need",
            {.min = 0.05, .max = 1.0});
    v.field("way_margin_m", way_margin_m,
            "yield ends escapes this far beyond both radii off the persons' ways, m",
            {.min = -1.0, .max = 10.0});
    v.field("way_weight", way_weight, "escape cost per metre short of way_margin_m (0: off)",
            {.min = 0.0, .max = 1e6});
    v.field("cross_horizon_s", cross_horizon_s,
            "drive crosses a person's way when its forecast over this long stays clear (0: off), s",
            {.min = 0.0, .max = 60.0});
    v.field("cross_speedup", cross_speedup,
            "the crossing check also forecasts persons this many times faster",
            {.min = 1.0, .max = 5.0});
    v.field("cross_patience_s", cross_patience_s,
            "after the pause held the robot this long on a leg, the crossing check forecasts "
            "constant velocity only (0: never), s",
            {.min = 0.0, .max = 86400.0});
    v.field("cross_turn_back_at_walls", cross_turn_back_at_walls,
            "the crossing check forecasts walking persons to turn back before walls");
    v.field("evade_growth_m_s", evade_growth_m_s,
            "growth of the evasion margin per second of lead time, m/s", {.min = 0.0, .max = 10.0});
  }
};

}  // namespace strata
