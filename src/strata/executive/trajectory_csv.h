#pragma once
/// @file
/// The run's trajectory as CSV, one row per control step t_k:
///
///   t,robot_x,robot_y,robot_phi,robot_yaw,robot_location,<p>_x,<p>_y,<p>_location,...
///
/// robot_phi is the paper's heading (from +y), robot_yaw the REP-103 yaw
/// (from +x); robot_location is z1 or z2, a person's location walk or stand,
/// or away with empty x and y while a recorded person is not in the scene.
/// A row's location is the automaton's current location: the one whose flow
/// produced the row's state. Numbers have fixed precision (t: 3 decimals,
/// positions and angles: 6), so equal runs give byte-identical files.

#include <ostream>

#include "strata/executive/simulator.h"

namespace strata {

class TrajectoryCsvWriter {
 public:
  /// Writes the header for the simulator's persons (names from the scenario).
  TrajectoryCsvWriter(std::ostream& out, const WorldSimulator& sim);
  /// Appends the row of the simulator's current time.
  void write_row(const WorldSimulator& sim);

 private:
  std::ostream& out_;
};

}  // namespace strata
