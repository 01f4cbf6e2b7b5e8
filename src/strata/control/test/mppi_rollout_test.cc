// The vectorised MPPI (mppi_solver.cc) against its previous form, kept here
// as the reference: the same batch in Eigen but a sine and a cosine per
// sample and step, one DistanceField::distance call per point and one
// Rng::normal() per draw. Tolerances: the rotation recurrence, the Taylor
// turn and the vectorised logarithms differ from the C library's sin, cos and
// log by a few ulps, which a 10-step horizon leaves near 1e-15 relative; 1e-12
// leaves room for the few additions after them and fails on any real change.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "strata/control/mpc_solver.h"
#include "strata/control/mppi_solver.h"
#include "strata/control/test/test_problems.h"
#include "strata/core/rng.h"
#include "strata/world/distance_field.h"
#include "strata/world/occupancy_grid.h"

namespace strata {
namespace {

// The solver as it was before the vectorisation (verbatim but for names).
using Batch = Eigen::ArrayXXd;  // rows = samples, columns = time

class ReferenceWorkspace final : public MpcWorkspace {
 public:
  ReferenceWorkspace(const MpcDims& d, int samples, std::uint64_t seed)
      : MpcWorkspace(d),
        k(samples),
        h(d.horizon),
        v(samples, d.horizon),
        w(samples, d.horizon),
        px(samples, d.horizon + 1),
        py(samples, d.horizon + 1),
        phi(samples, d.horizon + 1),
        factor(samples),
        cost(samples),
        violation(samples),
        weight(samples),
        tmp(samples),
        tmp2(samples),
        mean(static_cast<std::size_t>(d.horizon)),
        candidate(static_cast<std::size_t>(d.horizon)),
        brake(static_cast<std::size_t>(d.horizon)),
        rng(seed) {}

  int k, h;
  Batch v, w, px, py, phi;
  Eigen::ArrayXd factor, cost, violation, weight, tmp, tmp2;
  std::vector<RobotInput> mean, candidate, brake;
  Rng rng;
};

class ReferenceMppi final : public MpcSolver {
 public:
  explicit ReferenceMppi(const ControlConfig& c) : MpcSolver("mppi_reference"), cfg_(c.mppi) {}

 public:
  std::unique_ptr<MpcWorkspace> do_make_workspace(const MpcDims& dims) const override {
    return std::make_unique<ReferenceWorkspace>(dims, std::max(cfg_.samples, 2),
                                                static_cast<std::uint64_t>(cfg_.seed));
  }

