#include "strata/knowledge/knowledge_base.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "strata/core/error.h"
#include "strata/core/rng.h"
#include "strata/knowledge/knowledge_store.h"

namespace strata {
namespace {

Situation random_situation(Rng& rng, int persons = 2) {
  Situation s;
  s.robot = {rng.uniform(0, 8), rng.uniform(0, 6), rng.uniform(-3.14, 3.14)};
  for (int i = 0; i < persons; ++i) {
    PersonSnapshot p;
    p.position = {rng.uniform(0, 8), rng.uniform(0, 6)};
    p.velocity = {rng.uniform(-1, 1), rng.uniform(-1, 1)};
    s.persons.push_back(p);
  }
  for (int j = 0; j < 10; ++j) {
    s.reference.emplace_back(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-0.5, 0.5));
    s.inputs.emplace_back(rng.uniform(0, 1), rng.uniform(-1, 1));
  }
  s.has_goal = rng.bernoulli(0.5);
  s.goal = {rng.uniform(0, 8), rng.uniform(0, 6)};
  s.cost = rng.uniform(0, 3);
  return s;
}

TEST(SituationKey, HeadingWrapsAround) {
  Situation a, b, c;
  a.robot = {1.0, 1.0, std::numbers::pi - 0.01};
  b.robot = {1.0, 1.0, -std::numbers::pi + 0.01};
  c.robot = {1.0, 1.0, std::numbers::pi - 0.5};
  a.reference = b.reference = c.reference = {Eigen::Vector3d::Zero()};
  const SimilarityWeights w;
  const double ab = key_distance(situation_key(a, w), situation_key(b, w));
  EXPECT_NEAR(ab, w.robot_heading * 2.0 * std::sin(0.01), 1e-12);
  EXPECT_LT(ab, key_distance(situation_key(a, w), situation_key(c, w)));
}

TEST(SituationKey, PersonsInCanonicalOrder) {
  Situation s;
  s.robot = {0.0, 0.0, 0.0};
  s.reference = {Eigen::Vector3d::Zero()};
  PersonSnapshot far, near;
  far.position = {3.0, 0.0};
  near.position = {1.0, 0.0};
  s.persons = {far, near};
  Situation t = s;
  t.persons = {near, far};
  canonicalize(s);
  canonicalize(t);
  EXPECT_EQ(situation_key(s, {}), situation_key(t, {}));
  EXPECT_EQ(s.persons[0].position, near.position);
}

// The k-d tree answers exactly as the linear index (the oracle), also after
// removals and the compaction they trigger.
TEST(NearestNeighbors, KdTreeAnswersExactlyAsLinear) {
  auto kd = make_nearest_neighbors("kdtree");
  auto lin = make_nearest_neighbors("linear");
  Rng rng(11);
  const SimilarityWeights w;
  for (std::uint64_t id = 1; id <= 3000; ++id) {
    const SituationKey k = situation_key(random_situation(rng), w);
    kd->add(id, k);
    lin->add(id, k);
  }
  for (std::uint64_t id = 1; id <= 2000; id += 2) {
    EXPECT_TRUE(kd->remove(id));
    EXPECT_TRUE(lin->remove(id));
  }
  ASSERT_EQ(kd->size(), lin->size());
  std::array<Neighbor, 5> a{}, b{};
  for (int q = 0; q < 300; ++q) {
    const SituationKey k = situation_key(random_situation(rng), w);
    const double radius = q % 3 == 0 ? 1e9 : rng.uniform(0.5, 4.0);
    const std::size_t na = kd->nearest(k, radius, a);
    const std::size_t nb = lin->nearest(k, radius, b);
    ASSERT_EQ(na, nb) << "query " << q;
    for (std::size_t i = 0; i < na; ++i) {
      EXPECT_EQ(a[i].id, b[i].id);
      EXPECT_DOUBLE_EQ(a[i].distance, b[i].distance);
      if (i > 0) {
        EXPECT_LE(a[i - 1].distance, a[i].distance);
      }
      EXPECT_LE(a[i].distance, radius);
    }
  }
}

// The lookup searches only the similarity ball (knowledge_base.max_distance):
// a stored situation moved farther than that is not similar, nothing is the
// exact answer, and every backend agrees on it and on the one just inside.
TEST(KnowledgeBase, LookupIsBoundedBySimilarityBallInEveryBackend) {
  Rng rng(23);
  std::vector<Situation> stored;
  for (int i = 0; i < 2000; ++i) stored.push_back(random_situation(rng));
  std::vector<std::size_t> picks;
  for (int q = 0; q < 50; ++q) picks.push_back(rng.uniform_index(stored.size()));
  std::vector<std::vector<Neighbor>> answers;  // per backend, per query
  for (const std::string& index : nearest_neighbors_names()) {
    SCOPED_TRACE(index);
    KnowledgeConfig cfg;
    cfg.index = index;
    KnowledgeBase kb(cfg);
    for (const Situation& s : stored) kb.insert(s);
    const double r = cfg.max_distance;
    ASSERT_GT(r, 0.0);
    std::array<Neighbor, 1> nn{};
    int inside = 0, outside = 0;
    std::vector<Neighbor>& answer = answers.emplace_back();
    for (const std::size_t pick : picks) {
      const Situation& s = *kb.find(kb.order()[pick]);
      // The whole scene shifted along x1 by 0.9 r and by 1.1 r: only the
      // robot's position changes in the key (persons and the reference enter
      // relative to the robot), so only the first is within the ball.
      for (const double share : {0.9, 1.1}) {
        Situation moved = s;
        const double dx = share * r / cfg.weights.robot_position;
        moved.robot[0] += dx;
        for (PersonSnapshot& p : moved.persons) p.position[0] += dx;
        const SituationKey key = kb.key_of(moved);
        const std::size_t n = kb.lookup(key, r, nn);
        answer.push_back(n == 1 ? nn[0] : Neighbor{0, -1.0});
        if (share < 1.0) {
          ASSERT_EQ(n, 1u);
          EXPECT_LE(nn[0].distance, r);
          EXPECT_LE(nn[0].distance, key_distance(key, kb.key_of(s)) + 1e-6);
          ++inside;
        } else if (n == 0) {
          ++outside;
        } else {
          EXPECT_LE(nn[0].distance, r);  // another stored situation is that close
        }
      }
    }
    EXPECT_EQ(inside, 50);
    EXPECT_GT(outside, 40);
  }
  for (std::size_t b = 1; b < answers.size(); ++b) {
    ASSERT_EQ(answers[b].size(), answers[0].size());
    for (std::size_t i = 0; i < answers[0].size(); ++i) {
      EXPECT_EQ(answers[b][i].id, answers[0][i].id) << "query " << i;
      EXPECT_EQ(answers[b][i].distance, answers[0][i].distance) << "query " << i;
    }
  }
}

TEST(KnowledgeBase, EvictsTheOldestAtCapacity) {
  KnowledgeConfig cfg;
  cfg.capacity = 10;
  KnowledgeBase kb(cfg);
  Rng rng(5);
  std::vector<std::uint64_t> ids;
  for (int i = 0; i < 25; ++i) ids.push_back(kb.insert(random_situation(rng)));
  EXPECT_EQ(kb.size(), 10u);
  EXPECT_EQ(kb.evictions(), 15u);
  EXPECT_EQ(kb.find(ids[14]), nullptr);
  EXPECT_NE(kb.find(ids[15]), nullptr);
  // A lookup never returns an evicted situation.
  std::array<Neighbor, 10> out{};
  const std::size_t n = kb.lookup(kb.key_of(*kb.find(ids[20])), 1e9, out);
  EXPECT_EQ(n, 10u);
  for (std::size_t i = 0; i < n; ++i) EXPECT_NE(kb.find(out[i].id), nullptr);
  EXPECT_EQ(out[0].id, ids[20]);
}

TEST(KnowledgeStore, SaveLoadRoundTrip) {
  const auto path = std::filesystem::temp_directory_path() / "strata-test" / "kb-roundtrip.sqlite";
  std::filesystem::remove(path);
  std::filesystem::remove(path.string() + "-wal");
  std::filesystem::remove(path.string() + "-shm");
  KnowledgeConfig cfg;
  KnowledgeBase kb(cfg);
  Rng rng(9);
  for (int i = 0; i < 200; ++i) kb.insert(random_situation(rng, i % 3));
  {
    ExperienceStore store(path.string());
    KnowledgeStore ks(store);
    ks.save(kb);
  }
  ExperienceStore store(path.string());
  KnowledgeStore ks(store);
  EXPECT_EQ(ks.count(), 200);
  KnowledgeBase loaded(cfg);
  EXPECT_EQ(ks.load(loaded), 200u);
  ASSERT_EQ(loaded.size(), kb.size());
  for (std::uint64_t id : kb.order()) {
    const Situation* a = kb.find(id);
    const Situation* b = loaded.find(id);
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(a->robot, b->robot);
    ASSERT_EQ(a->persons.size(), b->persons.size());
    for (std::size_t i = 0; i < a->persons.size(); ++i) {
      EXPECT_EQ(a->persons[i].position, b->persons[i].position);
      EXPECT_EQ(a->persons[i].velocity, b->persons[i].velocity);
    }
    EXPECT_EQ(a->reference, b->reference);
    EXPECT_EQ(a->inputs, b->inputs);
    EXPECT_EQ(a->has_goal, b->has_goal);
    EXPECT_EQ(a->cost, b->cost);
    EXPECT_EQ(kb.key_of(*a), loaded.key_of(*b));
  }
  ks.clear();
  EXPECT_EQ(ks.count(), 0);
}

TEST(KnowledgeStore, CorruptRecordIsAnInputError) {
  ExperienceStore store(":memory:");
  KnowledgeStore ks(store);
  store.exec("INSERT INTO kb_situations (id, cost, record) VALUES (7, 0.0, x'0102')");
  KnowledgeBase kb(KnowledgeConfig{});
  EXPECT_THROW(ks.load(kb), InputError);
  Situation s;
  EXPECT_FALSE(decode_situation(std::vector<std::uint8_t>(16, 0xff), s));
}

// Found by the store_record fuzz target: a goal flag that is neither 0 nor 1
// decoded as true, so the record did not encode back to itself.
TEST(KnowledgeStore, GoalFlagOtherThanZeroOrOneIsCorrupt) {
  Situation s;
  s.reference.emplace_back(0.1, 0.0, 0.0);
  s.inputs.emplace_back(0.5, 0.0);
  s.has_goal = true;
  std::vector<std::uint8_t> bytes = encode_situation(s);
  Situation back;
  ASSERT_TRUE(decode_situation(bytes, back));
  EXPECT_EQ(encode_situation(back), bytes);
  // The flag follows the version, the robot (3), the person count (0), the
  // reference count and the reference (1 x 3).
  const std::size_t flag = 1 + 3 + 1 + 1 + 3;
  const double odd = 5.262466671133e-312;
  std::memcpy(bytes.data() + flag * sizeof(double), &odd, sizeof odd);
  EXPECT_FALSE(decode_situation(bytes, back));
}

}  // namespace
}  // namespace strata
