#include "strata/core/error.h"

#include <gtest/gtest.h>

namespace strata {
namespace {

TEST(InputError, FormatsFileLineColumnFieldMessage) {
  const InputError e({"kitchen.yaml", 12, 5}, "robot.radius", "must be positive");
  EXPECT_STREQ(e.what(), "kitchen.yaml:12:5: robot.radius: must be positive");
  EXPECT_EQ(e.location().line, 12);
  EXPECT_EQ(e.field(), "robot.radius");
  EXPECT_EQ(e.message(), "must be positive");
}

TEST(InputError, LeavesOutUnknownParts) {
  EXPECT_EQ(format_input_error({"a.yaml", 0, 0}, "", "cannot open"), "a.yaml: cannot open");
  EXPECT_EQ(format_input_error({"a.yaml", 3, 0}, "x", "bad"), "a.yaml:3: x: bad");
  EXPECT_EQ(format_input_error({}, "seed", "bad"), "seed: bad");
}

}  // namespace
}  // namespace strata
