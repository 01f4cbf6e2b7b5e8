#pragma once
/// @file
/// The mission's figures, drawn with cairo as PNG: the learning curve of each
/// leg (the paper's Fig. 4, total reward per run), the kitchen with the RL
/// plans dashed, the executed trajectory dotted, the persons' paths and the
/// robot and the persons marked at three time stamps (the paper's Fig. 5),
/// and a histogram of MPC solve times. Plain data in, so any run log can be
/// drawn. Each function throws InputError (field `png`) if the file cannot be
/// written, std::invalid_argument on empty input.

#include <string>
#include <vector>

#include "strata/core/geometry.h"
#include "strata/world/occupancy_grid.h"

namespace strata {

struct LearningCurve {
  std::string label{};            ///< e.g. "leg 1: kitchenette"
  std::vector<double> returns{};  ///< total reward of each run (episode)
};

/// One panel of curves: x = run, y = total reward.
void write_learning_curves_png(const std::vector<LearningCurve>& curves, const std::string& title,
                               const std::string& path);

struct MarkedPose {
  double time_s = 0.0;
  Pose2 robot{};
  std::vector<Vec2> persons{};
};

struct TrajectoryFigure {
  std::vector<std::vector<Vec2>> plans{};    ///< the RL plans' y(t) (dashed)
  std::vector<Vec2> executed{};              ///< the robot's path (dotted)
  std::vector<std::vector<Vec2>> persons{};  ///< each person's path
  std::vector<std::string> person_names{};
  std::vector<double> person_radii{};
  double robot_radius_m = 0.3;
  std::vector<MarkedPose> marks{};  ///< robot and persons at a few time stamps
  std::vector<std::pair<std::string, Vec2>> places{};
  std::string title{};
};

void write_trajectory_png(const OccupancyGrid& grid, const TrajectoryFigure& figure,
                          const std::string& path);

/// Histogram of `values_us` (µs) with `bins` bins up to the 99.5th
/// percentile (larger values go into the last bin), median and p99 marked.
void write_histogram_png(const std::vector<double>& values_us, const std::string& title, int bins,
                         const std::string& path);

}  // namespace strata
