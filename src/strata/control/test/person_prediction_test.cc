#include "strata/control/person_prediction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "strata/control/flow_map.h"
#include "strata/control/person_prediction_score.h"
#include "strata/core/rng.h"

namespace strata {
namespace {

TEST(PersonTracker, IdentifiesConstantVelocityFromNoisyMeasurements) {
  PersonTracker tr(PredictionConfig{}, 0.02, 0.25);
  Rng rng(3);
  const Vec2 v(0.6, -0.3);
  Vec2 pos(1.0, 2.0);
  for (int k = 0; k < 40; ++k) {
    ASSERT_TRUE(tr.update(pos + Vec2(rng.normal(0, 0.02), rng.normal(0, 0.02)), 0.1));
    pos += 0.1 * v;
  }
  EXPECT_NEAR((tr.velocity() - v).norm(), 0.0, 0.1);
  const PredictedDisc f = tr.predict(10, 0.1);
  ASSERT_EQ(f.positions.size(), 11u);
  EXPECT_NEAR((f.positions[10] - (pos - 0.1 * v + v)).norm(), 0.0, 0.15);
}

TEST(PersonTracker, FollowsAPersonWhoStops) {
  PersonTracker tr(PredictionConfig{}, 0.01, 0.25);
  Vec2 pos(0.0, 0.0);
  for (int k = 0; k < 30; ++k) {
    tr.update(pos, 0.1);
    pos += Vec2(0.1, 0.0);
  }
  for (int k = 0; k < 6; ++k) tr.update(pos, 0.1);
  EXPECT_LT((tr.predict(10, 0.1).positions[10] - pos).norm(), 0.3);
}

// With a confident model (small acceleration noise) the stop fails the
// innovation test and the model is re-fitted instead of slowly corrected.
TEST(PersonTracker, RefitsWhenThePersonStops) {
  PredictionConfig cfg;
  cfg.acceleration_noise_m_s2 = 0.05;
  PersonTracker tr(cfg, 0.01, 0.25);
  Vec2 pos(0.0, 0.0);
  for (int k = 0; k < 30; ++k) {
    tr.update(pos, 0.1);
    pos += Vec2(0.1, 0.0);  // 1 m/s
  }
  const Vec2 stop = pos;
  for (int k = 0; k < 6; ++k) tr.update(stop, 0.1);
  EXPECT_GE(tr.refits(), 1);
  // After re-fitting, the prediction stays near where the person stands.
  const PredictedDisc f = tr.predict(10, 0.1);
  EXPECT_LT((f.positions[10] - stop).norm(), 0.3);
}

TEST(PersonTracker, RejectsNonFiniteMeasurements) {
  PersonTracker tr(PredictionConfig{}, 0.02, 0.25);
  EXPECT_TRUE(tr.update(Vec2(1.0, 1.0), 0.1));
  EXPECT_FALSE(tr.update(Vec2(std::numeric_limits<double>::quiet_NaN(), 1.0), 0.1));
  EXPECT_FALSE(tr.update(Vec2(1.0, 1.0), std::numeric_limits<double>::infinity()));
  EXPECT_EQ(tr.position(), Vec2(1.0, 1.0));
}

// A track sampled every dt_s, newest last.
struct Track {
  std::vector<Vec2> p;
  std::vector<double> t;
};
template <class F>
Track sampled(F at, int n, double dt_s) {
  Track tr;
  for (int i = 0; i < n; ++i) {
    tr.t.push_back(i * dt_s);
    tr.p.push_back(at(i * dt_s));
  }
  return tr;
}

const ForecastHypothesis* find_kind(const PersonForecast& f, HypothesisKind k) {
  for (const ForecastHypothesis& h : f.hypotheses) {
    if (h.kind == k) return &h;
  }
  return nullptr;
}

TEST(PersonForecaster, WeightsAreProbabilitiesMostLikelyFirstAtMostK) {
  const Track tr = sampled([](double t) { return Vec2(1.3 * t, 0.0); }, 8, 0.4);
  PersonForecast f;
  PersonForecaster(ForecastConfig{}).forecast(tr.p, tr.t, 12, 0.4, f);
  ASSERT_FALSE(f.hypotheses.empty());
  EXPECT_LE(static_cast<int>(f.hypotheses.size()), ForecastConfig{}.max_hypotheses);
  double total = 0.0;
  for (std::size_t i = 0; i < f.hypotheses.size(); ++i) {
    total += f.hypotheses[i].weight;
    EXPECT_EQ(f.hypotheses[i].positions.size(), 13u);
    EXPECT_EQ(f.hypotheses[i].positions[0], tr.p.back());
    if (i > 0) {
      EXPECT_LE(f.hypotheses[i].weight, f.hypotheses[i - 1].weight);
    }
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_EQ(f.most_likely().kind, HypothesisKind::kConstantVelocity);
  EXPECT_EQ(f.t0_s, tr.t.back());
  EXPECT_EQ(f.steps(), 12);
  ForecastConfig three;
  three.max_hypotheses = 3;
  PersonForecaster(three).forecast(tr.p, tr.t, 12, 0.4, f);
  EXPECT_EQ(f.hypotheses.size(), 3u);
}

TEST(PersonForecaster, AStraightWalkIsContinuedExactlyWithoutSpeedFade) {
  ForecastConfig c;
  c.speed_fade_s = std::numeric_limits<double>::infinity();
  const Track tr = sampled([](double t) { return Vec2(2.0 + 0.9 * t, -1.0 + 0.5 * t); }, 8, 0.4);
  PersonForecast f;
  PersonForecaster(c).forecast(tr.p, tr.t, 12, 0.4, f);
  for (int j = 0; j <= 12; ++j) {
    const double t = tr.t.back() + j * 0.4;
    EXPECT_NEAR((f.most_likely().positions[static_cast<std::size_t>(j)] -
                 Vec2(2.0 + 0.9 * t, -1.0 + 0.5 * t))
                    .norm(),
                0.0, 1e-9);
  }
  // The stop and slow-down hypotheses are there for a walking person.
  const ForecastHypothesis* stop = find_kind(f, HypothesisKind::kStop);
  ASSERT_NE(stop, nullptr);
  EXPECT_EQ(stop->positions.back(), tr.p.back());
  const ForecastHypothesis* slow = find_kind(f, HypothesisKind::kSlowDown);
  ASSERT_NE(slow, nullptr);
  const double speed = Vec2(0.9, 0.5).norm();
  EXPECT_NEAR((slow->positions.back() - tr.p.back()).norm(),
              speed * speed / (2.0 * c.slow_down_m_s2), 1e-9);
}

// A person walking a circle: the along-way hypothesis (its observed turn)
// ends nearer the truth than the straight one.
TEST(PersonForecaster, TheAlongWayHypothesisFollowsAnObservedTurn) {
  const double r = 3.0, speed = 1.2;
  auto at = [&](double t) {
    return Vec2(r * std::cos(speed * t / r), r * std::sin(speed * t / r));
  };
  const Track tr = sampled(at, 8, 0.4);
  PersonForecast f;
  PersonForecaster(ForecastConfig{}).forecast(tr.p, tr.t, 6, 0.4, f);
  const Vec2 truth = at(tr.t.back() + 6 * 0.4);
  const ForecastHypothesis* way = find_kind(f, HypothesisKind::kAlongWay);
  const ForecastHypothesis* cv = find_kind(f, HypothesisKind::kConstantVelocity);
  ASSERT_NE(way, nullptr);
  ASSERT_NE(cv, nullptr);
  EXPECT_LT((way->positions.back() - truth).norm(), 0.5 * (cv->positions.back() - truth).norm());
}

// Position jitter (annotation noise) on a straight walk: the fit over several
// observations is chosen and beats the last displacement.
TEST(PersonForecaster, AJitteryTrackIsSmoothedAndASmoothOneIsNot) {
  Rng rng(5);
  Track tr = sampled([](double t) { return Vec2(1.2 * t, 0.0); }, 8, 0.4);
  for (Vec2& q : tr.p) q += Vec2(rng.normal(0.0, 0.08), rng.normal(0.0, 0.08));
  PersonForecast f;
  ForecastConfig c;
  c.speed_fade_s = std::numeric_limits<double>::infinity();
  PersonForecaster(c).forecast(tr.p, tr.t, 1, 0.4, f);
  ASSERT_NE(find_kind(f, HypothesisKind::kConstantVelocity), nullptr);
  const Vec2 v_fit =
      (find_kind(f, HypothesisKind::kConstantVelocity)->positions[1] - tr.p.back()) / 0.4;
  const Vec2 v_last = (tr.p[7] - tr.p[6]) / 0.4;
  EXPECT_LT((v_fit - Vec2(1.2, 0.0)).norm(), (v_last - Vec2(1.2, 0.0)).norm());
  // A person accelerating smoothly: the newest step is the best estimate.
  const Track acc = sampled([](double t) { return Vec2(0.1 * t * t, 0.0); }, 8, 0.4);
  PersonForecaster(c).forecast(acc.p, acc.t, 1, 0.4, f);
  ASSERT_NE(find_kind(f, HypothesisKind::kConstantVelocity), nullptr);
  EXPECT_NEAR(find_kind(f, HypothesisKind::kConstantVelocity)->positions[1].x() - acc.p.back().x(),
              acc.p[7].x() - acc.p[6].x(), 1e-9);
}

TEST(PersonForecaster, OneObservationStands) {
  const std::vector<Vec2> p{Vec2(1.0, 2.0)};
  const std::vector<double> t{5.0};
  PersonForecast f;
  PersonForecaster(ForecastConfig{}).forecast(p, t, 4, 0.1, f);
  ASSERT_FALSE(f.hypotheses.empty());
  for (const ForecastHypothesis& h : f.hypotheses) {
    for (const Vec2& q : h.positions) EXPECT_EQ(q, Vec2(1.0, 2.0));
  }
}

TEST(PersonForecast, PositionAtInterpolatesAndDiscsKeepTheLikelyHypotheses) {
  PersonForecast f;
  f.radius_m = 0.3;
  f.t0_s = 10.0;
  f.step_s = 0.4;
  f.hypotheses = {
      {HypothesisKind::kConstantVelocity, 0.7, {Vec2(0, 0), Vec2(0.4, 0), Vec2(0.8, 0)}},
      {HypothesisKind::kStop, 0.3, {Vec2(0, 0), Vec2(0, 0), Vec2(0, 0)}}};
  EXPECT_NEAR(f.position_at(0, 10.1).x(), 0.1, 1e-12);
  EXPECT_NEAR(f.position_at(0, 11.0).x(), 0.8, 1e-12);  // held after the horizon
  EXPECT_NEAR(f.position_at(0, 9.0).x(), 0.0, 1e-12);   // and before it
  std::vector<PredictedDisc> discs;
  f.append_discs(0.5, 0.1, 10, discs);
  ASSERT_EQ(discs.size(), 1u);
  EXPECT_EQ(discs[0].positions.size(), 11u);
  EXPECT_EQ(discs[0].radius_m, 0.3);
  EXPECT_NEAR(discs[0].positions[4].x(), 0.4, 1e-12);
  f.append_discs(0.0, 0.1, 10, discs);
  EXPECT_EQ(discs.size(), 3u);
}

// An L-shaped lane: east along y = 0 up to x = 0, a quarter circle of
// radius 2 m round (0, 2), then north along x = 2. Position at arclength s
// (s = 0 where the bend starts), `offset` to the left of the lane's centre.
Vec2 l_lane(double s, double offset) {
  constexpr double r = 2.0;
  const double bend = 0.5 * std::numbers::pi * r;
  if (s <= 0.0) return {s, offset};
  if (s >= bend) return {r - offset, r + (s - bend)};
  const double a = s / r;  // heading turned so far
  return Vec2(0.0, r) + (r - offset) * Vec2(std::sin(a), -std::cos(a));
}

// The map of 30 persons who walked the lane at 1.1-1.5 m/s, sampled every 0.4 s.
FlowMap l_lane_map() {
  FlowMap map;
  Rng rng(21);
  for (int person = 0; person < 30; ++person) {
    const double speed = rng.uniform(1.1, 1.5), offset = rng.uniform(-0.3, 0.3);
    for (double s = -12.0; s < 12.0; s += 0.4 * speed) {
      const Vec2 a = l_lane(s, offset), b = l_lane(s + 0.4 * speed, offset);
      map.observe(0.5 * (a + b), (b - a) / 0.4, 0.4);
    }
  }
  map.add_observed_time(30 * 20.0);
  return map;
}

// A person walking the lane towards the bend: the flow hypothesis turns
// where the map turns; constant velocity walks on east.
TEST(PersonForecaster, TheFlowHypothesisFollowsTheLaneRoundItsBend) {
  const FlowMap map = l_lane_map();
  const double speed = 1.3;
  const Track tr = sampled([&](double t) { return l_lane(-6.0 + speed * t, 0.1); }, 8, 0.4);
  PersonForecaster forecaster;
  forecaster.set_flow_map(&map);
  PersonForecast f;
  forecaster.forecast(tr.p, tr.t, 12, 0.4, f);
  const ForecastHypothesis* flow = find_kind(f, HypothesisKind::kFlow);
  const ForecastHypothesis* cv = find_kind(f, HypothesisKind::kConstantVelocity);
  ASSERT_NE(flow, nullptr);
  ASSERT_NE(cv, nullptr);
  for (int j : {6, 9, 12}) {
    const Vec2 truth = l_lane(-6.0 + speed * (tr.t.back() + 0.4 * j), 0.1);
    const std::size_t uj = static_cast<std::size_t>(j);
    SCOPED_TRACE(j);
    EXPECT_LT((flow->positions[uj] - truth).norm(), 0.6);
    // Before the bend both are near; round it the straight line falls behind.
    if (j > 6) {
      EXPECT_LT((flow->positions[uj] - truth).norm(), 0.4 * (cv->positions[uj] - truth).norm());
    }
  }
  // It has turned north and walks on at the person's own speed.
  const Vec2 last_step = flow->positions[12] - flow->positions[11];
  EXPECT_GT(last_step.y(), 0.9 * last_step.norm());
  double walked = 0.0;
  for (std::size_t j = 1; j <= 12; ++j)
    walked += (flow->positions[j] - flow->positions[j - 1]).norm();
  EXPECT_NEAR(walked, cv->positions[12].x() - cv->positions[0].x(), 1e-9);
  // Without a map there is no flow hypothesis.
  PersonForecaster(ForecastConfig{}).forecast(tr.p, tr.t, 12, 0.4, f);
  EXPECT_EQ(find_kind(f, HypothesisKind::kFlow), nullptr);
}

double weight_of(const PersonForecast& f, HypothesisKind k) {
  const ForecastHypothesis* h = find_kind(f, k);
  return h == nullptr ? 0.0 : h->weight;
}

void expect_probabilities(const PersonForecast& f) {
  double total = 0.0;
  for (std::size_t i = 0; i < f.hypotheses.size(); ++i) {
    EXPECT_GE(f.hypotheses[i].weight, 0.0);
    if (i > 0) {
      EXPECT_LE(f.hypotheses[i].weight, f.hypotheses[i - 1].weight);
    }
    total += f.hypotheses[i].weight;
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
}

// The Bayesian update over the newest observations favours the hypothesis
// that would have forecast them: the bend's flow for a person in the lane's
// bend, the slow-down for a person braking, the arc for a tight circle, and
// constant velocity for a straight walk.
TEST(PersonForecaster, WeightsArePosteriorsThatFavourWhatThePersonDoes) {
  PersonForecast f;
  const FlowMap map = l_lane_map();
  PersonForecaster with_map;
  with_map.set_flow_map(&map);

  const Track bend = sampled([](double t) { return l_lane(-2.6 + 1.3 * t, 0.0); }, 8, 0.4);
  with_map.forecast(bend.p, bend.t, 12, 0.4, f);
  expect_probabilities(f);
  EXPECT_EQ(f.most_likely().kind, HypothesisKind::kFlow);
  EXPECT_GT(weight_of(f, HypothesisKind::kFlow),
            2.0 * weight_of(f, HypothesisKind::kConstantVelocity));

  const Track straight = sampled([](double t) { return Vec2(1.3 * t, 0.5); }, 8, 0.4);
  PersonForecaster().forecast(straight.p, straight.t, 12, 0.4, f);
  expect_probabilities(f);
  EXPECT_EQ(f.most_likely().kind, HypothesisKind::kConstantVelocity);
  EXPECT_LT(weight_of(f, HypothesisKind::kStop), 0.01);

  // Walked at 1.3 m/s, then stood still for the newest 1.2 s.
  const Track stopped = sampled([](double t) { return Vec2(1.3 * std::min(t, 1.6), 0.0); }, 8, 0.4);
  PersonForecaster().forecast(stopped.p, stopped.t, 12, 0.4, f);
  expect_probabilities(f);
  EXPECT_EQ(f.most_likely().kind, HypothesisKind::kStop)
      << to_string(f.most_likely().kind) << " " << f.most_likely().weight;
  EXPECT_GT(weight_of(f, HypothesisKind::kStop), 0.9);

  const double r = 2.0, v = 1.5;
  const Track circle = sampled(
      [&](double t) { return Vec2(r * std::cos(v * t / r), r * std::sin(v * t / r)); }, 8, 0.4);
  PersonForecaster().forecast(circle.p, circle.t, 12, 0.4, f);
  expect_probabilities(f);
  EXPECT_EQ(f.most_likely().kind, HypothesisKind::kAlongWay)
      << to_string(f.most_likely().kind) << " " << f.most_likely().weight;
}

TEST(PersonForecaster, EveryHypothesisCarriesARadiusGrowingWithTheHorizon) {
  const Track tr = sampled([](double t) { return Vec2(1.3 * t, 0.0); }, 8, 0.4);
  PersonForecast f;
  PersonForecaster forecaster;
  forecaster.forecast(tr.p, tr.t, 12, 0.4, f);
  for (const ForecastHypothesis& h : f.hypotheses) {
    ASSERT_EQ(h.uncertainty_m.size(), h.positions.size());
    for (std::size_t j = 1; j < h.uncertainty_m.size(); ++j) {
      EXPECT_GT(h.uncertainty_m[j], h.uncertainty_m[j - 1]);
    }
    // Uncalibrated: the isotropic Gaussian's 90 % radius.
    EXPECT_NEAR(h.uncertainty_m[12], 2.146 * forecaster.sigma(4.8, 1.3), 1e-9);
  }
  ForecastCalibration cal;
  forecaster.set_calibration(&cal);
  forecaster.forecast(tr.p, tr.t, 12, 0.4, f);
  EXPECT_NEAR(f.most_likely().uncertainty_m[12],
              std::sqrt(-2.0 * std::log(0.1)) * forecaster.sigma(4.8, 1.3), 1e-9);
}

// Residuals of a 2-D Gaussian of σ = 1 at one horizon: the factor the
// calibration learns online converges to the 90 % radius of the residual
// distribution, and the share held over the run is 0.9.
TEST(ForecastCalibration, LearnsTheRadiusThatHoldsNinetyPercentOnline) {
  for (const double spread : {0.5, 2.0}) {
    ForecastCalibration cal(0.9, 0.05);
    Rng rng(4);
    int held = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const double e = spread * Vec2(rng.normal(), rng.normal()).norm();
      held += e <= cal.factor(HypothesisKind::kFlow, 2.4) ? 1 : 0;
      cal.update(HypothesisKind::kFlow, 2.4, e, 1.0);
    }
    SCOPED_TRACE(spread);
    EXPECT_NEAR(static_cast<double>(held) / n, 0.9, 0.01);
    EXPECT_NEAR(cal.factor(HypothesisKind::kFlow, 2.4), spread * 2.146, 0.15 * spread * 2.146);
    // Other kinds and horizons are untouched.
    EXPECT_NEAR(cal.factor(HypothesisKind::kStop, 2.4), 2.146, 1e-3);
    EXPECT_NEAR(cal.factor(HypothesisKind::kFlow, 4.8), 2.146, 1e-3);
  }
  EXPECT_THROW(ForecastCalibration(1.0, 0.05), std::invalid_argument);
}

// Persons crossing a square one after another, in frames of 0.4 s.
PedestrianTracks crossing_scene(int persons, Rng& rng) {
  PedestrianTracks tracks;
  tracks.source = "crossing";
  tracks.frame_s = 0.4;
  for (int i = 0; i < persons; ++i) {
    PedestrianTrack t;
    t.id = i;
    const double heading = rng.uniform(-3.14, 3.14), speed = rng.uniform(0.8, 1.6);
    const Vec2 v = speed * Vec2(std::cos(heading), std::sin(heading));
    Vec2 p(rng.uniform(-4.0, 4.0), rng.uniform(-4.0, 4.0));
    for (int k = 0; k < 30; ++k) {
      t.frames.push_back(5 * i + k);
      t.positions.push_back(p);
      p += 0.4 * v;
    }
    tracks.tracks.push_back(std::move(t));
  }
  tracks.first_frame = 0;
  tracks.last_frame = 5 * persons + 29;
  return tracks;
}

// Straight walks forecast without a speed fade: every true position is on
// the forecast, so every radius holds it.
TEST(ForecastScore, CalibrationCountsTheTruePositionsInsideTheRadius) {
  Rng rng(8);
  const PedestrianTracks tracks = crossing_scene(40, rng);
  ForecastConfig c;
  c.speed_fade_s = std::numeric_limits<double>::infinity();
  ForecastProtocol no_map;
  no_map.flow_map = false;  // the map of crossing walkers would bend the forecast
  const ForecastScore exact = score_forecasts(tracks, no_map, PersonForecaster(c));
  EXPECT_EQ(exact.windows, 40 * 11);
  ASSERT_EQ(exact.calibration.size(), 3u);
  const double horizons[] = {1.2, 2.4, 4.8};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(exact.calibration[i].horizon_s, horizons[i]);
    EXPECT_EQ(exact.calibration[i].coverage, 1.0);
    EXPECT_GT(exact.calibration[i].radius_m, 0.0);
  }
  EXPECT_LT(exact.calibration[0].radius_m, exact.calibration[2].radius_m);
  EXPECT_NEAR(exact.most_likely.ade_m, 0.0, 1e-9);
  // Observed through 0.15 m of noise: the radius calibrated online from the
  // windows that ended before each one holds close to 90 % at every horizon.
  ForecastProtocol noisy;
  noisy.observation_noise_m = 0.15;
  const ForecastScore s =
      score_forecasts(crossing_scene(400, rng), noisy, PersonForecaster(ForecastConfig{}));
  for (const CalibrationPoint& p : s.calibration) {
    SCOPED_TRACE(p.horizon_s);
    EXPECT_NEAR(p.coverage, 0.9, 0.05) << p.radius_m << " windows " << s.windows;
  }
  // Shorter predictions report only the horizons they reach.
  ForecastProtocol shorter;
  shorter.pred = 6;
  EXPECT_EQ(score_forecasts(tracks, shorter, PersonForecaster(c)).calibration.size(), 2u);
  EXPECT_FALSE(exact.has_flow);
  EXPECT_TRUE(s.has_flow);
}

}  // namespace
}  // namespace strata
