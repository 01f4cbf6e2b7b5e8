#include "strata/control/person_prediction.h"

#include <gtest/gtest.h>

#include <limits>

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
  const PersonForecast f = tr.predict(10, 0.1);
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
  const PersonForecast f = tr.predict(10, 0.1);
  EXPECT_LT((f.positions[10] - stop).norm(), 0.3);
}

TEST(PersonTracker, RejectsNonFiniteMeasurements) {
  PersonTracker tr(PredictionConfig{}, 0.02, 0.25);
  EXPECT_TRUE(tr.update(Vec2(1.0, 1.0), 0.1));
  EXPECT_FALSE(tr.update(Vec2(std::numeric_limits<double>::quiet_NaN(), 1.0), 0.1));
  EXPECT_FALSE(tr.update(Vec2(1.0, 1.0), std::numeric_limits<double>::infinity()));
  EXPECT_EQ(tr.position(), Vec2(1.0, 1.0));
}

}  // namespace
}  // namespace strata