  void rollout(const MpcProblem& p, ReferenceWorkspace& ws) const {
    const int h = ws.h;
    const double dt = p.config.dt_s, wh = p.config.heading_weight;
    const double rho = p.config.input_rate_weight;
    const double slow2 = p.robot.slow_radius_m * p.robot.slow_radius_m;
    ws.px.col(0) = p.x0[0];
    ws.py.col(0) = p.x0[1];
    ws.phi.col(0) = p.x0[2];
    ws.factor = location_speed_factor(p.z0);
    ws.cost = 0.0;
    ws.violation = 0.0;
    for (int j = 0; j < h; ++j) {
      ws.tmp = ws.factor * dt * ws.v.col(j);
      ws.px.col(j + 1) = ws.px.col(j) + ws.tmp * ws.phi.col(j).sin();
      ws.py.col(j + 1) = ws.py.col(j) + ws.tmp * ws.phi.col(j).cos();
      ws.phi.col(j + 1) = ws.phi.col(j) + ws.factor * dt * ws.w.col(j);
      const RobotState& y = p.reference[static_cast<std::size_t>(j)];
      ws.tmp = ws.phi.col(j + 1) - y[2];
      ws.tmp -=
          2.0 * std::numbers::pi * ((ws.tmp + std::numbers::pi) / (2.0 * std::numbers::pi)).floor();
      ws.cost += (ws.px.col(j + 1) - y[0]).square() + (ws.py.col(j + 1) - y[1]).square() +
                 wh * ws.tmp.square();
      if (rho > 0.0) {
        if (j == 0) {
          ws.cost += rho * ((ws.v.col(0) - p.previous_input[0]).square() +
                            (ws.w.col(0) - p.previous_input[1]).square());
        } else {
          ws.cost += rho * ((ws.v.col(j) - ws.v.col(j - 1)).square() +
                            (ws.w.col(j) - ws.w.col(j - 1)).square());
        }
      }
      ws.factor = 1.0;
      for (const PredictedDisc& f : p.persons) {
        const Vec2& q = f.positions[static_cast<std::size_t>(j + 1)];
        ws.tmp = (ws.px.col(j + 1) - q[0]).square() + (ws.py.col(j + 1) - q[1]).square();
        ws.factor = (ws.tmp < slow2).select(0.5, ws.factor);
        const double dmin = p.robot.radius_m + f.radius_m + p.config.person_margin_m;
        ws.tmp2 = (dmin - ws.tmp.sqrt()).max(0.0);
        ws.violation += ws.tmp2;
      }
      if (p.map) {
        const double need = p.robot.radius_m + p.config.static_margin_m;
        for (int i = 0; i < ws.k; ++i) {
          const double d = p.map->distance(Vec2(ws.px(i, j + 1), ws.py(i, j + 1)));
          if (d < need) ws.violation[i] += need - d;
        }
      }
    }
    if (p.has_goal) {
      ws.tmp =
          ((ws.px.col(h) - p.goal.center[0]).square() + (ws.py.col(h) - p.goal.center[1]).square())
              .sqrt();
      ws.violation += (ws.tmp - p.goal.radius_m).max(0.0);
    }
    ws.cost += cfg_.constraint_penalty * ws.violation;
  }

  MpcHookResult do_solve(const MpcProblem& p, MpcWorkspace& base,
                         std::span<RobotInput> inputs) const override {
    auto& ws = static_cast<ReferenceWorkspace&>(base);
    const int h = ws.h, k = ws.k;
    const RobotInput lo = p.robot.input_min(), hi = p.robot.input_max();
    std::copy(inputs.begin(), inputs.end(), ws.mean.begin());
    // Input-rate bounds: each sample is limited step by step from the applied
    // input (a no-op without acceleration limits, so the draws stay the same).
    const RobotInput step = p.robot.input_step_limit(p.config.dt_s);
    const bool rate_v = std::isfinite(step[0]), rate_w = std::isfinite(step[1]);
    braking_fallback(p, ws.brake);
    MpcHookResult out;
    double best_cost = std::numeric_limits<double>::infinity();
    bool have_best = false;
    for (int it = 0; it < cfg_.iterations; ++it) {
      out.iterations = it + 1;
      for (int j = 0; j < h; ++j) {
        const RobotInput& m = ws.mean[static_cast<std::size_t>(j)];
        // Sample 0 is the mean itself, sample 1 brakes: both always in the batch.
        ws.v(0, j) = m[0];
        ws.w(0, j) = m[1];
        ws.v(1, j) = ws.brake[static_cast<std::size_t>(j)][0];
        ws.w(1, j) = ws.brake[static_cast<std::size_t>(j)][1];
        for (int i = 2; i < k; ++i) {
          ws.v(i, j) = std::clamp(m[0] + cfg_.noise_speed_m_s * ws.rng.normal(), lo[0], hi[0]);
          ws.w(i, j) =
              std::clamp(m[1] + cfg_.noise_turn_rate_rad_s * ws.rng.normal(), lo[1], hi[1]);
        }
        if (rate_v || rate_w) {
          for (int i = 2; i < k; ++i) {
            const double pv = j > 0 ? ws.v(i, j - 1) : p.previous_input[0];
            const double pw = j > 0 ? ws.w(i, j - 1) : p.previous_input[1];
            if (rate_v) {
              ws.v(i, j) =
                  std::clamp(std::clamp(ws.v(i, j), pv - step[0], pv + step[0]), lo[0], hi[0]);
            }
            if (rate_w) {
              ws.w(i, j) =
                  std::clamp(std::clamp(ws.w(i, j), pw - step[1], pw + step[1]), lo[1], hi[1]);
            }
          }
        }
      }
      rollout(p, ws);
      int arg_best = 0;
      const double c_min = ws.cost.minCoeff(&arg_best);
      // Track the best sample with no violation over all iterations.
      for (int i = 0; i < k; ++i) {
        if (ws.violation[i] <= 0.0 && ws.cost[i] < best_cost) {
          best_cost = ws.cost[i];
          have_best = true;
          for (int j = 0; j < h; ++j) {
            ws.candidate[static_cast<std::size_t>(j)] = RobotInput(ws.v(i, j), ws.w(i, j));
          }
        }
      }
      const double lambda = cfg_.temperature * std::max(c_min, 1e-3);
      ws.weight = (-(ws.cost - c_min) / lambda).exp();
      const double total = ws.weight.sum();
      if (!(total > 0.0) || !std::isfinite(total)) break;
      for (int j = 0; j < h; ++j) {
        RobotInput m((ws.weight * ws.v.col(j)).sum() / total,
                     (ws.weight * ws.w.col(j)).sum() / total);
        ws.mean[static_cast<std::size_t>(j)] = m.cwiseMax(lo).cwiseMin(hi);
      }
      // A weighted mean of rate-feasible samples is rate-feasible; this
      // removes round-off only.
      if (rate_v || rate_w) make_rate_feasible(p, ws.mean);
    }
    const MpcEvaluation ev = evaluate(p, ws.mean, {}, {});
    const bool mean_ok = ev.finite && ev.max_violation <= 1e-9;
    if (mean_ok && (!have_best || ev.cost <= best_cost)) {
      std::copy(ws.mean.begin(), ws.mean.end(), inputs.begin());
      out.claims_feasible = true;
    } else if (have_best) {
      const MpcEvaluation eb = evaluate(p, ws.candidate, {}, {});
      std::copy(ws.candidate.begin(), ws.candidate.end(), inputs.begin());
      out.claims_feasible = eb.finite && eb.max_violation <= 1e-9;
    } else {
      std::copy(ws.mean.begin(), ws.mean.end(), inputs.begin());
      out.claims_feasible = false;
    }
    // A sampling method has no optimality test; a full budget counts as done.
    out.converged = out.claims_feasible;
    return out;
  }

