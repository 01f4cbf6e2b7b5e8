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

#include <Eigen/Core>
#include <array>

#include "strata/control/control_config.h"
#include "strata/control/mpc_problem.h"

namespace strata {

class PersonTracker {
 public:
  /// Throws std::invalid_argument if measurement_noise_m is not positive and finite.
  PersonTracker(const PredictionConfig& config, double measurement_noise_m, double radius_m);

  /// Fuses a measurement taken dt_s after the previous one (the first call
  /// initialises the track). A non-finite measurement or dt is rejected
  /// (returns false, the track is unchanged).
  bool update(const Vec2& measured, double dt_s);

  /// Positions at t, t + dt, .., t + H·dt into `out` (resized to H + 1).
  void predict(int horizon, double dt_s, PersonForecast& out) const;
  PersonForecast predict(int horizon, double dt_s) const;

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
