#pragma once
/// @file
/// The social-navigation metrics of one mission, as CrowdNav (Chen et al.
/// 2019), SocNavBench (Biswas et al. 2022) and SEAN (Tsoi et al. 2022) report
/// them, accumulated tick by tick from the bodies' motion:
///
///   contacts           a person's disc entering contact with the robot's,
///                      swept over the tick (min_distance_linear_motion);
///                      robot_on_person when the robot's velocity over the
///                      tick has a component towards the person (v·(p − r) > 0
///                      at t_k), person_on_robot otherwise (at rest, or
///                      moving away); robot_moving: faster than 0.05 m/s
///                      (the first round's collisions_robot_moving)
///   intimate / personal intrusion   seconds with a person's body within
///                      0.45 m / 1.2 m of the robot's body (Hall 1966)
///   freezing           seconds the robot stands still (|v| < 0.05 m/s and
///                      |ω| < 0.05 rad/s) while on its way to a place, with no
///                      person's body within 2 m of its body
///   min clearance      the smallest body-to-body distance, m
///   path length        the robot's travelled distance, m
///
/// A person absent from the scene at either end of a tick (a recorded person
/// before or after its track) counts for none of them in that tick, and a
/// contact it was in ends.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <limits>
#include <span>
#include <vector>

#include "strata/core/geometry.h"

namespace strata {

struct SocialMetricsParams {
  double intimate_m = 0.45;        ///< Hall's intimate distance
  double personal_m = 1.2;         ///< Hall's personal distance
  double still_speed_m_s = 0.05;   ///< below this the robot stands still
  double still_turn_rad_s = 0.05;  ///< ... and below this turn rate
  double freezing_alone_m = 2.0;   ///< no person's body this close explains the standing
  double moving_speed_m_s = 0.05;  ///< collisions_robot_moving
};

/// One tick, t_k → t_{k+1}. Spans are borrowed for the call.
struct MetricTick {
  double dt_s = 0.1;
  Pose2 robot_before{};
  Pose2 robot_after{};
  double robot_radius_m = 0.0;
  std::span<const Vec2> persons_before{};
  std::span<const Vec2> persons_after{};
  std::span<const double> person_radii{};
  /// Person i is in the scene at t_k and t_{k+1} (non-zero); empty: all are.
  std::span<const std::uint8_t> present{};
  /// On its way to a place: a goal is set and the robot is not at it
  /// (handling an object, or done, is not freezing).
  bool en_route = false;
};

/// A contact that began in a tick.
struct ContactStart {
  std::size_t person = 0;
  bool robot_on_person = false;
  bool robot_moving = false;
};

class SocialMetrics {
 public:
  explicit SocialMetrics(std::size_t persons, SocialMetricsParams params = {});

  /// Adds one tick; returns the contacts that began in it. The person
  /// spans must all have the size given at construction (`present` may also
  /// be empty).
  std::vector<ContactStart> add(const MetricTick& tick);

  int contacts_robot_on_person() const { return robot_on_person_; }
  int contacts_person_on_robot() const { return person_on_robot_; }
  int contacts() const { return robot_on_person_ + person_on_robot_; }
  int contacts_robot_moving() const { return robot_moving_; }
  double intimate_intrusion_s() const { return intimate_s_; }
  double personal_intrusion_s() const { return personal_s_; }
  double freezing_s() const { return freezing_s_; }
  /// freezing_s over the time added (0 before any tick).
  double freezing_fraction() const { return time_s_ > 0.0 ? freezing_s_ / time_s_ : 0.0; }
  /// +inf while no person was seen.
  double min_clearance_m() const { return min_clearance_m_; }
  double path_length_m() const { return path_m_; }
  double time_s() const { return time_s_; }

 private:
  SocialMetricsParams p_;
  std::vector<bool> in_contact_;
  int robot_on_person_ = 0, person_on_robot_ = 0, robot_moving_ = 0;
  double intimate_s_ = 0.0, personal_s_ = 0.0, freezing_s_ = 0.0;
  double min_clearance_m_ = std::numeric_limits<double>::infinity();
  double path_m_ = 0.0, time_s_ = 0.0;
};

/// Failure to progress (Francis et al. 2023, "Principles and guidelines for
/// evaluating social robot navigation algorithms"): seconds outside
/// handling during which the robot's static path length to its current goal
/// did not drop by at least `min_progress_m` over the last `window_s`. Unlike
/// freezing it also sees a robot that oscillates, or that stands near a
/// person. A tick is stalled when some window of that length containing it
/// made too little progress; the first window_s of a leg are judged once the
/// window is full, so a robot that never starts is stalled from the leg's
/// start.
struct StallParams {
  double window_s = 5.0;        ///< Francis et al.'s horizon
  double min_progress_m = 0.2;  ///< less than the robot's own radius in 5 s
};

class StallMeter {
 public:
  explicit StallMeter(StallParams params = {}) : p_(params) {}

  /// The robot at `t_s` with `remaining_m` of static path to goal `goal`.
  /// `judged` false (handling, done, no goal) or a non-finite length ends
  /// the window; so does another goal.
  void add(double t_s, bool judged, int goal, double remaining_m);
  double stalled_s() const { return stalled_s_; }

 private:
  StallParams p_;
  std::deque<std::pair<double, double>> window_;  // (t, remaining)
  int goal_ = -1;
  double counted_until_s_ = -std::numeric_limits<double>::infinity();
  double stalled_s_ = 0.0;
};

}  // namespace strata
