#pragma once
/// @file
/// The persons' observed ways as a clearance map (identification of the
/// persons' habits, SPEC §1.3): per person and per cell of a grid over the
/// room, the distance from the cell's centre to the nearest stretch of way
/// the person was seen to walk (the segments between its recorded walking
/// positions), capped at max_distance_m.
///
/// Persons in a home walk the same ways again and again, and they do not
/// yield: a robot that stops on one of them is walked into sooner or later.
/// The executive therefore waits, yields and ends its escapes off every
/// person's way (clearance() ≥ the margin) and crosses a way only when the
/// persons' forecasts keep the crossing clear.

#include <vector>

#include "strata/core/geometry.h"

namespace strata {

class WayMap {
 public:
  /// A grid of resolution_m cells covering [lower, lower + extent].
  WayMap(const Vec2& lower, const Vec2& extent, double resolution_m = 0.1,
         double max_distance_m = 1.5);

  /// Records that person `person` (radius radius_m) walked from a to b.
  void add_segment(int person, const Vec2& a, const Vec2& b, double radius_m);

  /// The distance from q to person `person`'s way (max_distance_m when it
  /// has none that near, or q is outside the grid).
  double distance(int person, const Vec2& q) const;
  /// The smallest clearance beyond both radii of a robot of radius
  /// robot_radius_m at q to any person's way (max_distance_m − radii when none).
  double clearance(const Vec2& q, double robot_radius_m) const;
  /// Whether any way has been recorded.
  bool empty() const { return people_.empty(); }
  int persons() const { return static_cast<int>(people_.size()); }

 private:
  struct Person {
    std::vector<float> distance;  // per cell, row-major from the lower-left
    double radius_m = 0.25;
  };
  int cell_index(const Vec2& q) const;  // −1 outside

  Vec2 lower_;
  double res_;
  double max_d_;
  int nx_, ny_;
  std::vector<Person> people_;
};

}  // namespace strata
