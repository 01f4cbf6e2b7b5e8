#include "strata/planning/person_penalty.h"

#include <gtest/gtest.h>

#include <numbers>

namespace strata {
namespace {

TEST(PersonPenalty, ForecastWalksTheRouteWithDwells) {
  const Vec2 route[] = {{0, 0}, {2, 0}};
  const RouteForecast f = forecast_route(route, true, 1.0, 1.0, 0.25, 0.5, 10);
  ASSERT_EQ(f.positions.size(), 11u);
  EXPECT_NEAR(f.positions[2].x(), 0.0, 1e-12);  // stands 1 s
  EXPECT_NEAR(f.positions[3].x(), 0.5, 1e-12);
  EXPECT_NEAR(f.positions[6].x(), 2.0, 1e-12);   // arrives at 3 s
  EXPECT_NEAR(f.positions[8].x(), 2.0, 1e-12);   // stands until 4 s
  EXPECT_NEAR(f.positions[10].x(), 1.0, 1e-12);  // and walks back (loop)
  const RouteForecast once = forecast_route(route, false, 1.0, 0.0, 0.25, 1.0, 6);
  EXPECT_NEAR(once.positions[6].x(), 2.0, 1e-12);  // stays at the end
}

TEST(PersonPenalty, PenalisesTheCellsAPersonWillOccupyThen) {
  OccupancyGrid g(60, 20, 0.05);  // 3 m x 1 m corridor
  const DistanceField df(g);
  RobotParams robot;
  robot.radius_m = 0.1;
  const Abstraction ab(df, robot,
                       {.cell_size_m = 0.25,
                        .heading_bins = 4,
                        .primitive_time_s = 1.0,
                        .speed_factor_m_s = 0.25,
                        .turn_rate_factor_rad_s = 2 * std::numbers::pi});
  // A person standing at x = 2.5 m: cells near it cost, far ones do not.
  const Vec2 route[] = {{2.5, 0.5}};
  const RouteForecast f = forecast_route(route, false, 1.0, 0.0, 0.2, 1.0, 5);
  const RouteForecast forecasts[] = {f};
  const StepPenalties pen = person_penalties(ab, forecasts, 7.0, 0.05);
  EXPECT_EQ(pen.steps(), 6);
  const StateId near = ab.state_of({2.375, 0.375, 0.0});
  const StateId far = ab.state_of({0.375, 0.375, 0.0});
  ASSERT_NE(near, kNoState);
  ASSERT_NE(far, kNoState);
  EXPECT_DOUBLE_EQ(pen.at(2, near), 7.0);
  EXPECT_DOUBLE_EQ(pen.at(2, far), 0.0);
  EXPECT_DOUBLE_EQ(pen.at(0, near), 0.0);  // step 0 is where the robot already is
}

}  // namespace
}  // namespace strata
