// The k-d tree index against its oracle, the linear scan, in every state of
// its three levels (bulk tree, recent tree, scanned buffer): while they fill,
// merge and rebuild, with removals in each level, replaced ids and exact ties.

#include "strata/knowledge/nearest_neighbors.h"

#include <gtest/gtest.h>

#include <array>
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
  Pair() : kd_(make_nearest_neighbors("kdtree")), lin_(make_nearest_neighbors("linear")) {}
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

 private:
  std::unique_ptr<NearestNeighbors> kd_, lin_;
};

// Queries after every 37th insertion catch the buffer partly full, the
// recent tree at every size and each merge into the bulk tree.
TEST(KdTreeIndex, MatchesLinearWhileItFillsAndMerges) {
  Pair p;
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
TEST(KdTreeIndex, MatchesLinearUnderRemovalAndReplacement) {
  Pair p;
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
TEST(KdTreeIndex, TiesAndTheRadiusBoundaryAsLinear) {
  Pair p;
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
}

}  // namespace
}  // namespace strata
