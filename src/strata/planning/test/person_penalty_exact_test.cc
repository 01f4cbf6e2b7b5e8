// The space-time occupancy (PersonOccupancy) against the straightforward
// computation it replaced: every state tested against every person at every
// step. Plans depend on the penalties' exact values, so they must agree to
// the last bit.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "strata/planning/person_penalty.h"
#include "strata/scenario/scenario.h"

namespace strata {
namespace {

// The reference: for every step, the persons' positions at four instants,
// then every cell's centre tested against each of them.
StepPenalties reference_person_penalties(const Abstraction& abstraction,
                                         std::span<const RouteForecast> forecasts, double cost,
                                         double margin_m) {
  const TransitionSystem& ts = abstraction.system();
  if (forecasts.empty() || cost == 0.0) return {};
  int steps = static_cast<int>(forecasts[0].positions.size());
  for (const RouteForecast& f : forecasts)
    steps = std::min(steps, static_cast<int>(f.positions.size()));
  const double step_ratio = abstraction.params().primitive_time_s;
  StepPenalties pen(steps, ts.num_states());
  const int bins = abstraction.is_lattice() ? 1 : abstraction.params().heading_bins;
  constexpr int kInstants = 4;
  for (int k = 1; k < steps; ++k) {
    std::vector<Vec2> points;
    std::vector<double> reaches;
    for (const RouteForecast& f : forecasts) {
      const double reach = f.radius_m + abstraction.robot().radius_m + margin_m;
      for (int j = 1; j <= kInstants; ++j) {
        const double t = ((k - 1) + static_cast<double>(j) / kInstants) * step_ratio / f.step_s;
        const int i0 =
            std::min(static_cast<int>(std::floor(t)), static_cast<int>(f.positions.size()) - 1);
        const int i1 = std::min(i0 + 1, static_cast<int>(f.positions.size()) - 1);
        const double w = std::clamp(t - i0, 0.0, 1.0);
        points.push_back((1 - w) * f.positions[i0] + w * f.positions[i1]);
        reaches.push_back(reach);
      }
    }
    for (int rank = 0; rank < abstraction.num_drivable_cells(); ++rank) {
      const Vec2 c = abstraction.state_center(rank * bins);
      bool occupied = false;
      for (std::size_t i = 0; i < points.size() && !occupied; ++i) {
        occupied = (points[i] - c).norm() < reaches[i];
      }
      if (occupied) {
        for (int h = 0; h < bins; ++h) pen.add(k, rank * bins + h, cost);
      }
    }
  }
  return pen;
}

// Bit for bit, every step and state; returns how many entries are non-zero.
int expect_identical(const StepPenalties& want, const StepPenalties& got) {
  EXPECT_EQ(want.steps(), got.steps());
  EXPECT_EQ(want.num_states(), got.num_states());
  if (want.steps() != got.steps() || want.num_states() != got.num_states()) return 0;
  int nonzero = 0;
  for (int k = 0; k < want.steps(); ++k) {
    const float* a = want.row(k);
    const float* b = got.row(k);
    EXPECT_EQ(std::memcmp(a, b, sizeof(float) * static_cast<std::size_t>(want.num_states())), 0)
        << "step " << k;
    for (int s = 0; s < want.num_states(); ++s) nonzero += a[s] != 0.0f;
  }
  return nonzero;
}

// The kinds of forecast the planning layer is given: the scenario's persons
// walking their routes (the oracle, in steps of T), tracks' constant-velocity
// forecasts on an uneven time axis resampled to T (the executive's), persons
// standing still on the ways, and a forecast in half-steps of T.
std::vector<RouteForecast> kitchen_forecasts(const Scenario& sc, double step, int steps) {
  std::vector<RouteForecast> out;
  for (const PersonSpec& p : sc.persons) {
    out.push_back(forecast_route(p.route, p.loop, 0.5 * (p.speed_min_m_s + p.speed_max_m_s),
                                 0.5 * (p.dwell_min_s + p.dwell_max_s), p.radius_m, step, steps));
  }
  const Vec2 at[] = {{1.3, 2.1}, {3.7, 0.9}, {2.2, 3.4}};
  const Vec2 velocity[] = {{0.6, -0.2}, {-0.3, 0.45}, {0.05, -0.7}};
  for (int i = 0; i < 3; ++i) {
    RouteForecast f{.positions = {}, .step_s = step, .radius_m = 0.2 + 0.05 * i};
    double t = 0.0;
    for (int k = 0; k <= steps; ++k) {
      f.positions.push_back(at[i] + velocity[i] * std::min(t, 12.0));
      t += 0.37 * step + 0.11 * (k % 3);
    }
    out.push_back(std::move(f));
  }
  for (const Vec2& w : {Vec2{2.0, 1.5}, Vec2{2.35, 1.5}, Vec2{0.4, 0.4}}) {
    out.push_back({.positions = std::vector<Vec2>(steps + 1, w), .step_s = step, .radius_m = 0.25});
  }
  out.push_back(
      forecast_route(sc.persons.front().route, true, 0.8, 0.5, 0.3, 0.5 * step, 2 * steps + 3));
  return out;
}

TEST(PersonOccupancy, KitchenLatticePenaltiesAreTheReferencesToTheLastBit) {
  const Scenario sc = builtin_kitchen();
  ASSERT_GE(sc.persons.size(), 2u);
  const Abstraction ab(sc.distance_field, sc.robot, AbstractionParams::from(sc.planning),
                       lattice_seeds(sc.robot_start, sc.places));
  ASSERT_TRUE(ab.is_lattice());
  const double step = ab.params().primitive_time_s;
  const std::vector<RouteForecast> forecasts = kitchen_forecasts(sc, step, 40);
  for (double margin : {0.0, sc.planning.person_margin_m, 0.4}) {
    const StepPenalties want =
        reference_person_penalties(ab, forecasts, sc.planning.person_penalty, margin);
    const StepPenalties got = person_penalties(ab, forecasts, sc.planning.person_penalty, margin);
    // Not vacuous: the persons cover a good part of the kitchen over time.
    EXPECT_GT(expect_identical(want, got), 500) << "margin " << margin;
  }
}

TEST(PersonOccupancy, KitchenGridPenaltiesAreTheReferencesToTheLastBit) {
  const Scenario sc = builtin_kitchen();
  AbstractionParams grid = AbstractionParams::from(sc.planning);
  grid.kind = "grid";
  const Abstraction ab(sc.distance_field, sc.robot, grid);
  ASSERT_FALSE(ab.is_lattice());
  const std::vector<RouteForecast> forecasts =
      kitchen_forecasts(sc, ab.params().primitive_time_s, 30);
  // A cost that is not a float: the table's rounding must be the same too.
  const StepPenalties want = reference_person_penalties(ab, forecasts, 3.3, 0.1);
  EXPECT_GT(expect_identical(want, person_penalties(ab, forecasts, 3.3, 0.1)), 500);
}

TEST(PersonOccupancy, ReplacingOneForecastGivesWhatAssigningAllGives) {
  const Scenario sc = builtin_kitchen();
  const Abstraction ab(sc.distance_field, sc.robot, AbstractionParams::from(sc.planning),
                       lattice_seeds(sc.robot_start, sc.places));
  const double step = ab.params().primitive_time_s;
  std::vector<RouteForecast> forecasts = kitchen_forecasts(sc, step, 25);
  PersonOccupancy occupancy(ab, sc.planning.person_margin_m);
  occupancy.assign(forecasts);
  ASSERT_EQ(occupancy.size(), forecasts.size());
  // One tracked person moved: only its forecast is recomputed.
  RouteForecast& moved = forecasts[sc.persons.size()];
  for (Vec2& p : moved.positions) p += Vec2(0.3, -0.15);
  occupancy.set(sc.persons.size(), moved);
  const StepPenalties want =
      reference_person_penalties(ab, forecasts, 5.0, sc.planning.person_margin_m);
  EXPECT_GT(expect_identical(want, occupancy.penalties(5.0)), 200);
  // A shorter forecast appended shortens the table.
  forecasts.push_back(forecast_route(sc.persons.back().route, false, 1.0, 0.0, 0.25, step, 10));
  occupancy.set(occupancy.size(), forecasts.back());
  EXPECT_EQ(occupancy.steps(), 11);
  expect_identical(reference_person_penalties(ab, forecasts, 5.0, sc.planning.person_margin_m),
                   occupancy.penalties(5.0));
  EXPECT_THROW(occupancy.set(occupancy.size() + 1, forecasts.back()), std::out_of_range);
}

TEST(PersonOccupancy, FarAndUndefinedPositionsOccupyNothing) {
  const Scenario sc = builtin_kitchen();
  const Abstraction ab(sc.distance_field, sc.robot, AbstractionParams::from(sc.planning),
                       lattice_seeds(sc.robot_start, sc.places));
  const double nan = std::nan("");
  const RouteForecast forecasts[] = {
      {.positions = std::vector<Vec2>(6, Vec2{-1e12, 3e15}), .step_s = 2.0, .radius_m = 0.25},
      {.positions = std::vector<Vec2>(6, Vec2{nan, 1.0}), .step_s = 2.0, .radius_m = 0.25}};
  const StepPenalties want = reference_person_penalties(ab, forecasts, 5.0, 0.1);
  EXPECT_EQ(expect_identical(want, person_penalties(ab, forecasts, 5.0, 0.1)), 0);
  EXPECT_EQ(want.steps(), 6);
}

}  // namespace
}  // namespace strata
