#include "strata/adaptation/mode_controller.h"

#include <gtest/gtest.h>

#include "test_registry.h"

namespace strata {
namespace {

using Strings = std::vector<std::string>;

const std::string kKitchen =
    std::string(STRATA_SOURCE_DIR) + "/tests/data/adaptation/kitchen_modes.yaml";

class ControllerTest : public ::testing::Test {
 protected:
  testing::Script script_;
  ComponentRegistry registry_ = testing::make_registry(script_);
  ModeSwitchDiagram diagram_ = load_mode_switch_diagram(kKitchen, registry_);
  System system_ = build_system(diagram_.system_spec(), registry_);

  // The system runs exactly the diagram's configuration of `mode`.
  void expect_applied(const std::string& mode, const Strings& components, const Strings& channels) {
    EXPECT_EQ(system_.active_components(), components) << mode;
    EXPECT_EQ(system_.active_channels(), channels) << mode;
    EXPECT_EQ(diagram_.channels(mode), channels) << mode;
    EXPECT_EQ(system_.configuration(), diagram_.configuration(mode)) << mode;
  }

  // One tick of the executive: components exchange messages, then δ.
  std::optional<ModeSwitchRecord> tick(ModeController& c, double t) {
    script_.log.clear();
    system_.step(t);
    return c.update(t);
  }
};

TEST_F(ControllerTest, SwitchesReWireTheRunningSystem) {
  Component* const planner = system_.component("planner");
  ModeController c(diagram_, system_, 0.0);
  const Strings driving{"sensor", "tracker", "planner", "mpc", "kb", "tasks"};
  const Strings driving_channels{"feasibility", "pose_mpc",   "pose_planner",  "pose_tracker",
                                 "reference",   "tracks_mpc", "tracks_planner"};
  EXPECT_EQ(c.current_mode(), "drive");
  expect_applied("drive", driving, driving_channels);

  EXPECT_EQ(tick(c, 0.1), std::nullopt);
  EXPECT_EQ(script_.log, (Strings{"step sensor:", "step tracker:", "step planner:sarsa",
                                  "step mpc:native", "step kb:", "step tasks:"}));

  // A person comes close: drive -> careful, the MPC switches to ipopt.
  script_.min_person_distance = 0.8;
  auto r = tick(c, 0.2);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->from, "drive");
  EXPECT_EQ(r->to, "careful");
  EXPECT_EQ(r->predicate, "min_person_distance < 1.0");
  EXPECT_EQ(r->time_s, 0.2);
  EXPECT_EQ(r->values.at("min_person_distance"), 0.8);
  EXPECT_EQ(system_.configuration().components.at("mpc"), "ipopt");
  expect_applied("careful", driving, driving_channels);  // same set, another algorithm
  tick(c, 0.3);
  EXPECT_EQ(script_.log[3], "step mpc:ipopt");

  // No plan: careful -> wait; planner and MPC leave, the holder comes in.
  script_.plan_feasible = false;
  r = tick(c, 0.4);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->to, "wait");
  EXPECT_EQ(r->predicate, "!plan_feasible");
  expect_applied("wait", {"sensor", "tracker", "holder", "kb", "tasks"},
                 {"pose_holder", "pose_tracker"});
  EXPECT_EQ(system_.variables().count("plan_feasible"), 0u);
  EXPECT_EQ(system_.variables().count("holding"), 0u);  // the holder has not stepped yet
  const auto planner_steps = planner->step_count();

  // The way is clear at once, but wait holds for 2 s (time_in_mode_s >= 2).
  script_.plan_feasible = true;
  script_.min_person_distance = 3.0;
  EXPECT_EQ(tick(c, 1.0), std::nullopt);
  EXPECT_EQ(script_.log,
            (Strings{"step sensor:", "step tracker:", "step holder:", "step kb:", "step tasks:"}));
  EXPECT_EQ(system_.variables().at("holding"), 1.0);
  EXPECT_EQ(tick(c, 2.3), std::nullopt);
  r = tick(c, 2.4);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->to, "drive");
  EXPECT_EQ(r->values.at("time_in_mode_s"), 2.4 - 0.4);
  // The same planner object resumes; it was not stepped while waiting.
  EXPECT_EQ(system_.component("planner"), planner);
  EXPECT_EQ(planner->step_count(), planner_steps);
  expect_applied("drive", driving, driving_channels);
  EXPECT_EQ(system_.configuration().components.at("mpc"), "native");

  // All deliveries done: the outer transition leaves `deliver` from any sub-mode.
  script_.tasks_left = 0;
  r = tick(c, 2.5);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->to, "done");
  EXPECT_EQ(r->declared_in, "deliver");
  expect_applied("done", {"sensor"}, {});
  EXPECT_EQ(tick(c, 2.6), std::nullopt);
  EXPECT_EQ(script_.log, (Strings{"step sensor:"}));

  ASSERT_EQ(c.log().size(), 4u);
  Strings path;
  for (const auto& rec : c.log()) path.push_back(rec.from + "->" + rec.to);
  EXPECT_EQ(path, (Strings{"drive->careful", "careful->wait", "wait->drive", "drive->done"}));
}

TEST_F(ControllerTest, InputsAddTheBuiltInTimes) {
  ModeController c(diagram_, system_, 1.5);
  const VariableMap in = c.inputs(2.0);
  EXPECT_EQ(in.at("time_s"), 2.0);
  EXPECT_EQ(in.at("time_in_mode_s"), 0.5);
  EXPECT_EQ(in.count("plan_feasible"), 0u);  // nothing sent yet
}

}  // namespace
}  // namespace strata