  MppiSolverConfig cfg_;
};

// A room of 6 m x 6 m (5 cm cells) with a pillar, rotated, so that the map
// term, the border and the grid's rotation are all exercised.
DistanceField test_room() {
  OccupancyGrid g(120, 120, 0.05, GridOrigin{-3.0, -1.5, 0.3});
  for (int y = 0; y < 120; ++y) {
    for (int x = 0; x < 120; ++x) {
      const bool wall = x == 0 || y == 0 || x == 119 || y == 119;
      const bool pillar = x >= 62 && x < 72 && y >= 28 && y < 36;
      g.set(x, y, wall || pillar ? CellState::kOccupied : CellState::kFree);
    }
  }
  return DistanceField(g);
}

MpcProblem problem(std::uint64_t seed, const DistanceField* map) {
  MpcProblem p = test::random_problem(seed);
  p.map = map;
  Rng rng(seed + 100);
  // A second person standing close to the path: the speed guard (z2) switches.
  p.persons.push_back(
      test::standing_person(Vec2(rng.uniform(-0.3, 0.3), rng.uniform(0.4, 1.0)), p.horizon()));
  p.config.input_rate_weight = 0.1;
  p.has_goal = seed % 2 == 0;
  p.goal.center = p.reference.back().head<2>();
  p.goal.radius_m = 0.3;
  p.previous_input = RobotInput(0.2, -0.1);
  return p;
}

void random_inputs(Rng& rng, double turn_max, mppi_detail::RolloutBatch& b, Batch& v, Batch& w) {
  for (int j = 0; j < b.h; ++j) {
    for (int i = 0; i < b.k; ++i) {
      b.v(i, j) = rng.uniform(-0.2, 1.0);
      b.w(i, j) = rng.uniform(-turn_max, turn_max);
    }
  }
  v = b.v;
  w = b.w;
}

void expect_close(const Eigen::ArrayXXd& a, const Eigen::ArrayXXd& b, double tol) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  const double scale = std::max(1.0, b.abs().maxCoeff());
  EXPECT_LE((a - b).abs().maxCoeff(), tol * scale);
}

TEST(MppiRollout, MatchesThePreviousRolloutSampleBySample) {
  const DistanceField room = test_room();
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    // Turn rates within the Taylor branch (|δ| ≤ 0.5 rad) and beyond it.
    for (const double turn_max : {1.5, 8.0}) {
      SCOPED_TRACE(testing::Message() << "seed " << seed << ", |w| <= " << turn_max);
      const MpcProblem p = problem(seed, &room);
      const MpcDims d = dims_of(p);
      ControlConfig cfg;
      ReferenceWorkspace ref(d, 256, 1);
      mppi_detail::RolloutBatch b(256, d.horizon);
      Rng rng(seed);
      random_inputs(rng, turn_max, b, ref.v, ref.w);
      ReferenceMppi(cfg).rollout(p, ref);
      mppi_detail::rollout(p, cfg.mppi.constraint_penalty, b);
      expect_close(b.px, ref.px, 1e-12);
      expect_close(b.py, ref.py, 1e-12);
      expect_close(b.phi, ref.phi, 1e-12);
      expect_close(b.violation, ref.violation, 1e-12);
      expect_close(b.cost, ref.cost, 1e-12);
      // The problems reach the walls, the persons and the slow radius.
      EXPECT_GT((ref.violation > 0.0).count(), 0);
    }
  }
}

