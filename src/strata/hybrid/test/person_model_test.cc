#include "strata/hybrid/person_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "strata/hybrid/person.h"
#include "strata/world/distance_field.h"
#include "strata/world/occupancy_grid.h"

namespace strata {
namespace {

PersonParams walker(const std::string& model, Vec2 from, Vec2 to) {
  return PersonParams{.name = "p",
                      .radius_m = 0.25,
                      .route = {from, to},
                      .loop = false,
                      .speed_min_m_s = 1.0,
                      .speed_max_m_s = 1.0,
                      .dwell_min_s = 0.0,
                      .dwell_max_s = 0.0,
                      .skip_probability = 0.0,
                      .turn_back_probability = 0.0,
                      .pace_change_mean_s = 0.0,
                      .model = model,
                      .sees_robot = 1.0};
}

// An 8 m x 4 m room, walls 0.1 m thick around it and a wall across x = 4,
// closed or with a 1.2 m door (y 1.4 to 2.6): without it, a target on the
// far side cannot be reached.
OccupancyGrid walled_room(bool gap) {
  OccupancyGrid g(160, 80, 0.05);
  for (int x = 0; x < 160; ++x) {
    for (int y = 0; y < 80; ++y) {
      const bool border = x < 2 || y < 2 || x >= 158 || y >= 78;
      const bool wall = x >= 79 && x <= 81 && !(gap && y >= 28 && y < 52);
      if (border || wall) g.set(x, y, CellState::kOccupied);
    }
  }
  return g;
}

TEST(PersonModels, RegistryListsTheModelsSortedAndRejectsUnknownNames) {
  const std::vector<std::string> names = person_model_names();
  EXPECT_EQ(names, (std::vector<std::string>{"recorded", "route", "social_force", "stop_and_go"}));
  EXPECT_EQ(route_person_model_names(),
            (std::vector<std::string>{"route", "social_force", "stop_and_go"}));
  for (const std::string& n : names) {
    PersonParams p = walker(n, Vec2(0, 0), Vec2(1, 0));
    if (n == kRecordedPersonModel) p.recording = {.times_s = {0.0}, .positions = {Vec2(0, 0)}};
    EXPECT_EQ(make_person_model(p)->name(), n);
  }
  // A recorded person needs its recording.
  EXPECT_THROW(make_person_model(walker("recorded", Vec2(0, 0), Vec2(1, 0))),
               std::invalid_argument);
  EXPECT_THROW(make_person_model(walker("teleport", Vec2(0, 0), Vec2(1, 0))),
               std::invalid_argument);
  EXPECT_THROW(PersonAutomaton(walker("teleport", Vec2(0, 0), Vec2(1, 0)), Rng(1)),
               std::invalid_argument);
}

TEST(SocialForce, NeverPassesThroughAWallItIsDrivenAgainst) {
  const OccupancyGrid grid = walled_room(false);
  const DistanceField field(grid);
  // From the west half towards a waypoint behind the wall, at 1.5 m/s.
  PersonParams p = walker("social_force", Vec2(1.0, 2.0), Vec2(7.0, 2.1));
  p.speed_min_m_s = p.speed_max_m_s = 1.5;
  PersonAutomaton person(p, Rng(3));
  const PersonSurroundings env{.walls = &field};
  double min_clearance = std::numeric_limits<double>::infinity();
  double max_x = 0.0;
  for (int k = 0; k < 600; ++k) {
    person.step(0.1, env);
    min_clearance = std::min(min_clearance, field.clearance(person.position(), p.radius_m));
    max_x = std::max(max_x, person.position().x());
  }
  EXPECT_GE(min_clearance, 0.0);
  EXPECT_LT(max_x, 4.0);
  EXPECT_GT(max_x, 3.0);  // it did walk up to the wall
}

TEST(SocialForce, FindsTheGapAndStaysClearOfTheWalls) {
  const OccupancyGrid grid = walled_room(true);
  const DistanceField field(grid);
  // Route through the gap's middle (y = 2.0); the waypoint beyond it is off
  // the straight line, so the walls push.
  PersonParams p = walker("social_force", Vec2(1.0, 0.8), Vec2(4.0, 2.0));
  p.route.push_back(Vec2(7.0, 3.2));
  PersonAutomaton person(p, Rng(4));
  const PersonSurroundings env{.walls = &field};
  double min_clearance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 300; ++k) {
    person.step(0.1, env);
    min_clearance = std::min(min_clearance, field.clearance(person.position(), p.radius_m));
  }
  EXPECT_GE(min_clearance, 0.0);
  EXPECT_LT((person.position() - Vec2(7.0, 3.2)).norm(), 0.5);  // the arrival area
}

// Two persons walking head-on along the same line.
double head_on_min_distance(const std::string& model) {
  PersonAutomaton a(walker(model, Vec2(0, 0), Vec2(10, 0)), Rng(1));
  PersonAutomaton b(walker(model, Vec2(10, 0), Vec2(0, 0)), Rng(2));
  double nearest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 150; ++k) {
    const PersonBody ba{a.position(), a.velocity(), 0.25};
    const PersonBody bb{b.position(), b.velocity(), 0.25};
    a.step(0.1, PersonSurroundings{.others = std::span<const PersonBody>(&bb, 1)});
    b.step(0.1, PersonSurroundings{.others = std::span<const PersonBody>(&ba, 1)});
    nearest = std::min(nearest, (a.position() - b.position()).norm());
  }
  return nearest;
}

