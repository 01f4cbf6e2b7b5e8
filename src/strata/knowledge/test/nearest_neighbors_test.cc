// Both k-d tree indexes (`kdtree`, own structure-of-arrays trees, and
// `nanoflann`) against their oracle, the linear scan, in every state of their
// three levels (bulk tree, recent tree, scanned buffer): while they fill,
// merge and rebuild, with removals in each level, replaced ids and exact ties.

#include "strata/knowledge/nearest_neighbors.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "strata/core/error.h"
#include "strata/core/rng.h"

namespace strata {
namespace {

SituationKey random_key(Rng& rng, double spread) {
  SituationKey k{};
  for (double& v : k) v = rng.uniform(-spread, spread);
  return k;
}

class Pair {
 public:
  explicit Pair(const std::string& backend)
      : kd_(make_nearest_neighbors(backend)), lin_(make_nearest_neighbors("linear")) {}
  void add(std::uint64_t id, const SituationKey& k) {
    kd_->add(id, k);
    lin_->add(id, k);
  }
  void remove(std::uint64_t id) { ASSERT_EQ(kd_->remove(id), lin_->remove(id)) << "id " << id; }
  // Both answer the same ids and distances, ascending, within the radius.
  void expect_same(const SituationKey& q, double radius) const {
    std::array<Neighbor, 4> a{}, b{};
    const std::size_t na = kd_->nearest(q, radius, a);
    const std::size_t nb = lin_->nearest(q, radius, b);
    ++queries_;
    found_ += na;
    ASSERT_EQ(na, nb);
    for (std::size_t i = 0; i < na; ++i) {
      EXPECT_EQ(a[i].id, b[i].id) << "rank " << i;
      EXPECT_EQ(a[i].distance, b[i].distance) << "rank " << i;
      EXPECT_LE(a[i].distance, radius);
      if (i > 0) {
        EXPECT_LE(a[i - 1].distance, a[i].distance);
      }
    }
  }
  std::size_t size() const { return kd_->size(); }
  std::size_t oracle_size() const { return lin_->size(); }
  // Neighbours returned so far: a test whose queries all came back empty
  // would compare nothing.
  std::size_t found() const { return found_; }
  std::size_t queries() const { return queries_; }

