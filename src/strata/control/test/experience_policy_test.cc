#include "strata/control/experience_policy.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "strata/knowledge/knowledge_store.h"
#include "test_problems.h"

namespace strata {
namespace {

// The same situation on a map far from the origin (UTM-sized coordinates)
// has the same key: positions are taken relative to the map.
TEST(ExperienceGuidedMpc, SituationKeysDoNotDependOnWhereTheMapLies) {
  const OccupancyGrid near(40, 40, 0.1, {0.0, 0.0, 0.0});
  const OccupancyGrid far(40, 40, 0.1, {5.0e6, 4.0e6, 0.0});
  const DistanceField near_field(near), far_field(far);
  MpcProblem a = test::random_problem(3);
  a.map = &near_field;
  a.has_goal = true;
  a.goal.center = Vec2(1.5, 2.5);
  MpcProblem b = a;
  b.map = &far_field;
  const Vec2 shift(5.0e6, 4.0e6);
  b.x0.head<2>() += shift;
  for (RobotState& y : b.reference) y.head<2>() += shift;
  for (PredictedDisc& f : b.persons) {
    for (Vec2& q : f.positions) q += shift;
  }
  b.goal.center += shift;
  KnowledgeBase kb(KnowledgeConfig{});
  const SituationKey ka = kb.key_of(situation_of(a, {}, 0.0));
  const SituationKey kb_far = kb.key_of(situation_of(b, {}, 0.0));
  EXPECT_LT(key_distance(ka, kb_far), 1e-6);
  const Situation s = situation_of(b, {}, 0.0);
  EXPECT_NEAR(s.robot[0], a.x0[0], 1e-9);
  EXPECT_NEAR(s.goal[1], 2.5, 1e-9);
}

TEST(ExperienceGuidedMpc, SecondPassHitsWithoutOptimising) {
  auto native = make_mpc_solver("native", ControlConfig{});
  KnowledgeBase kb(KnowledgeConfig{});
  ExperienceGuidedMpc mpc(*native, kb);
  MpcResult r;
  for (std::uint64_t s = 1; s <= 6; ++s) {
    EXPECT_EQ(mpc.solve(test::random_problem(s), {}, r).outcome, KbOutcome::kCold);
  }
  const std::size_t stored = kb.size();
  EXPECT_GE(stored, 5u);
  int hits = 0;
  for (std::uint64_t s = 1; s <= 6; ++s) {
    const MpcProblem p = test::random_problem(s);
    const KbStepResult k = mpc.solve(p, {}, r);
    if (k.outcome == KbOutcome::kHit) {
      ++hits;
      EXPECT_EQ(r.iterations, 0);
      EXPECT_TRUE(r.ok());
      // A hit is verified by exact simulation like any solver's answer.
      EXPECT_LE(evaluate(p, r.inputs, {}, {}).max_violation, 1e-6);
      EXPECT_TRUE(inputs_within_bounds(p, r.inputs));
    }
  }
  EXPECT_EQ(hits, static_cast<int>(stored));
}

TEST(ExperienceGuidedMpc, InvalidatedExperienceIsOnlyAWarmStart) {
  auto native = make_mpc_solver("native", ControlConfig{});
  // A similarity ball wide enough for the moved person below (the default
  // is smaller).
  KnowledgeConfig wide;
  wide.max_distance = 0.5;
  KnowledgeBase kb(wide);
  ExperienceGuidedMpc mpc(*native, kb);
  MpcResult r;
  MpcProblem p = test::straight_problem(0.8);
  p.persons.push_back(test::standing_person(Vec2(3.0, 3.0), p.horizon()));
  p.persons.push_back(test::standing_person(Vec2(0.7, 1.0), p.horizon()));
  mpc.solve(p, {}, r);
  ASSERT_TRUE(r.ok());
  // The person has stepped 0.45 m towards the path: similar (within
  // max_distance), but the stored inputs now drive too close.
  MpcProblem q = p;
  q.persons[1] = test::standing_person(Vec2(0.25, 1.0), q.horizon());
  const KbStepResult k = mpc.solve(q, {}, r);
  EXPECT_EQ(k.outcome, KbOutcome::kWarm);
  if (r.ok()) {
    EXPECT_LE(evaluate(q, r.inputs, {}, {}).max_violation, 1e-6);
  }
}

// When the nearest stored situation fails the hit test, a farther one
// within the ball that passes it is a hit (knowledge_base.candidates); with
// one candidate the same lookup is only a warm start.
TEST(ExperienceGuidedMpc, AFartherCandidateThatPassesIsAHit) {
  auto native = make_mpc_solver("native", ControlConfig{});
  const auto outcome = [&](int candidates) {
    KnowledgeConfig c;
    c.candidates = candidates;
    KnowledgeBase kb(c);
    ExperienceGuidedMpc mpc(*native, kb);
    MpcResult r;
    MpcProblem p = test::straight_problem(0.8);
    p.persons.push_back(test::standing_person(Vec2(3.0, 3.0), p.horizon()));
    // Stored: the answer to a problem a centimetre away ...
    MpcProblem beside = p;
    beside.persons[0] = test::standing_person(Vec2(3.0, 3.01), p.horizon());
    mpc.solve(beside, {}, r);
    EXPECT_TRUE(r.ok());
    // ... and, nearer (the very same key), inputs that do not keep their
    // promise: standing still costs more than the 0 they claim.
    kb.insert(situation_of(
        p, std::vector<RobotInput>(static_cast<std::size_t>(p.horizon()), RobotInput::Zero()),
        0.0));
    const KbStepResult k = mpc.solve(p, {}, r, false);
    if (k.outcome == KbOutcome::kHit) {
      EXPECT_LE(evaluate(p, r.inputs, {}, {}).max_violation, 1e-6);
      EXPECT_GT(k.distance, 0.0);  // not the nearest
    }
    return k.outcome;
  };
  EXPECT_EQ(outcome(1), KbOutcome::kWarm);
  EXPECT_EQ(outcome(10), KbOutcome::kHit);
}

TEST(ExperienceGuidedMpc, ASecondRunStartsWithTheFirstRunsExperience) {
  const auto path = std::filesystem::temp_directory_path() / "strata-test" / "kb-runs.sqlite";
  std::filesystem::remove(path);
  std::filesystem::remove(path.string() + "-wal");
  std::filesystem::remove(path.string() + "-shm");
  auto native = make_mpc_solver("native", ControlConfig{});
  MpcResult r;
  {  // first run
    KnowledgeBase kb(KnowledgeConfig{});
    ExperienceGuidedMpc mpc(*native, kb);
    for (std::uint64_t s = 1; s <= 4; ++s) mpc.solve(test::random_problem(s), {}, r);
    ExperienceStore store(path.string());
    KnowledgeStore(store).save(kb);
  }
  ExperienceStore store(path.string());
  KnowledgeBase kb(KnowledgeConfig{});
  EXPECT_GE(KnowledgeStore(store).load(kb), 3u);
  ExperienceGuidedMpc mpc(*native, kb);
  EXPECT_EQ(mpc.solve(test::random_problem(2), {}, r).outcome, KbOutcome::kHit);
}

}  // namespace
}  // namespace strata
