#include "strata/executive/faults.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "strata/core/rng.h"
#include "strata/executive/run_trace.h"

namespace strata {
namespace {

// Ticks are t_k = k·Δt computed from k; a fault time written in decimals
// (20.3) is met by the tick that prints as it.
constexpr double kTimeEps = 1e-9;

}  // namespace

FaultSpec draw_random_fault(std::uint64_t seed) {
  Rng rng = Rng(seed).derive(kFaultDrawStream);
  const auto kind = static_cast<FaultKind>(rng.uniform_index(5));
  FaultSpec f{.kind = kind, .at_s = rng.uniform(5.0, 60.0)};
  // Tenths of a second, so that the compact form in the campaign's rows is short.
  f.at_s = std::round(f.at_s * 10.0) / 10.0;
  // Sizes in hundredths, for the same reason.
  const auto size = [&rng](double lo, double hi) {
    return std::round(rng.uniform(lo, hi) * 100.0) / 100.0;
  };
  switch (kind) {
    case FaultKind::kSensorDropout:
      f.duration_s = size(1.0, 5.0);
      break;
    case FaultKind::kPersonJump:
      f.offset_m = size(0.5, 3.0);
      break;
    case FaultKind::kNanMeasurement:
      break;
    case FaultKind::kSolverTimeout:
      f.duration_s = size(0.5, 3.0);
      break;
    case FaultKind::kSlowTick:
      f.duration_s = size(1.0, 5.0);
      f.factor = static_cast<double>(2 + rng.uniform_index(4));
      break;
  }
  return f;
}

FaultSchedule::FaultSchedule(std::vector<FaultSpec> faults, double dt_s, std::uint64_t seed)
    : dt_s_(dt_s) {
  Rng rng = Rng(seed).derive(kFaultStream);
  for (std::size_t i = 0; i < faults.size(); ++i) {
    faults_.push_back({.spec = faults[i]});
    jump_angle_.push_back(rng.derive(i).uniform(0.0, 2.0 * std::numbers::pi));
  }
  started_.assign(faults_.size(), false);
  ended_.assign(faults_.size(), false);
}

bool FaultSchedule::has(FaultKind kind) const {
  return std::any_of(faults_.begin(), faults_.end(),
                     [kind](const AppliedFault& f) { return f.spec.kind == kind; });
}

double FaultSchedule::end_of(const FaultSpec& f) const {
  // The one-tick kinds last one Δt: exactly the first tick at or after at_s.
  return f.at_s + (f.duration_s > 0.0 ? f.duration_s : dt_s_);
}

int FaultSchedule::active(FaultKind kind, double t_s) const {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i].spec;
    if (f.kind == kind && t_s >= f.at_s - kTimeEps && t_s < end_of(f) - kTimeEps)
      return static_cast<int>(i);
  }
  return -1;
}

void FaultSchedule::advance(double t_s, RunTrace& trace) {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    AppliedFault& a = faults_[i];
    if (!started_[i] && t_s >= a.spec.at_s - kTimeEps) {
      started_[i] = true;
      a.start_s = t_s;
      trace.event(t_s, "fault_start", a.spec.text());
    }
    if (started_[i] && !ended_[i] && t_s >= end_of(a.spec) - kTimeEps) {
      ended_[i] = true;
      a.end_s = t_s;
      trace.event(t_s, "fault_end", a.spec.text());
    }
  }
}

double FaultSchedule::tick_factor(double t_s) const {
  double factor = 1.0;
  for (const AppliedFault& a : faults_) {
    const FaultSpec& f = a.spec;
    if (f.kind == FaultKind::kSlowTick && t_s >= f.at_s - kTimeEps && t_s < end_of(f) - kTimeEps)
      factor = std::max(factor, f.factor);
  }
  return factor;
}

bool FaultSchedule::corrupt(double t_s, Pose2& pose, std::vector<Vec2>& persons,
                            const std::vector<bool>& present) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (dropout(t_s)) {
    for (Vec2& p : persons) p = Vec2(nan, nan);
    return false;
  }
  if (const int j = active(FaultKind::kPersonJump, t_s); j >= 0) {
    std::size_t nearest = persons.size();
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < persons.size(); ++i) {
      if (i < present.size() && !present[i]) continue;
      const double d = (persons[i] - pose.position()).norm();
      if (d < best) {
        best = d;
        nearest = i;
      }
    }
    if (nearest < persons.size()) {
      AppliedFault& a = faults_[static_cast<std::size_t>(j)];
      const double angle = jump_angle_[static_cast<std::size_t>(j)];
      persons[nearest] += a.spec.offset_m * Vec2(std::sin(angle), std::cos(angle));
      a.person = static_cast<int>(nearest);
    }
  }
  if (nan_measurement(t_s)) {
    pose.x = nan;
    for (Vec2& p : persons) p.x() = nan;
  }
  return true;
}

}  // namespace strata
