// A tiny program outside the Strata tree, built against the installed package.
#include <cstdio>
#include <strata/core/rng.h>
#include <strata/core/version.h>
#include <strata/hybrid/robot.h>
#include <strata/world/distance_field.h>

int main() {
  strata::OccupancyGrid grid(40, 40, 0.1);
  const strata::DistanceField field(grid);
  strata::Rng rng(1);
  const strata::RobotState x = strata::robot_flow(strata::RobotLocation::kZ1, {2.0, 2.0, 0.0},
                                                  {1.0, 0.0}, 0.1);
  const double clearance = field.clearance(x.head<2>(), 0.3);
  std::printf("strata %s clearance %.3f draw %.3f\n", strata::version(), clearance, rng.uniform01());
  return clearance > 1.0 ? 0 : 1;
}
