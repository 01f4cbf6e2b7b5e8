#pragma once
/// @file
/// The table-laying mission's deliveries (SPEC §1.4): each task is a
/// delivery — drive to `from`, pick (a short dwell), drive to `to`, place.
/// The robot decides which object to take next from the planning layer's
/// values: of the remaining tasks, the one whose pickup place is cheapest to
/// reach from where the robot stands (nearest feasible first); a task whose
/// places cannot be reached is reported unreachable and skipped.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "strata/core/geometry.h"
#include "strata/executive/run_trace.h"
#include "strata/scenario/scenario.h"

namespace strata {

/// Cost (expected primitives) of driving from one pose to another, +inf when
/// the planning layer finds no way (planning_layer.h).
using PathCost = std::function<double(const Pose2& from, const Pose2& to)>;

class TaskList {
 public:
  enum class Phase { kToPickup, kToDropoff, kDone };

  /// Throws InputError (field `tasks[i].from|to`) for an unknown place.
  TaskList(const std::vector<TaskSpec>& tasks, const std::vector<PlaceSpec>& places);

  /// Chooses the next task if none is under way: the cheapest pickup by
  /// `cost` from `robot`; records the choice (and skipped tasks) in `trace`.
  void choose_next(const Pose2& robot, const PathCost& cost, double time_s, RunTrace& trace);

  /// Picks or places the current object (at its goal); places finish a delivery.
  void handle(double time_s, RunTrace& trace);

  Phase phase() const;
  bool done() const { return phase() == Phase::kDone; }
  /// The place driven to now; nullptr when no task is under way.
  const PlaceSpec* goal() const;
  /// The current task's index into the scenario's tasks, or -1.
  int current() const { return current_; }
  /// Index of the current leg (two per delivery), counting from 0.
  int leg() const { return leg_; }
  int total() const { return static_cast<int>(tasks_.size()); }
  int delivered() const { return delivered_; }
  int unreachable() const { return unreachable_; }
  /// Tasks neither delivered nor reported unreachable.
  int left() const { return total() - delivered_ - unreachable_; }
  const std::vector<DeliveryRecord>& records() const { return records_; }

 private:
  struct Entry {
    TaskSpec spec;
    const PlaceSpec* from;
    const PlaceSpec* to;
    bool finished = false;
  };
  std::vector<Entry> tasks_;
  std::vector<DeliveryRecord> records_;
  int current_ = -1;
  bool carrying_ = false;
  int leg_ = -1;
  int delivered_ = 0;
  int unreachable_ = 0;
};

}  // namespace strata
