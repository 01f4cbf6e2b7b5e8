#include "strata/control/person_prediction.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace strata {

PersonTracker::PersonTracker(const PredictionConfig& config, double measurement_noise_m,
                             double radius_m)
    : config_(config), sigma_m_(measurement_noise_m), radius_m_(radius_m) {
  if (!(measurement_noise_m > 0.0) || !std::isfinite(measurement_noise_m)) {
    throw std::invalid_argument("measurement noise must be positive");
  }
}

bool PersonTracker::update(const Vec2& z, double dt_s) {
  if (!z.allFinite()) return false;
  const double r = sigma_m_ * sigma_m_;
  if (!initialised_) {
    state_ << z, 0.0, 0.0;
    cov_.setZero();
    cov_.diagonal() << r, r, 1.0, 1.0;  // walking speed unknown: ~1 m/s std-dev
    initialised_ = true;
    window_count_ = 0;
    window_head_ = 0;
  } else {
    if (!std::isfinite(dt_s) || dt_s <= 0.0) return false;
    Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
    f(0, 2) = f(1, 3) = dt_s;
    const double q = config_.acceleration_noise_m_s2 * config_.acceleration_noise_m_s2;
    const double d3 = dt_s * dt_s * dt_s / 3.0, d2 = dt_s * dt_s / 2.0;
    Eigen::Matrix4d qm = Eigen::Matrix4d::Zero();
    qm(0, 0) = qm(1, 1) = q * d3;
    qm(0, 2) = qm(2, 0) = qm(1, 3) = qm(3, 1) = q * d2;
    qm(2, 2) = qm(3, 3) = q * dt_s;
    state_ = f * state_;
    cov_ = f * cov_ * f.transpose() + qm;
    const Vec2 nu = z - state_.head<2>();
    const Eigen::Matrix2d s = cov_.topLeftCorner<2, 2>() + r * Eigen::Matrix2d::Identity();
    const Eigen::Matrix2d s_inv = s.inverse();
    const double nis = nu.dot(s_inv * nu);
    if (nis > config_.innovation_gate) {
      ++outliers_;
    } else {
      outliers_ = 0;
      const Eigen::Matrix<double, 4, 2> k = cov_.leftCols<2>() * s_inv;
      state_ += k * nu;
      cov_ = (Eigen::Matrix4d::Identity() - k * Eigen::Matrix<double, 2, 4>::Identity()) * cov_;
      cov_ = 0.5 * (cov_ + cov_.transpose()).eval();
    }
  }
  window_[static_cast<std::size_t>(window_head_)] = z;
  window_dt_[static_cast<std::size_t>(window_head_)] = dt_s;
  window_head_ = (window_head_ + 1) % kWindow;
  window_count_ = std::min(window_count_ + 1, kWindow);
  if (outliers_ >= config_.reset_after_outliers) refit();
  return true;
}

void PersonTracker::refit() {
  // Least-squares line through the outlier measurements (the new behaviour)
  // and the last inlier before them: position and velocity at the newest one.
  const int n = std::min(outliers_ + 1, window_count_);
  double t = 0.0, st = 0.0, stt = 0.0;
  Vec2 sz = Vec2::Zero(), stz = Vec2::Zero();
  for (int i = 0; i < n; ++i) {
    const int idx = ((window_head_ - 1 - i) % kWindow + kWindow) % kWindow;
    const Vec2& z = window_[static_cast<std::size_t>(idx)];
    st += t;
    stt += t * t;
    sz += z;
    stz += t * z;
    t -= window_dt_[static_cast<std::size_t>(idx)];  // times go back from 0
  }
  const double denom = n * stt - st * st;
  Vec2 vel = Vec2::Zero();
  Vec2 pos = window_[static_cast<std::size_t>((window_head_ - 1 + kWindow) % kWindow)];
  if (n >= 2 && std::abs(denom) > 1e-12) {
    vel = (n * stz - st * sz) / denom;
    pos = (sz - vel * st) / n;
  }
  const double r = sigma_m_ * sigma_m_;
  state_ << pos, vel;
  cov_.setZero();
  cov_.diagonal() << r, r, 4.0 * r / std::max(1e-6, stt - st * st / n) + 0.05,
      4.0 * r / std::max(1e-6, stt - st * st / n) + 0.05;
  outliers_ = 0;
  ++refits_;
}

void PersonTracker::predict(int horizon, double dt_s, PersonForecast& out) const {
  out.radius_m = radius_m_;
  out.positions.resize(static_cast<std::size_t>(std::max(horizon, 0)) + 1);
  for (int j = 0; j <= horizon; ++j) {
    out.positions[static_cast<std::size_t>(j)] = state_.head<2>() + (j * dt_s) * state_.tail<2>();
  }
}

PersonForecast PersonTracker::predict(int horizon, double dt_s) const {
  PersonForecast f;
  predict(horizon, dt_s, f);
  return f;
}

}  // namespace strata