 private:
  std::unique_ptr<NearestNeighbors> kd_, lin_;
  mutable std::size_t found_ = 0, queries_ = 0;
};

class KdTreeIndex : public ::testing::TestWithParam<std::string> {};

// Queries after every 37th insertion catch the buffer partly full, the
// recent tree at every size and each merge into the bulk tree.
TEST_P(KdTreeIndex, MatchesLinearWhileItFillsAndMerges) {
  Pair p(GetParam());
  Rng rng(3);
  std::vector<SituationKey> keys;
  for (std::uint64_t id = 1; id <= 6000; ++id) {
    keys.push_back(random_key(rng, 3.0));
    p.add(id, keys.back());
    if (id % 37 == 0) {
      // A stored key with noise (a neighbour exists) and a fresh one.
      SituationKey q = keys[rng.uniform_index(keys.size())];
      for (double& v : q) v += rng.normal(0.0, 0.05);
      p.expect_same(q, 0.5);
      p.expect_same(random_key(rng, 3.0), 2.0);
    }
  }
  EXPECT_EQ(p.size(), 6000u);
}

// Removals hit keys in all three levels (old ids are in the bulk, recent ones
// in the recent tree or the buffer) and trigger the rebuilds of half-dead levels.
TEST_P(KdTreeIndex, MatchesLinearUnderRemovalAndReplacement) {
  Pair p(GetParam());
  Rng rng(8);
  std::uint64_t next = 1;
  for (int round = 0; round < 30; ++round) {
    for (int i = 0; i < 150; ++i) p.add(next++, random_key(rng, 2.0));
    // Remove a random sample of old and new ids (some already gone).
    for (int i = 0; i < 90; ++i) p.remove(1 + rng.uniform_index(next - 1));
    // Re-add an existing id with a new key: it moves.
    p.add(1 + rng.uniform_index(next - 1), random_key(rng, 2.0));
    for (int q = 0; q < 5; ++q) p.expect_same(random_key(rng, 2.0), 1e9);
  }
  EXPECT_EQ(p.size(), p.oracle_size());
  // Remove everything: both are empty and answer nothing.
  for (std::uint64_t id = 1; id < next; ++id) p.remove(id);
  EXPECT_EQ(p.size(), 0u);
  p.expect_same(random_key(rng, 2.0), 1e9);
}

// Equal keys under different ids, spread over the levels: ties are decided by
// id in both, and a key at exactly the radius is kept by both (dyadic values,
// so the distances are exact in single precision).
TEST_P(KdTreeIndex, TiesAndTheRadiusBoundaryAsLinear) {
  Pair p(GetParam());
  Rng rng(21);
  SituationKey twin{};
  twin.fill(0.5);
  std::uint64_t id = 1;
  for (int block = 0; block < 40; ++block) {
    for (int i = 0; i < 50; ++i) p.add(id++, random_key(rng, 1.0));
    p.add(id++, twin);
  }
  p.expect_same(twin, 0.0);
  p.expect_same(twin, 1e9);
  SituationKey near = twin;
  near[0] += 0.25;
  p.expect_same(near, 0.25);
  p.expect_same(near, 0.3);
}

// Keys like the kitchen's (a few wide dimensions, a few narrow ones, robot
// positions along a curve): keys at exactly the bound of the search ball with
// values that are not dyadic, so float rounding of the trees' lower bounds
// (the cell's, incremental, and the leaf box's) would show as a key the tree
// drops and the scan keeps.
TEST_P(KdTreeIndex, KeysOnTheBallsBoundaryAsLinear) {
  Pair p(GetParam());
  Rng rng(5);
  std::vector<SituationKey> keys;
  for (std::uint64_t id = 1; id <= 5000; ++id) {
    const double s = rng.uniform(0.0, 6.0);
    SituationKey k{};
    k[0] = s + rng.normal(0.0, 0.1);
    k[1] = 3.0 + std::sin(s) + rng.normal(0.0, 0.1);
    k[2] = 0.5 * std::cos(s + rng.normal(0.0, 0.15));
    k[3] = 0.5 * std::sin(s + rng.normal(0.0, 0.15));
    for (std::size_t d = 4; d < 8; ++d) k[d] = rng.normal(0.0, 1.2);
    k[8] = rng.normal(0.0, 0.15);
    k[9] = rng.normal(0.0, 0.15);
    keys.push_back(k);
    p.add(id, k);
  }
  for (int i = 0; i < 300; ++i) {
    SituationKey q = keys[rng.uniform_index(keys.size())];
    for (double& v : q) v += rng.normal(0.0, 0.1);
    // The ball's radius is the distance of another stored key (as the index
    // computes it: float key, float sum), so that key lies on the boundary.
    const SituationKey& on = keys[rng.uniform_index(keys.size())];
    float d2 = 0.0f;
    for (std::size_t d = 0; d < q.size(); ++d) {
      const float e = static_cast<float>(q[d]) - static_cast<float>(on[d]);
      d2 += e * e;
    }
    p.expect_same(q, std::sqrt(static_cast<double>(d2)));
    p.expect_same(q, 0.3);
  }
  EXPECT_GT(p.found(), p.queries());  // most balls hold several keys
}

// Many equal keys and equal coordinates: the trees' splits cannot separate
// them by value (the split falls back to the quartiles), removed keys sit
// between live duplicates, and every answer is a tie decided by id.
TEST_P(KdTreeIndex, DuplicatesAndRemovedDuplicatesAsLinear) {
  Pair p(GetParam());
  Rng rng(13);
  std::uint64_t id = 1;
  for (int i = 0; i < 3000; ++i) {
    SituationKey k{};
    k.fill(0.25 * static_cast<double>(rng.uniform_index(3)));
    k[1] = 0.5 * static_cast<double>(rng.uniform_index(2));
    p.add(id++, k);
  }
  for (std::uint64_t r = 1; r < id; r += 3) p.remove(r);
  for (int i = 0; i < 50; ++i) p.add(id++, random_key(rng, 0.5));
  for (int i = 0; i < 40; ++i) {
    SituationKey q{};
    q.fill(0.25 * static_cast<double>(rng.uniform_index(3)));
    p.expect_same(q, 0.0);
    p.expect_same(q, 0.6);
    p.expect_same(random_key(rng, 0.5), 1e9);
  }
  EXPECT_GT(p.found(), p.queries());
}

// Nothing within the ball: both answer none, also when the nearest key is
// just outside it, and a ball of radius 0 finds only an equal key.
TEST_P(KdTreeIndex, EmptyBallAsLinear) {
  Pair p(GetParam());
  Rng rng(17);
  std::vector<SituationKey> keys;
  for (std::uint64_t id = 1; id <= 4000; ++id) {
    keys.push_back(random_key(rng, 3.0));
    p.add(id, keys.back());
  }
  std::array<Neighbor, 1> nn{};
  const auto kd = make_nearest_neighbors(GetParam());
  for (std::uint64_t id = 1; id <= keys.size(); ++id) kd->add(id, keys[id - 1]);
  for (int i = 0; i < 200; ++i) {
    const SituationKey q = random_key(rng, 3.0);
    ASSERT_EQ(kd->nearest(q, 1e9, nn), 1u);
    const double nearest = nn[0].distance;
    // Just inside and just outside the nearest key's distance.
    p.expect_same(q, nearest * (1.0 + 1e-6));
    p.expect_same(q, nearest * (1.0 - 1e-6));
    EXPECT_EQ(kd->nearest(q, nearest * (1.0 - 1e-6), nn), 0u);
  }
  p.expect_same(keys[7], 0.0);
  EXPECT_EQ(kd->nearest(keys[7], 0.0, nn), 1u);
  EXPECT_EQ(nn[0].id, 8u);
}

INSTANTIATE_TEST_SUITE_P(Backends, KdTreeIndex, ::testing::Values("kdtree", "nanoflann"),
                         [](const auto& info) { return info.param; });

TEST(NearestNeighbors, RejectsBadQueriesAndUnknownBackends) {
  auto kd = make_nearest_neighbors("kdtree");
  kd->add(1, SituationKey{});
  std::array<Neighbor, 1> out{};
  SituationKey bad{};
  bad[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(kd->nearest(bad, 1.0, out), 0u);
  EXPECT_EQ(kd->nearest(SituationKey{}, -1.0, out), 0u);
  EXPECT_EQ(kd->nearest(SituationKey{}, 0.0, out), 1u);
  EXPECT_THROW(make_nearest_neighbors("balltree"), InputError);
  for (const std::string& name : nearest_neighbors_names()) {
    EXPECT_EQ(make_nearest_neighbors(name)->name(), name);
  }
}

}  // namespace
}  // namespace strata
