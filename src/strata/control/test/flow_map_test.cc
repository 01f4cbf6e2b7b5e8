#include "strata/control/flow_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "strata/core/error.h"
#include "strata/core/rng.h"

namespace strata {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(FlowMap, KeepsCountsSpeedsAndDirectionsPerCellAndBin) {
  FlowMap m(1.0);
  // Three steps east at 1.0, 1.2, 1.4 m/s and one north at 0.8 m/s, all in
  // the cell [2, 3) x [5, 6); one standing step there too.
  for (const double s : {1.0, 1.2, 1.4}) EXPECT_TRUE(m.observe(Vec2(2.5, 5.5), Vec2(s, 0.0), 0.4));
  EXPECT_TRUE(m.observe(Vec2(2.2, 5.8), Vec2(0.0, 0.8), 0.4));
  EXPECT_TRUE(m.observe(Vec2(2.7, 5.1), Vec2(0.05, 0.0), 0.4));
  EXPECT_FALSE(m.observe(Vec2(NAN, 0.0), Vec2(1.0, 0.0), 0.4));
  EXPECT_FALSE(m.observe(Vec2(0.0, 0.0), Vec2(1.0, 0.0), 0.0));
  EXPECT_FALSE(m.observe(Vec2(5e4, 5e4), Vec2(1.0, 0.0), 0.4));  // 10⁹ cells away
  m.add_observed_time(10.0);

  EXPECT_EQ(m.cols(), 1);
  EXPECT_EQ(m.rows(), 1);
  EXPECT_EQ(m.count(Vec2(2.5, 5.5)), 4.0);  // the standing step has no direction
  // 2 s of persons in 1 m² over 10 s: 0.2 persons/m² on average.
  EXPECT_NEAR(m.intensity(Vec2(2.5, 5.5)), 5 * 0.4 / 10.0, 1e-12);
  EXPECT_EQ(m.intensity(Vec2(20.0, 5.5)), 0.0);

