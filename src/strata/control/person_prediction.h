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
/// are reported on both scenes whole (`strata forecast`); the parameters of
/// the flow hypothesis, of the Bayesian weights and of the uncertainty radii
/// were fitted on the windows of the first half of eth_hotel alone.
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
  /// The flow hypothesis turns its heading towards the map's direction with
  /// this time constant, s, at full evidence (a person's heading follows a
  /// bend of the lane within a stride or two).
  double flow_align_s = 0.5;
  /// Evidence (pooled observations) at which the map's direction has half
  /// its pull: a lane seen walked by some eight persons (a walker leaves
  /// about two observations per 1 m cell).
  double flow_evidence = 16.0;
  /// Prior weights of the hypotheses of a walking person (normalised with
  /// the backtest likelihood: the posterior is the weight).
  double weight_cv = 0.2;
  double weight_flow = 0.6;
  double weight_along_way = 0.1;
  double weight_veer = 0.06;  ///< each side
  double weight_slow_down = 0.04;
  double weight_stop = 0.04;
  /// Weight of the stop hypothesis of a standing person.
  double weight_stop_standing = 0.7;
  /// The likelihood of a hypothesis is that of the person's newest this-long
  /// stretch of observations, forecast by the hypothesis from the ones
  /// before (three 0.4 s frames: as long as the velocity fit is, so that a
  /// window of 8 observations keeps 5 to fit on).
  double backtest_s = 1.2;
  /// The residual of a forecast τ ahead is taken as isotropic Gaussian with
  /// σ(τ) = sigma0 + (sigma_rate + sigma_speed_share·speed)·τ: the few
  /// centimetres of annotation noise, plus a spread growing with the horizon
  /// (a standing person starts to walk) and with the distance walked (a
  /// heading error of 20°, sin 20° = 0.34, displaces a walker by a third of
  /// its way). The backtest's likelihood uses it, and it scales the radii.
  double sigma0_m = 0.02;
  double sigma_rate_m_s = 0.02;
  double sigma_speed_share = 0.35;
  int max_hypotheses = 6;  ///< K
};

/// Online calibration of the uncertainty radii (adaptive conformal
/// prediction, Gibbs & Candès 2021): per hypothesis kind and horizon, a
/// factor q on σ(τ) that is raised after every true position it missed and
/// lowered after every one it held, so that in the long run the share held
/// is `coverage`. It learns only from forecasts whose truth is known
/// (update()), so a scoring that feeds it only matured windows never peeks.
class ForecastCalibration {
 public:
  /// Horizon buckets of 0.4 s (the recordings' frame) up to 12 (4.8 s);
  /// longer horizons share the last bucket.
  static constexpr int kBuckets = 12;
  static constexpr double kBucketS = 0.4;
  /// rate: step of log q per update (a miss raises q by rate·coverage, a
  /// hit lowers it by rate·(1 − coverage)).
  explicit ForecastCalibration(double coverage = 0.9, double rate = 0.05);
  /// The factor on σ(τ) for `kind` at horizon tau_s.
  double factor(HypothesisKind kind, double tau_s) const;
  /// One true position `error_m` from where `kind` put it, tau_s ahead;
  /// `sigma_m` is the σ(τ) the radius was made of.
  void update(HypothesisKind kind, double tau_s, double error_m, double sigma_m);
  double coverage() const { return coverage_; }

 private:
  double coverage_, rate_;
  std::array<std::array<double, kBuckets>, kHypothesisKinds> log_q_{};
};

class FlowMap;

/// Forecasts a person from its observed positions (newest last, times
/// strictly increasing). Only what is observed is used, and the map of
/// dynamics and the calibration when given.
///
/// Weights: every hypothesis forecasts the person's newest backtest_s of
/// observations from the ones before; its weight is its prior times the
/// Gaussian likelihood of those observations (σ(τ) per step), normalised
/// over the hypotheses (a Bayesian update over the recent observations).
/// The K most probable are kept and renormalised.
class PersonForecaster {
 public:
  explicit PersonForecaster(ForecastConfig config = {}) : c_(config) {}

  /// Fills `out` (reusing its storage) with at most max_hypotheses
  /// hypotheses of `steps` + 1 positions each, step_s apart, from the newest
  /// observation on, each with its uncertainty radii. With a single
  /// observation every hypothesis stands.
  /// Precondition: positions.size() == times_s.size() ≥ 1, steps ≥ 0, step_s > 0.
  void forecast(std::span<const Vec2> positions, std::span<const double> times_s, int steps,
                double step_s, PersonForecast& out) const;
  /// One hypothesis alone (scoring a kind that may not be among the K).
  void hypothesis(HypothesisKind kind, std::span<const Vec2> positions,
                  std::span<const double> times_s, int steps, double step_s,
                  std::vector<Vec2>& out) const;

  /// The map of dynamics the flow hypothesis follows (not owned; nullptr:
  /// no flow hypothesis). The map may change between calls.
  void set_flow_map(const FlowMap* map) { flow_ = map; }
  /// The calibration of the uncertainty radii (not owned; nullptr: the
  /// Gaussian's own 90 % radius, 2.15·σ(τ)).
  void set_calibration(const ForecastCalibration* calibration) { calibration_ = calibration; }

  const ForecastConfig& config() const { return c_; }
  /// σ(τ) of config() for a person walking at speed_m_s.
  double sigma(double tau_s, double speed_m_s) const {
    return c_.sigma0_m + (c_.sigma_rate_m_s + c_.sigma_speed_share * speed_m_s) * tau_s;
  }

 private:
  static constexpr int kBacktestSteps = 2;
  static constexpr int kBacktestFolds = 3;
  struct Motion {
    Vec2 v = Vec2::Zero();
    double turn_rate = 0.0;
  };
  std::size_t velocity_points(std::span<const Vec2> p, std::span<const double> t) const;
  Motion motion(std::span<const Vec2> p, std::span<const double> t) const;
  // Positions 0..steps of `kind` from p0 (out resized to steps + 1).
  void rollout(HypothesisKind kind, const Vec2& p0, const Motion& m, int steps, double step_s,
               std::vector<Vec2>& out) const;

  ForecastConfig c_;
  const FlowMap* flow_ = nullptr;
  const ForecastCalibration* calibration_ = nullptr;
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
