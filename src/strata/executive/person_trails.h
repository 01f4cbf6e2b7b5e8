#pragma once
/// @file
/// The ways each person has been seen to walk, for forecasts beyond
/// constant velocity (identification of the persons' habits, SPEC §1.3).
///
/// Long forecasts need a steadier velocity than the MPC's Kalman tracker
/// gives (its heading wanders by some 20° at a 0.02 m measurement noise,
/// which over 4 s is a metre): observe() fits position and velocity by least
/// squares to the last window_s of raw measurements (to the last half of it
/// when the fit's residual shows a turn), about 0.02 m/s of velocity noise.
///
/// Persons in a home walk the same ways again and again, and a person who
/// stands at the end of a way walks off along one of them — which a
/// constant-velocity model, which predicts a standing person to stand on,
/// cannot foresee: a robot waiting in that way is walked into when the
/// person departs. So the tracker records every person's walking positions
/// (every record_every_s), and forecasts() adds, to the constant-velocity
/// hypothesis, the way the person walked on from each of its last few
/// passes near where it is now (heading alike when it walks), re-timed at
/// its current speed (a standing person: the fastest it was seen to walk,
/// departing at once).

#include <cstddef>
#include <optional>
#include <vector>

#include "strata/executive/evasion.h"
#include "strata/executive/way_map.h"

namespace strata {

struct PersonTrailsOptions {
  double window_s = 1.0;              ///< least-squares window of the velocity fit
  double record_every_s = 0.2;        ///< trail sampling while walking
  double match_radius_m = 0.4;        ///< a pass is "near" within this distance
  double recent_s = 4.0;              ///< passes newer than this are the current walk
  int max_hypotheses = 3;             ///< trail hypotheses per person (the newest passes)
  std::size_t max_samples = 4000;     ///< per person; the oldest half is dropped beyond
  bool trails_while_walking = false;  ///< trail hypotheses for walking persons too
  /// A walking person on a way it has walked before in the same heading
  /// (a pass older than recent_s) stops, in its constant-velocity forecast,
  /// where that forecast leaves its observed ways by more than this (persons
  /// turn or stand at the ends of their ways rather than walk on into the
  /// room), and also gets the trail hypotheses of those passes (where it
  /// turned or went on before). 0: off.
  double way_bound_m = 0.0;
  /// The bound applies only while the person's heading has at least this
  /// cosine with an earlier pass there (0.5: within 60°; a person cutting
  /// across, e.g. from its niche straight to the far end, walks a new way:
  /// its forecast is not cut).
  double way_bound_min_cos = 0.5;
};

class PersonTrails {
 public:
  explicit PersonTrails(PersonTrailsOptions options = {}) : o_(options) {}

  /// Fuses person `person`'s raw measured position at time t_s (strictly
  /// increasing per person) and records its trail while it walks.
  void observe(int person, const Vec2& measured, double radius_m, double t_s,
               const EvasionSettings& s);

  /// The fitted position and velocity (nullptr before the first observe()).
  const MovingDisc* estimate(int person) const;

  /// Appends the hypotheses of person `person` at time t_s to `out`: the
  /// constant-velocity one of estimate() first, then the trail hypotheses
  /// (each marked walking, settings.steps() + 1 positions). Nothing before
  /// the first observe().
  void forecasts(int person, double t_s, const EvasionSettings& s,
                 std::vector<ForecastPath>& out) const;
  /// As above; with walking_trails a walking person also gets the trail
  /// hypotheses of its passes heading alike (where it turned or went on
  /// before), whatever the options say.
  void forecasts(int person, double t_s, const EvasionSettings& s, std::vector<ForecastPath>& out,
                 bool walking_trails) const;
  void set_max_hypotheses(int n) { o_.max_hypotheses = n; }
  void set_way_bound(double m) { o_.way_bound_m = m; }
  void set_way_bound_min_cos(double c) { o_.way_bound_min_cos = c; }

  /// Also records the ways in a WayMap over [lower, lower + extent]: the
  /// segments between consecutive walking samples (at most 3 record
  /// intervals apart).
  void enable_way_map(const Vec2& lower, const Vec2& extent);
  /// The ways recorded so far (nullptr unless enable_way_map() was called).
  const WayMap* way_map() const { return way_map_ ? &*way_map_ : nullptr; }
  /// The fastest person `person` was seen to walk, m/s (0 before).
  double max_speed(int person) const;
  /// When person `person` was first observed (+inf before).
  double first_seen_s(int person) const;

  std::size_t samples(int person) const;
  /// Every person's observed walking positions, thinned to at least
  /// spacing_m apart (the persons' habitual ways).
  std::vector<Vec2> ways(double spacing_m) const;

 private:
  struct Sample {
    Vec2 position;
    Vec2 velocity;
    double time_s;
  };
  struct Trail {
    std::vector<Vec2> window;  // raw measurements, oldest first
    std::vector<double> window_t;
    MovingDisc estimate;
    bool has_estimate = false;
    std::vector<Sample> samples;
    double last_s = -1e18;
    double first_s = 1e18;
    double max_speed_m_s = 0.0;
  };
  // Appends `steps` positions that walk the trail w from sample `seg` (one
  // step of step_len each), shifted by `offset`: towards newer samples, or
  // with `backwards` towards older ones while consecutive samples are at most
  // max_gap_s apart (one walk, not two joined across a gap).
  // Whether a sample older than recent_s lies within the match radius of
  // `at` with a velocity within acos(min_cos) of `heading` (a unit vector).
  bool passed_alike(const Trail& tr, const Vec2& at, const Vec2& heading, double t_s,
                    double min_cos) const;
  static void follow_trail(const std::vector<Sample>& w, std::size_t seg, bool backwards,
                           double max_gap_s, const Vec2& offset, double step_len, int steps,
                           std::vector<Vec2>& positions);

  PersonTrailsOptions o_;
  std::vector<Trail> trails_;
  std::optional<WayMap> way_map_;
};

}  // namespace strata
