#include "strata/control/person_prediction_score.h"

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
                              const PersonForecaster& forecaster) {
  if (protocol.obs < 2) throw InputError({}, "--obs", "must be at least 2 frames");
  if (protocol.pred < 1) throw InputError({}, "--pred", "must be at least 1 frame");
  const std::size_t obs = static_cast<std::size_t>(protocol.obs);
  const std::size_t pred = static_cast<std::size_t>(protocol.pred);
  const std::size_t len = obs + pred;
  const double dt = tracks.frame_s;
  ForecastScore score;
  score.file = tracks.source;
  score.k = forecaster.config().max_hypotheses;
  Accumulator cv, ml, best;
  std::vector<double> times(obs);
  for (std::size_t i = 0; i < obs; ++i) times[i] = static_cast<double>(i) * dt;
  std::vector<Vec2> cv_pred(pred);
  PersonForecast f;
  Rng noise(protocol.noise_seed);
  std::vector<Vec2> noisy;
  // The time per forecast is taken over a separate pass of up to
  // kTimedWindows windows in one timed block: a clock read per call would
  // cost as much as the forecast.
  constexpr std::size_t kTimedWindows = 4096;
  std::vector<std::vector<Vec2>> timed;
  for (const PedestrianTrack& t : tracks.tracks) {
    for (std::size_t s = 0; s + len <= t.frames.size(); ++s) {
      // Present in all frames: no gap inside the window.
      if (t.frames[s + len - 1] - t.frames[s] != static_cast<int>(len - 1)) continue;
      if (t.frames[s] < protocol.first_frame || t.frames[s] > protocol.last_frame) continue;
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
      best.ade += min_ade;
      best.fde += min_fde;
      ++score.windows;
    }
  }
  score.cv = cv.mean(score.windows);
  score.most_likely = ml.mean(score.windows);
  score.best_of_k = best.mean(score.windows);
  if (!timed.empty()) {
    const double t0 = thread_cpu_us();
    for (const std::vector<Vec2>& seen : timed)
      forecaster.forecast(seen, times, protocol.pred, dt, f);
    score.us_per_person = (thread_cpu_us() - t0) / static_cast<double>(timed.size());
  }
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
    us += s.us_per_person * s.windows;
  }
  if (t.windows > 0) {
    for (DisplacementError* e : {&t.cv, &t.most_likely, &t.best_of_k}) {
      e->ade_m /= t.windows;
      e->fde_m /= t.windows;
    }
    t.us_per_person = us / t.windows;
  }
  return t;
}

}  // namespace strata
