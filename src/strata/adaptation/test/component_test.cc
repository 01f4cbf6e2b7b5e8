#include "strata/adaptation/component.h"

#include <gtest/gtest.h>

#include "test_components.h"

namespace strata {
namespace {

using testing::in;
using testing::out;

TEST(Component, PortLookup) {
  const PortSpecs ports{.inputs = {in("pose", PortType::kPose), in("plan", PortType::kPlan)},
                        .outputs = {out("mpc", PortType::kMpcResult)}};
  EXPECT_EQ(ports.input_index("plan"), 1);
  EXPECT_EQ(ports.input_index("mpc"), -1);
  EXPECT_EQ(ports.output_index("mpc"), 0);
  EXPECT_EQ(ports.input_list(), "pose, plan");
  EXPECT_EQ(PortSpecs{}.output_list(), "none");
}

TEST(Component, RejectsMalformedPorts) {
  EXPECT_THROW(testing::make({.inputs = {in("a", PortType::kFlag), in("a", PortType::kNumber)}}),
               std::invalid_argument);
  EXPECT_THROW(testing::make({.outputs = {out("min-distance", PortType::kNumber)}}),
               std::invalid_argument);
  EXPECT_THROW(testing::make({.outputs = {out("", PortType::kNumber)}}), std::invalid_argument);
  // The same name as input and output is fine (a pass-through).
  EXPECT_NO_THROW(testing::make(
      {.inputs = {in("a", PortType::kFlag)}, .outputs = {out("a", PortType::kFlag)}}));
}

TEST(Component, Identifiers) {
  EXPECT_TRUE(is_identifier("plan_feasible"));
  EXPECT_TRUE(is_identifier("_x1"));
  EXPECT_FALSE(is_identifier("1x"));
  EXPECT_FALSE(is_identifier("a.b"));
  EXPECT_FALSE(is_identifier(""));
}

}  // namespace
}  // namespace strata
