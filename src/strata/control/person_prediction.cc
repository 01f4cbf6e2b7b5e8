#include "strata/control/person_prediction.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "strata/control/flow_map.h"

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

void PersonTracker::predict(int horizon, double dt_s, PredictedDisc& out) const {
  out.radius_m = radius_m_;
  out.positions.resize(static_cast<std::size_t>(std::max(horizon, 0)) + 1);
  for (int j = 0; j <= horizon; ++j) {
    out.positions[static_cast<std::size_t>(j)] = state_.head<2>() + (j * dt_s) * state_.tail<2>();
  }
}

PredictedDisc PersonTracker::predict(int horizon, double dt_s) const {
  PredictedDisc f;
  predict(horizon, dt_s, f);
  return f;
}

}  // namespace strata

namespace strata {

namespace {

// A heading is only read from a walk: at 0.2 m/s a 0.4 s frame moves 8 cm,
// well above the few centimetres of annotation or measurement noise.
constexpr double kHeadingSpeed = 0.2;

// Least-squares slope of positions over times for indices [first, n).
Vec2 ls_velocity(std::span<const Vec2> p, std::span<const double> t, std::size_t first) {
  const std::size_t n = p.size();
  const double m = static_cast<double>(n - first);
  double tm = 0.0;
  Vec2 pm = Vec2::Zero();
  for (std::size_t i = first; i < n; ++i) {
    tm += t[i];
    pm += p[i];
  }
  tm /= m;
  pm /= m;
  double stt = 0.0;
  Vec2 stp = Vec2::Zero();
  for (std::size_t i = first; i < n; ++i) {
    stt += (t[i] - tm) * (t[i] - tm);
    stp += (t[i] - tm) * (p[i] - pm);
  }
  return stt > 1e-12 ? Vec2(stp / stt) : Vec2(Vec2::Zero());
}

// First index of the newest `window_s` (at least two observations).
std::size_t window_start(std::span<const double> t, std::size_t end, double window_s) {
  std::size_t first = end - 1;
  while (first > 0 && t[end - 1] - t[first - 1] <= window_s + 1e-9) --first;
  return std::min(first, end >= 2 ? end - 2 : 0);
}

}  // namespace

// How many of the newest observations the velocity is fitted to, chosen by
// how well each choice would have forecast the person's own last few
// observations from the ones before (smooth tracks want the newest step
// alone, jittery ones an average: identification, SPEC §1.3).
std::size_t PersonForecaster::velocity_points(std::span<const Vec2> p,
                                              std::span<const double> t) const {
  const int n = static_cast<int>(p.size());
  const int most = std::min(c_.velocity_points_max, n - 2);
  if (most <= 2) return static_cast<std::size_t>(std::min(n, 2));
  int best_m = 2;
  double best = 1e300;
  for (int m = 2; m <= most; ++m) {
    double err = 0.0;
    int folds = 0;
    // Fits ending at e, scored on the next kBacktestSteps observations.
    for (int fold = 0; fold < kBacktestFolds; ++fold) {
      const int e = n - 2 - fold;
      if (e - m + 1 < 0) break;
      const std::size_t ue = static_cast<std::size_t>(e);
      const Vec2 v =
          ls_velocity(p.first(ue + 1), t.first(ue + 1), ue + 1 - static_cast<std::size_t>(m));
      for (int j = e + 1; j < n && j <= e + kBacktestSteps; ++j) {
        const std::size_t uj = static_cast<std::size_t>(j);
        err += (p[ue] + (t[uj] - t[ue]) * v - p[uj]).squaredNorm();
      }
      ++folds;
    }
    if (folds == 0) break;
    err /= folds;
    // A longer fit must do clearly better than the newest step alone: on a
    // smooth track it only adds lag.
    if (err < (m == 2 ? 1.0 : c_.longer_fit_gain) * best) {
      best = err;
      best_m = m;
    }
  }
  return static_cast<std::size_t>(best_m);
}

namespace {

Vec2 rotate(const Vec2& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

}  // namespace

PersonForecaster::Motion PersonForecaster::motion(std::span<const Vec2> positions,
                                                  std::span<const double> times_s) const {
  Motion m;
  const std::size_t n = positions.size();
  if (n < 2) return m;
  const std::size_t first = n - velocity_points(positions, times_s);
  m.v = ls_velocity(positions, times_s, first);
  // The turn seen: heading of the newest window against the window before.
  if (first >= 1) {
    const std::size_t end0 = first + 1;  // the windows share one observation
    const std::size_t first0 = window_start(times_s, end0, c_.velocity_window_s);
    const Vec2 v0 = ls_velocity(positions.first(end0), times_s.first(end0), first0);
    const double dt =
        0.5 * ((times_s[n - 1] + times_s[first]) - (times_s[end0 - 1] + times_s[first0]));
    if (dt > 1e-9 && v0.norm() >= kHeadingSpeed && m.v.norm() >= kHeadingSpeed) {
      const double a = std::atan2(v0.x() * m.v.y() - v0.y() * m.v.x(), v0.dot(m.v));
      m.turn_rate = std::clamp(a / dt, -c_.max_turn_rate_rad_s, c_.max_turn_rate_rad_s);
    }
  }
  return m;
}

void PersonForecaster::rollout(HypothesisKind kind, const Vec2& p0, const Motion& m, int steps,
                               double step_s, std::vector<Vec2>& out) const {
  const std::size_t np = static_cast<std::size_t>(std::max(steps, 0)) + 1;
  out.resize(np);
  out[0] = p0;
  const Vec2& v = m.v;
  const double speed = v.norm();
  const double fade = c_.speed_fade_s;
  // ∫ e^{−s/fade} ds over [0, τ]: the distance at a fading speed.
  auto reach = [&](double tau) {
    return std::isfinite(fade) ? fade * (1.0 - std::exp(-tau / fade)) : tau;
  };
  switch (kind) {
    case HypothesisKind::kStop:
      for (std::size_t j = 1; j < np; ++j) out[j] = p0;
      break;
    case HypothesisKind::kConstantVelocity:
    case HypothesisKind::kVeerLeft:
    case HypothesisKind::kVeerRight: {
      const double a = kind == HypothesisKind::kVeerLeft    ? c_.veer_rad
                       : kind == HypothesisKind::kVeerRight ? -c_.veer_rad
                                                            : 0.0;
      const Vec2 u = a == 0.0 ? v : rotate(v, a);
      for (std::size_t j = 1; j < np; ++j) out[j] = p0 + reach(static_cast<double>(j) * step_s) * u;
      break;
    }
    case HypothesisKind::kSlowDown: {
      const double stop_s = speed / std::max(c_.slow_down_m_s2, 1e-9);
      const Vec2 dir = v / std::max(speed, 1e-12);
      for (std::size_t j = 1; j < np; ++j) {
        const double tau = std::min(static_cast<double>(j) * step_s, stop_s);
        out[j] = p0 + (speed * tau - 0.5 * c_.slow_down_m_s2 * tau * tau) * dir;
      }
      break;
    }
    case HypothesisKind::kAlongWay: {
      // Heading θ(τ) = θ0 + ω0·T(1 − e^{−τ/T}); positions by the midpoint rule.
      const double th0 = std::atan2(v.y(), v.x());
      const double tf = std::max(c_.turn_fade_s, 1e-9);
      Vec2 at = p0;
      double prev_angle = 0.0;
      for (std::size_t j = 1; j < np; ++j) {
        const double tau = static_cast<double>(j) * step_s;
        const double angle = m.turn_rate * tf * (1.0 - std::exp(-tau / tf));
        const double mid = th0 + 0.5 * (angle + prev_angle);
        at += (speed * step_s) * Vec2(std::cos(mid), std::sin(mid));
        out[j] = at;
        prev_angle = angle;
      }
      break;
    }
    case HypothesisKind::kFlow: {
      // CLiFF-guided (after Zhu et al. 2023): each step the heading is blended
      // with the map's direction that agrees with it, at the point the step
      // crosses, in proportion to the evidence there; the speed is the
      // person's own (fading as the most likely hypothesis' does).
      Vec2 h = speed > 1e-12 ? Vec2(v / speed) : Vec2(Vec2::Zero());
      const double pull = 1.0 - std::exp(-step_s / std::max(c_.flow_align_s, 1e-9));
      // A heading that follows the map's with a lag of flow_align_s reads
      // the map that far ahead: in a bend of the lane it turns where the
      // lane does rather than a lag later.
      const double ahead = speed * c_.flow_align_s;
      Vec2 at = p0;
      double done = 0.0;
      // The map is read at most every kGuideEveryS of forecast time (a
      // walker covers half a 1 m cell in it); finer steps blend towards the
      // direction read last.
      constexpr double kGuideEveryS = 0.35;
      FlowGuide g;
      double since = kGuideEveryS;
      for (std::size_t j = 1; j < np; ++j) {
        const double to = speed * reach(static_cast<double>(j) * step_s);
        const double ds = to - done;
        done = to;
        if (flow_ != nullptr && speed >= kHeadingSpeed) {
          if (since >= kGuideEveryS - 1e-9) {
            g = flow_->guide(at + (0.5 * ds + ahead) * h, h);
            since = 0.0;
          }
          since += step_s;
          if (g.evidence > 0.0) {
            const double a = pull * g.evidence / (g.evidence + c_.flow_evidence);
            const Vec2 blended = (1.0 - a) * h + a * g.direction;
            const double len = blended.norm();
            if (len > 1e-9) h = blended / len;
          }
        }
        at += ds * h;
        out[j] = at;
      }
      break;
    }
  }
}

void PersonForecaster::hypothesis(HypothesisKind kind, std::span<const Vec2> positions,
                                  std::span<const double> times_s, int steps, double step_s,
                                  std::vector<Vec2>& out) const {
  rollout(kind, positions.back(), motion(positions, times_s), steps, step_s, out);
}

void PersonForecaster::forecast(std::span<const Vec2> positions, std::span<const double> times_s,
                                int steps, double step_s, PersonForecast& out) const {
  const std::size_t n = positions.size();
  const Vec2 p0 = positions[n - 1];
  out.t0_s = times_s[n - 1];
  out.step_s = step_s;

  const Motion m = motion(positions, times_s);
  const double speed = m.v.norm();
  const bool standing = speed < c_.standing_speed_m_s;
  const bool flow = flow_ != nullptr && !flow_->empty() && !standing;

  struct Spec {
    HypothesisKind kind;
    double log_weight;
  };
  std::array<Spec, kHypothesisKinds> spec{};
  std::size_t k = 0;
  auto add = [&](HypothesisKind kind, double prior) {
    if (prior > 0.0) spec[k++] = {kind, std::log(prior)};
  };
  if (standing) {
    add(HypothesisKind::kStop, c_.weight_stop_standing);
    add(HypothesisKind::kConstantVelocity, 1.0 - c_.weight_stop_standing);
  } else {
    add(HypothesisKind::kConstantVelocity, c_.weight_cv);
    if (flow) add(HypothesisKind::kFlow, c_.weight_flow);
    add(HypothesisKind::kAlongWay, c_.weight_along_way);
    add(HypothesisKind::kVeerLeft, c_.weight_veer);
    add(HypothesisKind::kVeerRight, c_.weight_veer);
    add(HypothesisKind::kSlowDown, c_.weight_slow_down);
    add(HypothesisKind::kStop, c_.weight_stop);
  }
  if (k == 0) add(HypothesisKind::kConstantVelocity, 1.0);

  // The backtest: forecast the newest backtest_s from the observations
  // before it (at least three to fit a velocity on), score it with the
  // Gaussian likelihood. Observations are taken as evenly spaced over it.
  if (n >= 4) {
    std::size_t cut = n - 2;
    while (cut > 2 && times_s[n - 1] - times_s[cut] < c_.backtest_s - 1e-9) --cut;
    const int bsteps = static_cast<int>(n - 1 - cut);
    const double bstep = (times_s[n - 1] - times_s[cut]) / bsteps;
    if (bstep > 0.0) {
      const Motion mb = motion(positions.first(cut + 1), times_s.first(cut + 1));
      thread_local std::vector<Vec2> back;
      for (std::size_t i = 0; i < k; ++i) {
        rollout(spec[i].kind, positions[cut], mb, bsteps, bstep, back);
        double ll = 0.0;
        for (int j = 1; j <= bsteps; ++j) {
          const double s = sigma(j * bstep, mb.v.norm());
          ll -= (back[static_cast<std::size_t>(j)] - positions[cut + static_cast<std::size_t>(j)])
                    .squaredNorm() /
                (2.0 * s * s);
        }
        spec[i].log_weight += ll;
      }
    }
  }
  std::stable_sort(spec.begin(), spec.begin() + static_cast<std::ptrdiff_t>(k),
                   [](const Spec& a, const Spec& b) { return a.log_weight > b.log_weight; });
  k = std::min<std::size_t>(k, static_cast<std::size_t>(std::max(c_.max_hypotheses, 1)));
  const double top = spec[0].log_weight;
  double total = 0.0;
  for (std::size_t i = 0; i < k; ++i) total += std::exp(spec[i].log_weight - top);

  out.hypotheses.resize(k);
  for (std::size_t i = 0; i < k; ++i) {
    ForecastHypothesis& h = out.hypotheses[i];
    h.kind = spec[i].kind;
    h.weight = std::exp(spec[i].log_weight - top) / total;
    rollout(h.kind, p0, m, steps, step_s, h.positions);
    h.uncertainty_m.resize(h.positions.size());
    for (std::size_t j = 0; j < h.positions.size(); ++j) {
      const double tau = static_cast<double>(j) * step_s;
      // 2.146 = √(−2 ln 0.1): the 90 % radius of an isotropic 2-D Gaussian.
      const double q = calibration_ != nullptr ? calibration_->factor(h.kind, tau) : 2.146;
      h.uncertainty_m[j] = q * sigma(tau, speed);
    }
  }
}

ForecastCalibration::ForecastCalibration(double coverage, double rate)
    : coverage_(coverage), rate_(rate) {
  if (!(coverage > 0.0 && coverage < 1.0) || !(rate > 0.0) || !std::isfinite(rate)) {
    throw std::invalid_argument("calibration coverage must be in (0, 1) and its rate positive");
  }
  // Start from the Gaussian's own radius at that coverage: √(−2 ln(1 − p)).
  const double q0 = std::log(std::sqrt(-2.0 * std::log(1.0 - coverage)));
  for (auto& row : log_q_) row.fill(q0);
}

namespace {
int bucket_of(double tau_s) {
  const int b = static_cast<int>(std::lround(tau_s / ForecastCalibration::kBucketS)) - 1;
  return std::clamp(b, 0, ForecastCalibration::kBuckets - 1);
}
}  // namespace

double ForecastCalibration::factor(HypothesisKind kind, double tau_s) const {
  return std::exp(
      log_q_[static_cast<std::size_t>(kind)][static_cast<std::size_t>(bucket_of(tau_s))]);
}

void ForecastCalibration::update(HypothesisKind kind, double tau_s, double error_m,
                                 double sigma_m) {
  if (!std::isfinite(error_m) || !(sigma_m > 0.0)) return;
  double& lq = log_q_[static_cast<std::size_t>(kind)][static_cast<std::size_t>(bucket_of(tau_s))];
  const bool missed = error_m > std::exp(lq) * sigma_m;
  lq += rate_ * ((missed ? 1.0 : 0.0) - (1.0 - coverage_));
}

}  // namespace strata
