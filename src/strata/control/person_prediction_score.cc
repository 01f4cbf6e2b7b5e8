#include "strata/control/person_prediction_score.h"

#include <algorithm>
#include <ctime>
#include <vector>

#include "strata/core/cpu_time.h"
#include "strata/core/error.h"
#include "strata/core/rng.h"

namespace strata {
namespace {

struct Accumulator {
  double ade = 0.0, fde = 0.0;
  void add(std::span<const Vec2> predicted, std::span<const Vec2> truth) {
    double sum = 0.0;
    for (std::size_t j = 0; j < truth.size(); ++j) sum += (predicted[j] - truth[j]).norm();
    ade += sum / static_cast<double>(truth.size());
    fde += (predicted.back() - truth.back()).norm();
  }
  DisplacementError mean(int n) const {
    return n > 0 ? DisplacementError{ade / n, fde / n} : DisplacementError{};
  }
};

}  // namespace

ForecastScore score_forecasts(const PedestrianTracks& tracks, const ForecastProtocol& protocol,
                              const PersonForecaster& base, FlowMap* learned) {
  if (protocol.obs < 2) throw InputError({}, "--obs", "must be at least 2 frames");
  if (protocol.pred < 1) throw InputError({}, "--pred", "must be at least 1 frame");
  const std::size_t obs = static_cast<std::size_t>(protocol.obs);
  const std::size_t pred = static_cast<std::size_t>(protocol.pred);
  const std::size_t len = obs + pred;
  const double dt = tracks.frame_s;
  ForecastScore score;
  score.file = tracks.source;
  score.k = base.config().max_hypotheses;
  score.has_flow = protocol.flow_map;

  // The windows in order of their first frame, so that the map and the
  // calibration only ever hold what happened before a window's start.
  struct Window {
    int frame;
    std::size_t track, start;
  };
  std::vector<Window> windows;
  for (std::size_t ti = 0; ti < tracks.tracks.size(); ++ti) {
    const PedestrianTrack& t = tracks.tracks[ti];
    for (std::size_t s = 0; s + len <= t.frames.size(); ++s) {
      // Present in all frames: no gap inside the window.
      if (t.frames[s + len - 1] - t.frames[s] != static_cast<int>(len - 1)) continue;
      if (t.frames[s] < protocol.first_frame || t.frames[s] > protocol.last_frame) continue;
      windows.push_back({t.frames[s], ti, s});
    }
  }
  std::stable_sort(windows.begin(), windows.end(),
                   [](const Window& x, const Window& y) { return x.frame < y.frame; });
  // Every track step (two consecutive frames), by the frame it ends in.
  struct Step {
    int frame;
    Vec2 mid, velocity;
  };
  std::vector<Step> steps;
  if (protocol.flow_map) {
    for (const PedestrianTrack& t : tracks.tracks) {
      for (std::size_t i = 1; i < t.frames.size(); ++i) {
        if (t.frames[i] - t.frames[i - 1] != 1) continue;
        steps.push_back({t.frames[i], 0.5 * (t.positions[i] + t.positions[i - 1]),
                         (t.positions[i] - t.positions[i - 1]) / dt});
      }
    }
    std::stable_sort(steps.begin(), steps.end(),
                     [](const Step& x, const Step& y) { return x.frame < y.frame; });
  }
  FlowMap map(protocol.flow_cell_m);
  ForecastCalibration calibration;
  PersonForecaster forecaster = base;
  forecaster.set_flow_map(protocol.flow_map ? &map : nullptr);
  forecaster.set_calibration(&calibration);
  std::size_t next_step = 0;
  int map_frame = tracks.first_frame;

  // Horizons of the calibration report, as predicted-frame indices.
  std::vector<std::size_t> report_at;
  for (const double h : {1.2, 2.4, 4.8}) {
    const long j = std::lround(h / dt);
    if (j >= 1 && static_cast<std::size_t>(j) <= pred) {
      report_at.push_back(static_cast<std::size_t>(j));
      score.calibration.push_back({h, 0.0, 0.0});
    }
  }
  // Forecasts waiting for their truth to be "known" (the window's last frame).
  struct Pending {
    int known_frame;
    HypothesisKind kind;
    std::vector<double> error_m;
    std::vector<double> sigma_m;  ///< the σ(τ) its radii were made of
  };
  std::vector<Pending> pending;
  std::size_t first_pending = 0;

  Accumulator cv, ml, best, fl;
  std::vector<double> times(obs);
  for (std::size_t i = 0; i < obs; ++i) times[i] = static_cast<double>(i) * dt;
  std::vector<Vec2> cv_pred(pred), flow_pred;
  PersonForecast f;
  Rng noise(protocol.noise_seed);
  std::vector<Vec2> noisy;
  // The time per forecast is taken over a separate pass of up to
  // kTimedWindows windows in one timed block: a clock read per call would
  // cost as much as the forecast.
  constexpr std::size_t kTimedWindows = 4096;
  std::vector<std::vector<Vec2>> timed;
  for (const Window& w : windows) {
    // What is known before the window's first frame.
    while (next_step < steps.size() && steps[next_step].frame < w.frame) {
      map.observe(steps[next_step].mid, steps[next_step].velocity, dt);
      ++next_step;
    }
    if (w.frame > map_frame) {
      map.add_observed_time((w.frame - map_frame) * dt);
      map_frame = w.frame;
    }
    while (first_pending < pending.size() && pending[first_pending].known_frame < w.frame) {
      const Pending& p = pending[first_pending++];
      for (std::size_t j = 0; j < pred; ++j) {
        const double tau = static_cast<double>(j + 1) * dt;
        calibration.update(p.kind, tau, p.error_m[j], p.sigma_m[j]);
      }
    }

    const PedestrianTrack& t = tracks.tracks[w.track];
    const std::size_t s = w.start;
    std::span<const Vec2> seen(t.positions.data() + s, obs);
    if (protocol.observation_noise_m > 0.0) {
      noisy.assign(seen.begin(), seen.end());
      for (Vec2& q : noisy) {
        q += Vec2(noise.normal(0.0, protocol.observation_noise_m),
                  noise.normal(0.0, protocol.observation_noise_m));
      }
      seen = noisy;
    }
    const std::span<const Vec2> truth(t.positions.data() + s + obs, pred);
    const Vec2 last = seen[obs - 1];
    const Vec2 step = seen[obs - 1] - seen[obs - 2];
    for (std::size_t j = 0; j < pred; ++j) cv_pred[j] = last + static_cast<double>(j + 1) * step;
    cv.add(cv_pred, truth);
    if (protocol.flow_map) {
      forecaster.hypothesis(HypothesisKind::kFlow, seen, times, protocol.pred, dt, flow_pred);
      fl.add(std::span<const Vec2>(flow_pred.data() + 1, pred), truth);
    }

    forecaster.forecast(seen, times, protocol.pred, dt, f);
    if (timed.size() < kTimedWindows) timed.emplace_back(seen.begin(), seen.end());

    double min_ade = 1e300, min_fde = 1e300;
    for (std::size_t h = 0; h < f.hypotheses.size(); ++h) {
      const std::span<const Vec2> p(f.hypotheses[h].positions.data() + 1, pred);
      Accumulator one;
      one.add(p, truth);
      if (h == 0) ml.add(p, truth);
      min_ade = std::min(min_ade, one.ade);
      min_fde = std::min(min_fde, one.fde);
    }
    const ForecastHypothesis& top = f.most_likely();
    Pending p{t.frames[s + len - 1], top.kind, std::vector<double>(pred),
              std::vector<double>(pred)};
    for (std::size_t j = 0; j < pred; ++j) {
      p.error_m[j] = (top.positions[j + 1] - truth[j]).norm();
      p.sigma_m[j] =
          top.uncertainty_m[j + 1] / calibration.factor(top.kind, static_cast<double>(j + 1) * dt);
    }
    for (std::size_t r = 0; r < report_at.size(); ++r) {
      const std::size_t j = report_at[r];
      score.calibration[r].coverage += p.error_m[j - 1] <= top.uncertainty_m[j] ? 1.0 : 0.0;
      score.calibration[r].radius_m += top.uncertainty_m[j];
    }
    // Kept in order of the frame their truth is known in (windows of one
    // length: the order of their start).
    pending.push_back(std::move(p));
    best.ade += min_ade;
    best.fde += min_fde;
    ++score.windows;
  }
  score.cv = cv.mean(score.windows);
  score.most_likely = ml.mean(score.windows);
  score.best_of_k = best.mean(score.windows);
  score.flow = fl.mean(score.windows);
  for (CalibrationPoint& c : score.calibration) {
    if (score.windows > 0) {
      c.coverage /= score.windows;
      c.radius_m /= score.windows;
    }
  }
  // The map of the whole recording: for the timed pass and the caller.
  while (next_step < steps.size()) {
    map.observe(steps[next_step].mid, steps[next_step].velocity, dt);
    ++next_step;
  }
  if (tracks.last_frame > map_frame) map.add_observed_time((tracks.last_frame - map_frame) * dt);
  if (!timed.empty()) {
    const double t0 = thread_cpu_us();
    for (const std::vector<Vec2>& seen : timed)
      forecaster.forecast(seen, times, protocol.pred, dt, f);
    score.us_per_person = (thread_cpu_us() - t0) / static_cast<double>(timed.size());
  }
  if (learned != nullptr) *learned = map;
  return score;
}

ForecastScore total_score(std::span<const ForecastScore> scenes) {
  ForecastScore t;
  double us = 0.0;
  auto add = [](DisplacementError& into, const DisplacementError& e, int n) {
    into.ade_m += e.ade_m * n;
    into.fde_m += e.fde_m * n;
  };
  for (const ForecastScore& s : scenes) {
    t.windows += s.windows;
    t.k = std::max(t.k, s.k);
    add(t.cv, s.cv, s.windows);
    add(t.most_likely, s.most_likely, s.windows);
    add(t.best_of_k, s.best_of_k, s.windows);
    add(t.flow, s.flow, s.windows);
    t.has_flow = t.has_flow || s.has_flow;
    if (t.calibration.empty()) {
      t.calibration = s.calibration;
      for (CalibrationPoint& c : t.calibration) c.coverage = c.radius_m = 0.0;
    }
    for (std::size_t i = 0; i < std::min(t.calibration.size(), s.calibration.size()); ++i) {
      t.calibration[i].coverage += s.calibration[i].coverage * s.windows;
      t.calibration[i].radius_m += s.calibration[i].radius_m * s.windows;
    }
    us += s.us_per_person * s.windows;
  }
  if (t.windows > 0) {
    for (DisplacementError* e : {&t.cv, &t.most_likely, &t.best_of_k, &t.flow}) {
      e->ade_m /= t.windows;
      e->fde_m /= t.windows;
    }
    for (CalibrationPoint& c : t.calibration) {
      c.coverage /= t.windows;
      c.radius_m /= t.windows;
    }
    t.us_per_person = us / t.windows;
  }
  return t;
}

}  // namespace strata
