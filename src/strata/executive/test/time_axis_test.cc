// Issue 12, decision 4: the planning layer's time axis is the one the
// executive follows. The persons' penalty of step k is charged at
// step_times_s[k] (PlanRecord); driving the plan through the executive on
// an empty map, the robot must be at the plan's state k then, within one
// step, whatever retiming (reference speed-up, speed and turn-rate caps)
// the executive applies to y.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "strata/executive/mission.h"
#include "strata/scenario/scenario.h"

namespace strata {
namespace {

// A room without obstacles or persons; the leg from the dock to the desk
// needs turns on the spot, curves and straight runs.
constexpr const char* kEmptyRoom = R"(name: empty_room
seed: 3
map: {size: [9.0, 6.0], resolution: 0.05, border_walls: 0.1}
places:
  dock: {x: 1.2, y: 1.2, phi: 0.0}
  desk: {x: 7.5, y: 4.6, phi: 1.5707963267948966}
robot: {radius: 0.3, speed: [-0.2, 1.0], turn_rate: [-1.0, 1.0], slow_radius: 0.8,
        start: {x: 1.2, y: 1.2, phi: 3.141592653589793}}
persons: []
tasks:
  - {object: box, from: dock, to: desk}
)";

// The sample whose time is nearest to t.
const TickSample& sample_at(const std::vector<TickSample>& samples, double t) {
  const TickSample* best = &samples.front();
  for (const TickSample& s : samples) {
    if (std::abs(s.time_s - t) < std::abs(best->time_s - t)) best = &s;
  }
  return *best;
}

// How far apart two poses are in merge tolerances (position and heading):
// on-the-spot turns differ in heading only.
double pose_distance(const Pose2& a, const Pose2& b, const PlanningConfig& pc) {
  return (a.position() - b.position()).norm() / pc.merge_distance_m +
         std::abs(wrap_angle(a.phi - b.phi)) / pc.merge_heading_rad;
}

// The largest |j − k| over the penalty steps k of the leg to the desk, j the
// plan state nearest to the robot at step k's time; the steps checked.
struct AxisCheck {
  int worst = 0;
  int checked = 0;
  int states = 0;
};

AxisCheck check_axis(const std::string& abstraction, bool executive_time) {
  Scenario sc = load_scenario_text(kEmptyRoom, "empty_room.yaml");
  sc.planning.abstraction = abstraction;
  MissionOptions o;
  o.executive.max_mission_s = 120.0;
  o.executive.plan_on_executive_time = executive_time;
  const MissionResult r = run_mission(sc, o);
  EXPECT_EQ(r.summary.deliveries_done, 1);

  const PlanRecord* leg = nullptr;
  double next_plan_s = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < r.trace.plans.size(); ++i) {
    const PlanRecord& p = r.trace.plans[i];
    if (leg == nullptr && p.goal == "desk" && p.trigger == "new_goal") {
      leg = &p;
      if (i + 1 < r.trace.plans.size()) next_plan_s = r.trace.plans[i + 1].time_s;
    }
  }
  AxisCheck out;
  EXPECT_NE(leg, nullptr);
  if (leg == nullptr) return out;
  EXPECT_EQ(leg->status, "ok");
  // A leg long enough that a wrong time axis drifts by many steps.
  EXPECT_GE(leg->actions, 10);
  EXPECT_EQ(leg->plan_poses.size(), static_cast<std::size_t>(leg->actions) + 1);
  EXPECT_EQ(leg->step_times_s.size(), leg->plan_poses.size());
  for (std::size_t k = 1; k < leg->step_times_s.size(); ++k) {
    EXPECT_GT(leg->step_times_s[k], leg->step_times_s[k - 1]);
  }
  out.states = static_cast<int>(leg->step_times_s.size());
  for (std::size_t k = 0; k < leg->step_times_s.size() && !leg->plan_poses.empty(); ++k) {
    const double t = leg->time_s + leg->step_times_s[k];
    if (t >= next_plan_s) break;  // a replan has its own axis
    const TickSample& at = sample_at(r.samples, t);
    // The leg ends where the robot is within the goal tolerance (it then
    // handles the box), which may be before the plan's last states.
    if (at.mode.find("drive") == std::string::npos) break;
    std::size_t nearest = 0;
    for (std::size_t j = 1; j < leg->plan_poses.size(); ++j) {
      if (pose_distance(at.robot, leg->plan_poses[j], sc.planning) <
          pose_distance(at.robot, leg->plan_poses[nearest], sc.planning)) {
        nearest = j;
      }
    }
    out.worst = std::max(out.worst, std::abs(static_cast<int>(nearest) - static_cast<int>(k)));
    ++out.checked;
  }
  return out;
}

class TimeAxis : public ::testing::TestWithParam<std::string> {};

TEST_P(TimeAxis, TheRobotIsAtThePlansStateWhenItsPenaltyStepComes) {
  const AxisCheck c = check_axis(GetParam(), true);
  EXPECT_LE(c.worst, 1);
  // The leg ran on its first plan (an empty map gives no reason to replan)
  // up to its last state or the goal tolerance.
  EXPECT_GE(c.checked, c.states - 4);
}

// The check can fail: the planner's own clock (k·T) is not where the robot is.
TEST_P(TimeAxis, ThePlannersOwnClockIsNotTheExecutives) {
  const AxisCheck c = check_axis(GetParam(), false);
  EXPECT_GE(c.worst, 2);
}

INSTANTIATE_TEST_SUITE_P(Abstractions, TimeAxis, ::testing::Values("lattice", "grid"));

}  // namespace
}  // namespace strata
