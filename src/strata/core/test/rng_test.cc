#include "strata/core/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace strata {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const auto x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differs |= x != c.next_u64();
  }
  EXPECT_TRUE(differs);
}

// The exact stream is part of the determinism contract: a change here changes
// every recorded run, so it must be deliberate.
TEST(Rng, GoldenValuesDoNotDependOnTheStandardLibrary) {
  Rng r(2008);
  EXPECT_EQ(r.next_u64(), 12276367685406418331ULL);
  EXPECT_EQ(r.next_u64(), 17182001240435893362ULL);
  Rng n(7);
  EXPECT_DOUBLE_EQ(n.normal(), 0.96436185272551844);
}

TEST(Rng, UniformMomentsAndRange) {
  Rng r(1);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform(2.0, 4.0);
    ASSERT_GE(u, 2.0);
    ASSERT_LT(u, 4.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 3.0, 0.01);
  EXPECT_NEAR(var, 4.0 / 12.0, 0.005);
}

TEST(Rng, NormalMoments) {
  Rng r(3);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal(1.0, 2.0);
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 1.0, 0.02);
  EXPECT_NEAR(var, 4.0, 0.05);
}

TEST(Rng, UniformIndexIsUnbiasedAndInRange) {
  Rng r(5);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) ++counts.at(r.uniform_index(7));
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
  EXPECT_EQ(r.uniform_index(1), 0u);
}

TEST(Rng, DerivedStreamsAreReproducibleAndDistinct) {
  const Rng root(11);
  Rng a = root.derive(0), a2 = root.derive(0), b = root.derive(1);
  const auto x = a.next_u64();
  EXPECT_EQ(x, a2.next_u64());
  EXPECT_NE(x, b.next_u64());
}

}  // namespace
}  // namespace strata
