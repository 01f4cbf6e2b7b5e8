#include "strata/adaptation/message.h"

#include <gtest/gtest.h>

namespace strata {
namespace {

TEST(Message, TypeOfFollowsTheAlternative) {
  EXPECT_EQ(type_of(Message{Pose2{}}), PortType::kPose);
  EXPECT_EQ(type_of(Message{PersonTracks{}}), PortType::kPersonTracks);
  EXPECT_EQ(type_of(Message{PlanMessage{}}), PortType::kPlan);
  EXPECT_EQ(type_of(Message{ReferenceTrajectory{}}), PortType::kReferenceTrajectory);
  EXPECT_EQ(type_of(Message{MpcResultMessage{}}), PortType::kMpcResult);
  EXPECT_EQ(type_of(Message{true}), PortType::kFlag);
  EXPECT_EQ(type_of(Message{2.5}), PortType::kNumber);
}

TEST(Message, PortTypeNamesRoundTrip) {
  for (int i = 0; i < 7; ++i) {
    const auto type = static_cast<PortType>(i);
    EXPECT_EQ(port_type_from_string(to_string(type)), type);
  }
  EXPECT_FALSE(port_type_from_string("trajectory").has_value());
}

TEST(Message, VariablesMatchTheDeclaredNames) {
  const std::vector<Message> samples = {
      Pose2{1.0, 2.0, 0.5},
      PersonTracks{PersonTrack{.name = "p1"}, PersonTrack{.name = "p2"}},
      PlanMessage{.feasible = true, .actions = {0, 3, 3}},
      ReferenceTrajectory{.poses = {Pose2{}, Pose2{}}},
      MpcResultMessage{.feasible = false, .cost = 4.0, .solve_time_us = 120.0},
      true,
      0.75};
  for (const auto& m : samples) {
    VariableMap vars;
    append_variables("p", m, vars);
    std::vector<std::string> names;
    for (const auto& [name, value] : vars) names.push_back(name);
    auto expected = variable_names("p", type_of(m));
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(names, expected) << to_string(type_of(m));
  }
}

TEST(Message, VariableValues) {
  VariableMap vars;
  append_variables("plan", PlanMessage{.feasible = true, .actions = {1, 2, 3}}, vars);
  append_variables("pose", Pose2{1.0, 2.0, 0.5}, vars);
  append_variables("goal_reached", false, vars);
  append_variables("mpc", MpcResultMessage{.feasible = false, .cost = 4.0}, vars);
  EXPECT_EQ(vars.at("plan_feasible"), 1.0);
  EXPECT_EQ(vars.at("plan_length"), 3.0);
  EXPECT_EQ(vars.at("pose_y"), 2.0);
  EXPECT_EQ(vars.at("pose_phi"), 0.5);
  EXPECT_EQ(vars.at("goal_reached"), 0.0);
  EXPECT_EQ(vars.at("mpc_feasible"), 0.0);
  EXPECT_EQ(vars.at("mpc_cost"), 4.0);
}

}  // namespace
}  // namespace strata