  // At the cell's centre the pooled histogram is the cell's own.
  const std::vector<FlowDirection> d = m.dominant(Vec2(2.5, 5.5));
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NEAR(d[0].direction_rad, 0.0, 1e-12);
  EXPECT_NEAR(d[0].speed_m_s, 1.2, 1e-12);
  EXPECT_NEAR(d[0].speed_sd_m_s, std::sqrt(((0.2 * 0.2) * 2) / 3.0), 1e-9);
  EXPECT_NEAR(d[0].share, 0.75, 1e-12);
  EXPECT_NEAR(d[0].concentration, 1.0, 1e-12);
  EXPECT_NEAR(d[1].direction_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(d[1].speed_m_s, 0.8, 1e-12);
  // A share threshold above the north bin's leaves the east one alone.
  EXPECT_EQ(m.dominant(Vec2(2.5, 5.5), 0.3).size(), 1u);
}

TEST(FlowMap, TheGuideTakesTheDirectionThatAgreesWithTheHeading) {
  FlowMap m(1.0);
  // Two opposite lanes in the same cells: east and west.
  for (int i = 0; i < 10; ++i) {
    m.observe(Vec2(0.5 + 0.1 * i, 0.5), Vec2(1.3, 0.0), 0.4);
    m.observe(Vec2(0.5 + 0.1 * i, 0.5), Vec2(-1.1, 0.0), 0.4);
  }
  const FlowGuide east = m.guide(Vec2(1.0, 0.5), Vec2(0.9, 0.43589).normalized());
  EXPECT_GT(east.direction.x(), 0.99);
  EXPECT_NEAR(east.speed_m_s, 1.3, 1e-9);
  EXPECT_GT(east.evidence, 0.0);
  const FlowGuide west = m.guide(Vec2(1.0, 0.5), Vec2(-1.0, 0.0));
  EXPECT_LT(west.direction.x(), -0.99);
  // Across both lanes: nothing agrees.
  EXPECT_EQ(m.guide(Vec2(1.0, 0.5), Vec2(0.0, 1.0)).evidence, 0.0);
  // Far from any observation: no evidence.
  EXPECT_EQ(m.guide(Vec2(50.0, 50.0), Vec2(1.0, 0.0)).evidence, 0.0);
}

// A scene of random walkers over 200 s: the maps of its two halves merged
// are the map of the whole (sums in another order: equal to rounding).
TEST(FlowMap, TwoHalvesMergedByAdditionAreTheWhole) {
  struct Obs {
    Vec2 p, v;
  };
  std::vector<Obs> scene;
  Rng rng(11);
  for (int person = 0; person < 30; ++person) {
    Vec2 p(rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0));
    double heading = rng.uniform(-kPi, kPi);
    for (int k = 0; k < 60; ++k) {
      heading += rng.normal(0.0, 0.2);
      const Vec2 v = rng.uniform(0.0, 1.8) * Vec2(std::cos(heading), std::sin(heading));
      scene.push_back({p, v});
      p += 0.4 * v;
    }
  }
  FlowMap whole(0.8), first(0.8), second(0.8);
  for (std::size_t i = 0; i < scene.size(); ++i) {
    whole.observe(scene[i].p, scene[i].v, 0.4);
    (i < scene.size() / 2 ? first : second).observe(scene[i].p, scene[i].v, 0.4);
  }
  whole.add_observed_time(200.0);
  first.add_observed_time(100.0);
  second.add_observed_time(100.0);
  FlowMap merged = first;
  merged.merge(second);
  ASSERT_EQ(merged.first_col(), whole.first_col());
  ASSERT_EQ(merged.first_row(), whole.first_row());
  ASSERT_EQ(merged.cols(), whole.cols());
  ASSERT_EQ(merged.rows(), whole.rows());
  EXPECT_EQ(merged.observed_s(), whole.observed_s());
  double walked = 0.0;
  for (int r = 0; r < whole.rows(); ++r) {
    for (int c = 0; c < whole.cols(); ++c) {
      const FlowMap::Cell& a = merged.cell(whole.first_col() + c, whole.first_row() + r);
      const FlowMap::Cell& b = whole.cell(whole.first_col() + c, whole.first_row() + r);
      EXPECT_NEAR(a.person_s, b.person_s, 1e-9);
      for (std::size_t k = 0; k < FlowMap::kBins; ++k) {
        EXPECT_EQ(a.bins[k].count, b.bins[k].count);  // whole numbers add exactly
        EXPECT_NEAR(a.bins[k].speed_sum, b.bins[k].speed_sum, 1e-9);
        EXPECT_NEAR(a.bins[k].speed_sq_sum, b.bins[k].speed_sq_sum, 1e-9);
        EXPECT_NEAR(a.bins[k].cos_sum, b.bins[k].cos_sum, 1e-9);
        EXPECT_NEAR(a.bins[k].sin_sum, b.bins[k].sin_sum, 1e-9);
        walked += b.bins[k].count;
      }
    }
  }
  EXPECT_GT(walked, 1000.0);
  // Merging into an empty map copies; cell sizes must agree.
  FlowMap empty(0.8);
  empty.merge(whole);
  EXPECT_EQ(empty, whole);
  FlowMap other(1.0);
  EXPECT_THROW(other.merge(whole), std::invalid_argument);
}

FlowMap small_map() {
  FlowMap m(1.0);
  m.observe(Vec2(-1.5, 2.5), Vec2(1.0, 0.5), 0.4);
  m.observe(Vec2(3.5, -0.5), Vec2(-0.3, 1.2), 0.4);
  m.add_observed_time(4.0);
  return m;
}

TEST(FlowMap, SerialisesToBytesAndBackExactly) {
  const FlowMap m = small_map();
  const std::vector<std::uint8_t> b = m.serialise();
  EXPECT_EQ(FlowMap::deserialise(b, "store"), m);
  EXPECT_EQ(FlowMap::deserialise(FlowMap().serialise(), "store"), FlowMap());
  // Little-endian: the magic "FLMP" reads in byte order.
  EXPECT_EQ(std::string(b.begin(), b.begin() + 4), "FLMP");
}

std::string error_of(const std::vector<std::uint8_t>& b) {
  try {
    FlowMap::deserialise(b, "exp.db");
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(FlowMap, RefusesCorruptBytesWithAClearMessage) {
  const std::vector<std::uint8_t> good = small_map().serialise();
  EXPECT_EQ(error_of({good.begin(), good.begin() + 10}),
            "exp.db: flow map: truncated header (10 bytes)");
  std::vector<std::uint8_t> b = good;
  b[0] = 'X';
  EXPECT_EQ(error_of(b), "exp.db: flow map: not a flow map (bad magic)");
  b = good;
  b[4] = 9;
  EXPECT_EQ(error_of(b), "exp.db: flow map: version 9, this build reads 1");
  b = good;
  b.pop_back();
  EXPECT_NE(error_of(b).find("bytes, a map of 6 x 4 cells has"), std::string::npos) << error_of(b);
  // A NaN in a cell's sums.
  b = good;
  const std::size_t first_cell = b.size() - 6 * 4 * (1 + 5 * FlowMap::kBins) * 8;
  for (int i = 0; i < 8; ++i) b[first_cell + 8 + static_cast<std::size_t>(i)] = 0xFF;
  EXPECT_EQ(error_of(b), "exp.db: flow map: cell 0 holds sums no observations give");
  // A cell size of zero.
  b = good;
  for (int i = 0; i < 8; ++i) b[12 + static_cast<std::size_t>(i)] = 0;
  EXPECT_EQ(error_of(b), "exp.db: flow map: cell size is not a positive number");
}

}  // namespace
}  // namespace strata
