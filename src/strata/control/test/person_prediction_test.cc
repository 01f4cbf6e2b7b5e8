#include "strata/control/person_prediction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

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
  const Vec2 v_fit = (f.most_likely().positions[1] - tr.p.back()) / 0.4;
  const Vec2 v_last = (tr.p[7] - tr.p[6]) / 0.4;
  EXPECT_LT((v_fit - Vec2(1.2, 0.0)).norm(), (v_last - Vec2(1.2, 0.0)).norm());
  // A person accelerating smoothly: the newest step is the best estimate.
  const Track acc = sampled([](double t) { return Vec2(0.1 * t * t, 0.0); }, 8, 0.4);
  PersonForecaster(c).forecast(acc.p, acc.t, 1, 0.4, f);
  EXPECT_NEAR(f.most_likely().positions[1].x() - acc.p.back().x(), acc.p[7].x() - acc.p[6].x(),
              1e-9);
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

}  // namespace
}  // namespace strata
