#include "strata/core/number_text.h"

#include <gtest/gtest.h>

namespace strata {
namespace {

TEST(NumberText, DecimalsOfAStepAsAPersonWritesIt) {
  EXPECT_EQ(decimals_of(0.05), 2);
  EXPECT_EQ(decimals_of(0.025), 3);
  EXPECT_EQ(decimals_of(1.0), 0);
  EXPECT_EQ(decimals_of(2.5), 1);
  EXPECT_EQ(decimals_of(0.1), 1);
  EXPECT_EQ(decimals_of(1.0 / 3.0), 6);
  EXPECT_EQ(decimals_of(1.0 / 3.0, 3), 3);
}

// The depot map: 604 x 307 pixels at 0.05 m, whose sides are
// 30.200000000000003 and 15.350000000000001 in double.
TEST(NumberText, ADepotSizedMapPrintsWithoutFloatNoise) {
  const double w = 604 * 0.05;
  const double h = 307 * 0.05;
  ASSERT_NE(w, 30.2);  // the noise the format removes
  EXPECT_EQ(format_measured(w, 0.05), "30.2");
  EXPECT_EQ(format_measured(h, 0.05), "15.35");
  EXPECT_EQ(format_measured(160 * 0.05, 0.05), "8");
  EXPECT_EQ(format_measured(401 * 0.025, 0.025), "10.025");
  EXPECT_EQ(format_measured(-3 * 0.05, 0.05), "-0.15");
  EXPECT_EQ(format_measured(0.0, 0.05), "0");
  EXPECT_DOUBLE_EQ(round_measured(w, 0.05), 30.2);
  EXPECT_EQ(round_measured(w, 0.05), 30.2);
  EXPECT_EQ(round_measured(h, 0.05), 15.35);
}

}  // namespace
}  // namespace strata
