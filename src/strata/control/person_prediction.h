#pragma once
/// @file
/// Person prediction with identification (SPEC §1.3: "identification re-fits
/// the models ... to the perceived situation").
///
/// Each tracked person has a constant-velocity motion model, state
/// (position, velocity), fitted online to noisy position measurements by a
/// Kalman filter: white acceleration of intensity q (m²/s³) as process noise,
/// measurement noise σ (the scenario's `measurement_noise_m`). Identification
/// of a behaviour change: the normalised innovation squared νᵀS⁻¹ν is tested
/// against a χ²(2) gate; a measurement outside the gate is not fused, and
/// `reset_after_outliers` consecutive outliers re-fit the model from the
/// recent measurements (position = last measurement, velocity = least-squares
/// slope of the outliers), as when a person stops, starts or turns.
/// Prediction over H steps extrapolates the fitted model at constant velocity.
///
/// PersonForecaster makes the one forecast of a person that every layer
/// consumes (core/person_forecast.h) from the person's observed positions alone.

#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

#include "strata/control/control_config.h"
#include "strata/control/mpc_problem.h"
#include "strata/core/person_forecast.h"

namespace strata {

/// Options of PersonForecaster. The defaults were tuned on the first half of
/// each recorded scene (data/pedestrians/, frames before the middle one) and
/// are reported on both scenes whole (`strata forecast`).
struct ForecastConfig {
  /// The turn rate of the along-way hypothesis compares the heading of the
  /// newest this-long stretch of track with the one before: 2-3 steps of a
  /// person's gait (shorter lets the gait's sway through, longer lags a turn).
  double velocity_window_s = 1.2;
  /// The velocity of the hypotheses is a least-squares slope over the newest
  /// m ∈ [2, velocity_points_max] observations, m chosen per person by how
  /// well it would have forecast the person's own newest observations.
  int velocity_points_max = 5;
  /// ... a longer fit is taken only when its backtest error is below this
  /// share of the best shorter one's.
  double longer_fit_gain = 0.7;
  /// Slower than this a person is forecast to stand first (its stop
  /// hypothesis most likely). Off (0) by default: on both recorded scenes the
  /// slow drift of persons who stand in groups or browse is better continued
  /// than stopped (the stop hypothesis stays among the K).
  double standing_speed_m_s = 0.0;
  /// Angle of the veer hypotheses from the heading, rad (the spread of
  /// pedestrians' heading changes over 4.8 s on ETH/UCY is some 20-30°).
  double veer_rad = 0.3;
  /// Turn rate of the along-way hypothesis is the observed one, capped here
  /// (a person walking round a corner at 1.3 m/s on a 1.5 m radius).
  double max_turn_rate_rad_s = 0.8;
  /// The observed turn rate fades with this time constant, s (persons come
  /// out of a bend rather than walk circles).
  double turn_fade_s = 2.0;
  /// The most likely hypothesis lets the speed fade with this time constant,
  /// s (∞: pure constant velocity). Pedestrians slow, stop and turn more
  /// often than they speed up straight on, so their expected position falls
  /// short of straight-line extrapolation.
  double speed_fade_s = 60.0;
  /// Deceleration of the slow-down hypothesis, m/s² (a comfortable stop of a
  /// walking pedestrian takes 2-3 s from 1.3 m/s).
  double slow_down_m_s2 = 0.5;
  /// Prior weights of the hypotheses of a walking person (normalised).
  double weight_cv = 0.40;
  double weight_along_way = 0.2;
  double weight_veer = 0.12;  ///< each side
  double weight_slow_down = 0.08;
  double weight_stop = 0.08;
  /// Weight of the stop hypothesis of a standing person.
  double weight_stop_standing = 0.7;
  int max_hypotheses = 6;  ///< K
};

/// Forecasts a person from its observed positions (newest last, times
/// strictly increasing). Only what is observed is used.
class PersonForecaster {
 public:
  explicit PersonForecaster(ForecastConfig config = {}) : c_(config) {}

  /// Fills `out` (reusing its storage) with at most max_hypotheses
  /// hypotheses of `steps` + 1 positions each, step_s apart, from the newest
  /// observation on. With a single observation every hypothesis stands.
  /// Precondition: positions.size() == times_s.size() ≥ 1, steps ≥ 0, step_s > 0.
  void forecast(std::span<const Vec2> positions, std::span<const double> times_s, int steps,
                double step_s, PersonForecast& out) const;

  const ForecastConfig& config() const { return c_; }

 private:
  static constexpr int kBacktestSteps = 2;
  static constexpr int kBacktestFolds = 3;
  std::size_t velocity_points(std::span<const Vec2> p, std::span<const double> t) const;

  ForecastConfig c_;
};

class PersonTracker {
 public:
  /// Throws std::invalid_argument if measurement_noise_m is not positive and finite.
  PersonTracker(const PredictionConfig& config, double measurement_noise_m, double radius_m);

  /// Fuses a measurement taken dt_s after the previous one (the first call
  /// initialises the track). A non-finite measurement or dt is rejected
  /// (returns false, the track is unchanged).
  bool update(const Vec2& measured, double dt_s);

  /// Positions at t, t + dt, .., t + H·dt into `out` (resized to H + 1), at
  /// the filter's constant velocity.
  void predict(int horizon, double dt_s, PredictedDisc& out) const;
  PredictedDisc predict(int horizon, double dt_s) const;

  bool initialised() const { return initialised_; }
  Vec2 position() const { return state_.head<2>(); }
  Vec2 velocity() const { return state_.tail<2>(); }
  /// How often the model was re-fitted after a behaviour change.
  int refits() const { return refits_; }
  double radius_m() const { return radius_m_; }

 private:
  void refit();

  PredictionConfig config_;
  double sigma_m_;
  double radius_m_;
  Eigen::Vector4d state_ = Eigen::Vector4d::Zero();
  Eigen::Matrix4d cov_ = Eigen::Matrix4d::Identity();
  bool initialised_ = false;
  int outliers_ = 0;
  int refits_ = 0;
  // Recent measurements and their time gaps (ring buffer), for re-fitting.
  static constexpr int kWindow = 8;
  std::array<Vec2, kWindow> window_{};
  std::array<double, kWindow> window_dt_{};
  int window_count_ = 0;
  int window_head_ = 0;
};

}  // namespace strata
