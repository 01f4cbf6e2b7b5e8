// Evasion of walking persons (evasion.h, person_trails.h) and, in the closed
// loop, a person walking straight at a robot standing at a pick: the
// adaptation layer switches to `yield` and the robot steps aside in time.

#include "strata/executive/evasion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

#include "strata/executive/components.h"
#include "strata/executive/mission.h"
#include "strata/executive/person_trails.h"
#include "strata/scenario/scenario.h"

namespace strata {
namespace {

EvasionSettings settings() {
  return {};
}

// Person 0 walks along y = 0 at 1 m/s (0.1 m every 0.1 s), from the first
// of `xs` to each of the others in turn; t is the clock.
void walk_along_x(PersonTrails& trails, double& t, std::initializer_list<double> xs,
                  const EvasionSettings& s) {
  for (auto it = xs.begin(); it + 1 != xs.end(); ++it) {
    const double x0 = *it, x1 = *(it + 1), dir = x1 > x0 ? 1.0 : -1.0;
    for (double x = x0; dir * (x1 - x) > 1e-9; x += dir * 0.1, t += 0.1) {
      trails.observe(0, Vec2(x, 0.0), 0.25, t, s);
    }
  }
}

TEST(StandingThreat, WalkingAtTheRobotIsAThreatStandingOrWalkingAwayIsNot) {
  const EvasionSettings s = settings();
  const Vec2 robot(0.0, 0.0);
  const MovingDisc at_robot{.position = {3.0, 0.0}, .velocity = {-1.0, 0.0}, .radius_m = 0.25};
  const MovingDisc away{.position = {1.0, 0.0}, .velocity = {1.0, 0.0}, .radius_m = 0.25};
  const MovingDisc standing{.position = {0.7, 0.0}, .velocity = {0.0, 0.0}, .radius_m = 0.25};
  const MovingDisc passing{.position = {3.0, 2.0}, .velocity = {-1.0, 0.0}, .radius_m = 0.25};
  const std::vector<ForecastPath> threat = {constant_velocity_forecast(0, at_robot, s)};
  const ThreatAssessment a = standing_threat(robot, 0.3, threat, s);
  EXPECT_TRUE(a.threat);
  EXPECT_EQ(a.person, 0);
  EXPECT_LT(a.margin_m, 0.0);
  for (const MovingDisc& p : {away, standing, passing}) {
    const std::vector<ForecastPath> f = {constant_velocity_forecast(0, p, s)};
    EXPECT_FALSE(standing_threat(robot, 0.3, f, s).threat)
        << p.position.transpose() << " v " << p.velocity.transpose();
  }
}

// Closed loop without the executive: the true person at constant velocity,
// the robot driven by the planner's first input every tick through the flow
// with the z2 slow-down. With `unavoidable_alternative`, the planner also
// gets an alternative hypothesis (not primary) of a second person standing
// 0.15 m beside the robot wherever it is, so that no manoeuvre is safe
// against every hypothesis; `unsafe` tells whether that happened.
struct OpenRoomRun {
  double min_clearance = 1e9;
  bool moved_at_contact = false;
  bool unsafe = false;
};
OpenRoomRun evade_in_open_room(const Vec2& person_start, const Vec2& person_velocity, double phi0,
                               bool unavoidable_alternative = false) {
  const RobotParams robot;
  const EvasionSettings s = settings();
  EvasionPlanner planner(robot, s, nullptr);
  RobotState x(0.0, 0.0, phi0);
  Vec2 q = person_start;
  OpenRoomRun run;
  for (int k = 0; k < 80; ++k) {
    const MovingDisc p{.position = q, .velocity = person_velocity, .radius_m = 0.25};
    std::vector<ForecastPath> f = {constant_velocity_forecast(0, p, s)};
    if (unavoidable_alternative) {
      ForecastPath beside{
          .person = 1, .radius_m = 0.25, .walking = false, .positions = {}, .primary = false};
      beside.positions.assign(static_cast<std::size_t>(s.steps()) + 1,
                              Vec2(x.head<2>() + Vec2(-0.7, 0.0)));
      f.push_back(std::move(beside));
    }
    const RobotInput u = planner.plan(x, f);
    EXPECT_LE(u[0], robot.speed_max_m_s);
    EXPECT_GE(u[0], robot.speed_min_m_s);
    run.unsafe = run.unsafe || planner.last_score() < s.margin_m;
    const bool near = (q - x.head<2>()).norm() < robot.slow_radius_m;
    const RobotState next = robot_flow(near ? RobotLocation::kZ2 : RobotLocation::kZ1, x, u, 0.1);
    const Vec2 q1 = q + person_velocity * 0.1;
    const double c = min_distance_linear_motion(x.head<2>(), next.head<2>(), q, q1) - 0.55;
    if (c < 0 && (next - x).head<2>().norm() > 0.005) run.moved_at_contact = true;
    run.min_clearance = std::min(run.min_clearance, c);
    x = next;
    q = q1;
  }
  return run;
}

TEST(EvasionPlanner, StepsOutOfTheWayOfAPersonWalkingStraightAtTheRobot) {
  // Facing across the person's way, facing along it towards the person, and
  // with the person coming from behind.
  for (double phi : {0.0, 1.5707963267948966, -1.5707963267948966}) {
    const OpenRoomRun run = evade_in_open_room({4.5, 0.0}, {-1.0, 0.0}, phi);
    EXPECT_GT(run.min_clearance, 0.0) << "phi " << phi;
    EXPECT_FALSE(run.moved_at_contact) << "phi " << phi;
  }
}

TEST(EvasionPlanner, WithNoEscapeSafeAgainstEveryHypothesisItKeepsClearOfThePrimaryOnes) {
  // The walking person (primary) comes straight at the robot; the
  // alternative beside it keeps every manoeuvre below the safe level, yet
  // the robot steps out of the walking person's way, never moving into it.
  // (The planner's primary fallback is on by default, as in the executive.)
  const OpenRoomRun run = evade_in_open_room({4.5, 0.0}, {-1.0, 0.0}, 0.0, true);
  EXPECT_TRUE(run.unsafe);
  EXPECT_GT(run.min_clearance, settings().margin_m);
  EXPECT_FALSE(run.moved_at_contact);
}

TEST(EvasionPlanner, StandsStillWhenNobodyComes) {
  EvasionPlanner planner(RobotParams{}, settings(), nullptr);
  const MovingDisc p{.position = {3.0, 3.0}, .velocity = {0.0, 1.0}, .radius_m = 0.25};
  const std::vector<ForecastPath> f = {constant_velocity_forecast(0, p, settings())};
  const RobotInput u = planner.plan(RobotState(0.0, 0.0, 0.0), f);
  EXPECT_EQ(u[0], 0.0);
  EXPECT_EQ(u[1], 0.0);
  EXPECT_FALSE(planner.last_braked());
}

TEST(PersonTrails, AStandingPersonIsForecastToWalkBackTheWayItCame) {
  const EvasionSettings s = settings();
  PersonTrails trails;
  // Walks from (0, 0) to (4, 0) at 1 m/s, turns and walks back, and again.
  double t = 0.0;
  walk_along_x(trails, t, {0.0, 4.0, 0.0, 4.0}, s);
  for (int k = 0; k < 15; ++k, t += 0.1) trails.observe(0, Vec2(4.0, 0.0), 0.25, t, s);  // stands
  EXPECT_GT(trails.samples(0), 50u);
  ASSERT_NE(trails.estimate(0), nullptr);
  EXPECT_LT(trails.estimate(0)->velocity.norm(), 1e-6);
  std::vector<ForecastPath> f;
  trails.forecasts(0, t, s, f);
  ASSERT_GE(f.size(), 2u);
  EXPECT_FALSE(f.front().walking);  // constant velocity: stands
  EXPECT_TRUE(f[1].walking);
  ASSERT_EQ(static_cast<int>(f[1].positions.size()), s.steps() + 1);
  // Back towards (0, 0) at the fastest speed seen (1 m/s) over the horizon.
  EXPECT_NEAR(f[1].positions.back().x(), 4.0 - s.horizon_s, 0.3);
  EXPECT_NEAR(f[1].positions.back().y(), 0.0, 0.1);
  // A robot standing in that way is threatened; the constant-velocity model
  // alone does not see it.
  EXPECT_TRUE(standing_threat({2.5, 0.2}, 0.3, f, s).threat);
  const std::vector<ForecastPath> cv = {f.front()};
  EXPECT_FALSE(standing_threat({2.5, 0.2}, 0.3, cv, s).threat);
}

TEST(PersonTrails, AWalkingPersonOnAHabitualWayIsForecastToStopWhereTheWayEnds) {
  const EvasionSettings s = settings();
  auto forecast_near_the_end = [&](double way_bound_m) {
    PersonTrails trails(PersonTrailsOptions{.way_bound_m = way_bound_m});
    trails.enable_way_map(Vec2(-1.0, -2.0), Vec2(8.0, 4.0));
    // Walks from (0, 0) to (4, 0) at 1 m/s and back, twice, then towards
    // (4, 0) again: at x = 3 the way ends 1 m ahead.
    double t = 0.0;
    walk_along_x(trails, t, {0.0, 4.0, 0.0, 4.0, 0.0, 3.0}, s);
    std::vector<ForecastPath> f;
    trails.forecasts(0, t, s, f);
    return f;
  };
  // Constant velocity alone walks on 2 m past the end into the room.
  const std::vector<ForecastPath> straight = forecast_near_the_end(0.0);
  ASSERT_EQ(straight.size(), 1u);
  EXPECT_NEAR(straight.front().positions.back().x(), 3.0 + s.horizon_s, 0.3);
  // Bounded by the way: the straight forecast stops within the bound of the
  // end, and a trail hypothesis turns back there as the person did before.
  const std::vector<ForecastPath> bounded = forecast_near_the_end(0.3);
  ASSERT_GE(bounded.size(), 2u);
  EXPECT_TRUE(bounded.front().walking);
  EXPECT_LT(bounded.front().positions.back().x(), 4.0 + 0.3 + 0.15);
  EXPECT_GT(bounded.front().positions.back().x(), 4.0);
  const bool turns_back =
      std::any_of(bounded.begin() + 1, bounded.end(),
                  [](const ForecastPath& p) { return p.positions.back().x() < 3.5; });
  EXPECT_TRUE(turns_back);
  // A robot 1.4 m beyond the end of the way is no longer threatened.
  EXPECT_TRUE(standing_threat({5.4, 0.0}, 0.3, straight, s).threat);
  EXPECT_FALSE(standing_threat({5.4, 0.0}, 0.3, bounded, s).threat);
}

TEST(PersonTrails, APersonCuttingAcrossItsWayIsNotBoundedByIt) {
  const EvasionSettings s = settings();
  // Walks from (-2, 0) to (4, 0) at 1 m/s, back to the origin, stands there,
  // then sets off 45 degrees off the way: a new way, bounded only when the
  // bound allows headings 60 degrees off an earlier pass.
  auto forecast_across = [&](double min_cos) {
    PersonTrails trails(PersonTrailsOptions{.way_bound_m = 0.3, .way_bound_min_cos = min_cos});
    trails.enable_way_map(Vec2(-3.0, -4.0), Vec2(8.0, 8.0));
    double t = 0.0;
    auto at = [&](const Vec2& p) {
      trails.observe(0, p, 0.25, t, s);
      t += 0.1;
    };
    for (double x = -2.0; x < 4.0 - 1e-9; x += 0.1) at(Vec2(x, 0.0));
    for (double x = 4.0; x > 1e-9; x -= 0.1) at(Vec2(x, 0.0));
    for (int k = 0; k < 50; ++k) at(Vec2::Zero());
    const Vec2 heading = Vec2(1.0, -1.0).normalized();
    for (double d = 0.1; d < 0.35; d += 0.1) at(heading * d);
    std::vector<ForecastPath> f;
    trails.forecasts(0, t - 0.1, s, f);
    return f;
  };
  const std::vector<ForecastPath> loose = forecast_across(0.5);
  const std::vector<ForecastPath> tight = forecast_across(0.866);
  ASSERT_FALSE(loose.empty());
  ASSERT_FALSE(tight.empty());
  // The 60-degree bound stops the forecast within 0.3 m of the old way; the
  // 30-degree one walks on across the room.
  EXPECT_LT(loose.front().positions.back().norm(), 0.8);
  EXPECT_GT(tight.front().positions.back().norm(), 1.2);
  // A robot standing on the new way 1.6 m on is threatened only by the
  // unbounded straight forecast.
  const Vec2 robot = Vec2(1.0, -1.0).normalized() * 1.6;
  EXPECT_FALSE(standing_threat(robot, 0.3, std::span(loose).first(1), s).threat);
  EXPECT_TRUE(standing_threat(robot, 0.3, std::span(tight).first(1), s).threat);
}

// A pick that takes 15 s at `shelf`, and a person who walks straight through
// the shelf's approach pose (and never yields).
const char* kHeadOn = R"(name: head_on
seed: 3
map: {size: [7.0, 4.0], resolution: 0.05, border_walls: 0.1}
places:
  shelf: {x: 3.5, y: 2.0, phi: 0.0}
  desk: {x: 3.5, y: 3.2, phi: 0.0}
robot: {radius: 0.3, speed: [-0.2, 1.0], turn_rate: [-1.0, 1.0], slow_radius: 1.2,
        start: {x: 3.5, y: 2.0, phi: 0.0}}
persons:
  - {name: walker, radius: 0.25, route: [[6.6, 2.0], [0.4, 2.0]], loop: false,
     speed: [1.0, 1.0], dwell: [2.0, 2.0], skip_probability: 0, turn_back_probability: 0,
     pace_change_mean_s: 0}
sensing: {measurement_noise: 0.02}
tasks:
  - {object: box, from: shelf, to: desk}
planning: {cell_size_m: 0.25, heading_bins: 8, primitive_time_s: 1.0, speed_factor_m_s: 0.25}
)";

TEST(CrossingForecasts, APersonWalkingAtAWallIsForecastToTurnBackBeforeIt) {
  const Scenario sc = builtin_kitchen();
  // Walks west at 1 m/s, 1.1 m short of the kitchen's west wall (x = 0.1).
  const PersonTracks tracks = {
      {.name = "anna", .position = {1.2, 3.7}, .velocity = {-1.0, 0.0}, .radius_m = 0.25}};
  const EvasionSettings s = settings();
  auto farthest_east_at_the_end = [&](bool turn_back) {
    ExecutiveConfig cfg;
    cfg.cross_turn_back_at_walls = turn_back;
    const MissionContext ctx{.scenario = &sc, .config = &cfg};
    std::vector<ForecastPath> f;
    crossing_forecasts(ctx, tracks, 0.0, s, f);
    double east = -1e9;
    for (const ForecastPath& p : f) {
      EXPECT_EQ(static_cast<int>(p.positions.size()), s.steps() + 1);
      east = std::max(east, p.positions.back().x());
    }
    return east;
  };
  // Straight on, at any pace, she walks on into the wall.
  EXPECT_LT(farthest_east_at_the_end(false), 0.0);
  // Turning back 0.1 m before the wall and standing 0.5 s, she is back
  // where she is now by the end of the 3 s horizon: a robot about to cross
  // her way there must wait.
  EXPECT_NEAR(farthest_east_at_the_end(true), 1.2, 1e-9);
}

TEST(EvasionMission, APersonWalkingStraightAtAStandingRobotMakesNoContact) {
  const Scenario sc = load_scenario_text(kHeadOn, "head_on.yaml");
  MissionOptions o;
  o.executive.handle_dwell_s = 15.0;  // the robot stands at the shelf when the person comes
  o.executive.max_mission_s = 120.0;
  const MissionResult r = run_mission(sc, o);
  const MissionSummary& s = r.summary;
  EXPECT_EQ(s.collisions_person, 0);
  EXPECT_EQ(s.collisions_person_moving, 0);
  EXPECT_EQ(s.collisions_static, 0);
  EXPECT_GT(s.min_person_clearance_m, 0.0);
  EXPECT_EQ(s.deliveries_done, 1);
  // The robot was handling (standing) when the threat fired and yielded.
  auto yield = std::find_if(r.trace.mode_switches.begin(), r.trace.mode_switches.end(),
                            [](const ModeSwitchRecord& m) { return m.to == "yield"; });
  ASSERT_NE(yield, r.trace.mode_switches.end());
  EXPECT_EQ(yield->from, "handle");
  EXPECT_EQ(yield->predicate, "person_threat");
  EXPECT_EQ(yield->values.at("person_threat"), 1.0);
}

}  // namespace
}  // namespace strata