TEST(MppiRollout, NormalPairsAreRngNormalsInTheirOrder) {
  Rng a(42), b(42);
  std::vector<double> first(999), second(999), s(999);
  mppi_detail::normal_pairs(a, first, second, s);
  for (std::size_t q = 0; q < first.size(); ++q) {
    const double x = b.normal(), y = b.normal();
    EXPECT_NEAR(first[q], x, 1e-14 * std::max(1.0, std::abs(x))) << q;
    EXPECT_NEAR(second[q], y, 1e-14 * std::max(1.0, std::abs(y))) << q;
  }
  // The same draws consumed: both generators go on alike.
  EXPECT_EQ(a.next_u64(), b.next_u64());
}

// Whole solves, one workspace carried over several problems as a controller
// does: the same inputs as the previous solver's, with and without the rate
// bounds.
TEST(MppiRollout, SolvesMatchThePreviousSolver) {
  const DistanceField room = test_room();
  for (const bool rate_limits : {true, false}) {
    ControlConfig cfg;
    cfg.mppi.samples = 300;
    auto fast = make_mpc_solver("mppi", cfg);
    ReferenceMppi reference(cfg);
    std::unique_ptr<MpcWorkspace> ws_fast, ws_ref;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      SCOPED_TRACE(testing::Message() << "seed " << seed << ", rate limits " << rate_limits);
      MpcProblem p = problem(seed, &room);
      if (!rate_limits) {
        p.robot.accel_limit_m_s2 = std::numeric_limits<double>::infinity();
        p.robot.turn_accel_limit_rad_s2 = std::numeric_limits<double>::infinity();
      }
      const MpcResult a = fast->solve(p, {}, ws_fast);
      const MpcResult r = reference.solve(p, {}, ws_ref);
      EXPECT_EQ(a.status, r.status);
      EXPECT_EQ(a.iterations, r.iterations);
      ASSERT_EQ(a.inputs.size(), r.inputs.size());
      for (std::size_t j = 0; j < a.inputs.size(); ++j) {
        EXPECT_NEAR(a.inputs[j][0], r.inputs[j][0], 1e-9) << j;
        EXPECT_NEAR(a.inputs[j][1], r.inputs[j][1], 1e-9) << j;
      }
      EXPECT_NEAR(a.cost, r.cost, 1e-9 * std::max(1.0, r.cost));
    }
  }
}

}  // namespace
}  // namespace strata
