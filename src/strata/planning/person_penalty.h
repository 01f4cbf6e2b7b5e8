#pragma once
/// @file
/// Persons in planning (SPEC §1.2): their predicted motion becomes
/// time-indexed penalties on the cells it occupies, so the learned policy
/// keeps away from where people will be, at the time they will be there.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "strata/core/geometry.h"
#include "strata/planning/abstraction.h"
#include "strata/planning/planner.h"

namespace strata {

/// A person's predicted positions: positions[k] at time k·step_s.
struct RouteForecast {
  std::vector<Vec2> positions;
  double step_s = 1.0;
  double radius_m = 0.25;
};

/// The nominal motion of a route-walking person from its initial state (the
/// PersonAutomaton of hybrid/person.h starts standing at route[0]): stand
/// dwell_s, walk to the next waypoint at speed_m_s, stand dwell_s, ... (cyclic
/// with loop, else stay at the last waypoint). `steps` + 1 positions.
/// Precondition: a non-empty route, speed_m_s > 0.
RouteForecast forecast_route(std::span<const Vec2> route, bool loop, double speed_m_s,
                             double dwell_s, double radius_m, double step_s, int steps);

/// The cells of Σ (num_drivable_cells() ranks, each at the centre of its
/// states) in square buckets, so that the cells near a point are found
/// without visiting every cell.
class CellBuckets {
 public:
  explicit CellBuckets(const Abstraction& abstraction);
  /// Calls visit(rank, centre) for every cell whose centre may lie within
  /// reach_m of p: a superset of those that do (callers test the distance).
  template <class Visit>
  void near(const Vec2& p, double reach_m, Visit&& visit) const;

 private:
  /// The bucket range [lo, hi] covering [v − reach, v + reach] on an axis of
  /// n buckets from origin; false if it misses the grid.
  bool range(double v, double reach_m, double origin, int n, int& lo, int& hi) const;

  double bucket_m_ = 1.0;
  double x0_ = 0.0, y0_ = 0.0;
  int columns_ = 1, rows_ = 1;
  std::vector<int> start_;     // bucket → first entry in ranks_ (columns·rows + 1)
  std::vector<int> ranks_;     // cell ranks, bucket-major
  std::vector<Vec2> centres_;  // centres of ranks_, same order
};

/// The time-indexed occupancy of Σ's cells by predicted persons, the
/// space-time structure the penalties are read from: for every forecast and
/// step k ≥ 1, the cells whose centre the robot's disc (radius + margin_m)
/// overlaps the person at one of four instants of ((k−1)·T, k·T]. Each
/// forecast's cells are computed once when it is set; replacing one forecast
/// recomputes only that one.
class PersonOccupancy {
 public:
  PersonOccupancy(const Abstraction& abstraction, double margin_m);
  /// Replaces every forecast.
  void assign(std::span<const RouteForecast> forecasts);
  /// Sets forecast i (i == size() appends one).
  void set(std::size_t i, const RouteForecast& forecast);
  std::size_t size() const { return occupied_.size(); }
  /// Steps of the penalty table: those of the shortest forecast (0 if none).
  int steps() const;
  /// `cost` on every state of an occupied cell at step k (once, however many
  /// persons occupy it); empty without forecasts or when cost is 0.
  StepPenalties penalties(double cost) const;

 private:
  // One forecast's occupied cells: step k's ranks are
  // ranks[start[k − 1] .. start[k]), for k = 1 .. steps − 1.
  struct Cells {
    int steps = 0;
    std::vector<int> start;
    std::vector<int> ranks;
  };
  Cells occupy(const RouteForecast& forecast);

  const Abstraction* abstraction_;
  double margin_m_;
  CellBuckets buckets_;
  std::vector<Cells> occupied_;
  std::vector<std::uint32_t> seen_;  // per rank: the visit it was last recorded in
  std::uint32_t visit_ = 0;          // one per forecast and step occupied
};

template <class Visit>
void CellBuckets::near(const Vec2& p, double reach_m, Visit&& visit) const {
  int c0 = 0, c1 = 0, r0 = 0, r1 = 0;
  if (!range(p.x(), reach_m, x0_, columns_, c0, c1) || !range(p.y(), reach_m, y0_, rows_, r0, r1)) {
    return;
  }
  for (int r = r0; r <= r1; ++r) {
    const int row = r * columns_;
    for (int i = start_[row + c0]; i < start_[row + c1 + 1]; ++i) visit(ranks_[i], centres_[i]);
  }
}

/// Penalties for Σ of `abstraction`: entering a state at step k costs `cost`
/// if the robot's disc (radius + margin_m) at the state's cell centre overlaps
/// a predicted person anywhere in the step's interval ((k−1)·T, k·T], sampled
/// at four instants. The table has as many steps as the shortest forecast.
/// The same as PersonOccupancy(abstraction, margin_m) with `forecasts`
/// assigned, then penalties(cost).
StepPenalties person_penalties(const Abstraction& abstraction,
                               std::span<const RouteForecast> forecasts, double cost,
                               double margin_m);

}  // namespace strata