TEST(SocialForce, PersonsWalkingHeadOnPassEachOtherRouteWalkersWalkThrough) {
  EXPECT_LT(head_on_min_distance("route"), 0.1);
  EXPECT_GT(head_on_min_distance("social_force"), 0.5);  // two 0.25 m bodies apart
}

// A person walking past a robot that stands on its way.
double robot_min_distance(double sees_robot) {
  PersonParams p = walker("social_force", Vec2(0, 0), Vec2(10, 0));
  p.sees_robot = sees_robot;
  PersonAutomaton person(p, Rng(5));
  const PersonBody robot{Vec2(5, 0.05), Vec2::Zero(), 0.3};
  double nearest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 150; ++k) {
    person.step(0.1, PersonSurroundings{.robot = robot});
    nearest = std::min(nearest, (person.position() - robot.position).norm());
  }
  return nearest;
}

TEST(SocialForce, APersonWhoSeesTheRobotKeepsClearOneWhoDoesNotWalksIntoIt) {
  EXPECT_GT(robot_min_distance(1.0), 0.55);  // the bodies (0.25 + 0.3) never touch
  EXPECT_LT(robot_min_distance(0.0), 0.1);
}

TEST(SocialForce, SeesTheRobotIsDrawnOncePerPersonWithItsProbability) {
  PersonParams p = walker("social_force", Vec2(0, 0), Vec2(10, 0));
  p.sees_robot = 0.8;
  int sees = 0;
  for (std::uint64_t seed = 0; seed < 1000; ++seed) {
    PersonAutomaton person(p, Rng(seed));
    const bool first = person.sees_robot();
    person.step(0.1);
    EXPECT_EQ(person.sees_robot(), first);
    sees += first ? 1 : 0;
  }
  EXPECT_NEAR(sees / 1000.0, 0.8, 0.05);  // 4 standard deviations of a binomial
  p.sees_robot = 0.0;
  EXPECT_FALSE(PersonAutomaton(p, Rng(1)).sees_robot());
}

TEST(StopAndGo, StandsWhileTheRobotIsCloseInFrontAndWalksOnOnceItHasPassed) {
  PersonParams p = walker("stop_and_go", Vec2(0, 0), Vec2(10, 0));
  p.alert_distance_m = 1.0;
  PersonAutomaton person(p, Rng(6));
  PersonBody robot{Vec2(4.0, 0.0), Vec2::Zero(), 0.3};
  const auto step = [&] { person.step(0.1, PersonSurroundings{.robot = robot}); };
  for (int k = 0; k < 60; ++k) step();
  // Stopped where the bodies are 1.0 m apart (within one step of it).
  EXPECT_EQ(person.location(), PersonLocation::kStand);
  const double gap = (robot.position - person.position()).norm() - 0.55;
  EXPECT_LE(gap, 1.0);
  EXPECT_GT(gap, 0.9);
  const Vec2 stood = person.position();
  for (int k = 0; k < 50; ++k) step();
  EXPECT_EQ(person.position(), stood);
  // The robot crosses in front and is then behind the person: it walks on.
  robot.position = Vec2(stood.x() - 1.0, 0.0);
  step();
  step();
  EXPECT_EQ(person.location(), PersonLocation::kWalk);
  EXPECT_GT(person.position().x(), stood.x());
  // A robot beside the way, outside the alert distance, does not stop it.
  robot.position = Vec2(person.position().x() + 2.0, 2.0);
  for (int k = 0; k < 10; ++k) step();
  EXPECT_EQ(person.location(), PersonLocation::kWalk);
}

TEST(PersonAutomaton, StartAtWalksOnFromThePointTowardsTheGivenWaypoint) {
  PersonParams p = walker("route", Vec2(0, 0), Vec2(4, 0));
  PersonAutomaton person(p, Rng(1));
  person.start_at(Vec2(2, 0), 1);
  EXPECT_EQ(person.location(), PersonLocation::kWalk);
  for (int k = 0; k < 30; ++k) person.step(0.1);
  EXPECT_EQ(person.position(), Vec2(4, 0));
  EXPECT_THROW(person.start_at(Vec2(0, 0), 2), std::invalid_argument);
}

}  // namespace
}  // namespace strata
