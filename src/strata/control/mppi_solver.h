#pragma once
/// @file
/// The sampling solver of the MPPI family (model predictive path integral,
/// Williams et al.).
///
/// The paper's sequential scheme, realised as: the optimiser proposes K input
/// sequences at once (the current mean plus Gaussian noise, clamped to the
/// input box), the automaton and the persons are simulated for the whole batch
/// (structure of arrays in Eigen: rows = samples, columns = time steps; only
/// time is looped, each step updates every sample), J plus a penalty per
/// metre of constraint violation is evaluated per sample, and the mean is
/// replaced by the softmin-weighted average, w_k ∝ exp(−(J_k − J_min)/λ) with
/// λ = temperature·max(J_min, 10⁻³); iterate `iterations` times.
///
/// The batch is laid out for the vector unit (all loops run over the samples
/// of one time step, contiguous in memory): the heading's sine and cosine
/// follow the exact rotation recurrence (sin, cos of φ + δ from those of φ and
/// of the step's δ = factor·Δt·ω, a short Taylor polynomial while |δ| ≤ 0.5
/// rad, where it is exact to double rounding), the map is sampled with the
/// grid's rotation computed once per solve, and the noise is drawn in one
/// pass per iteration (the same Marsaglia pairs from the same stream as
/// Rng::normal(), their logarithms taken together). Nothing is allocated per
/// solve. The loops need nothing beyond the x86-64 baseline (SSE2) and the
/// build type's -O2/-O3; the answers equal those of one sample, step and
/// sine at a time to about 1e-15 relative (control/test/mppi_rollout_test.cc).
///
/// Locations (z1/z2): every sample is rolled out with the exact guard per
/// step (a speed factor column of 1 or 0.5 per sample), so each rollout is an
/// exact simulation of the automaton.
///
/// Sampling cannot enforce constraints; the returned sequence is the weighted
/// mean if its exact simulation is feasible and not worse than the best
/// feasible sample, else that sample; feasibility is only claimed after exact
/// verification. Noise comes from the solver's own strata::Rng stream (seeded
/// by `control.mppi.seed`), so runs are reproducible.

#include <memory>
#include <span>

#include "strata/control/mpc_solver.h"
#include "strata/core/rng.h"

namespace strata {

std::unique_ptr<MpcSolver> make_mppi_solver(const ControlConfig& config);

/// The solver's parts, for the tests that hold them to a sample-at-a-time
/// reference.
namespace mppi_detail {

/// A batch of rollouts: rows = samples, columns = time steps.
struct RolloutBatch {
  RolloutBatch(int samples, int horizon);
  int k, h;
  Eigen::ArrayXXd v, w;            ///< inputs, k × h (set by the caller)
  Eigen::ArrayXXd px, py, phi;     ///< states, k × (h + 1)
  Eigen::ArrayXd cost, violation;  ///< J + penalty·violation, and the violation (m)
  Eigen::ArrayXd factor, sin_phi, cos_phi, sin_d, cos_d, tmp, tmp2, dx, dy;  // scratch
};

/// Simulates every sample of `b` on `p` and sets its cost and violation.
void rollout(const MpcProblem& p, double constraint_penalty, RolloutBatch& b);

/// Standard normals in the order Rng::normal() returns them from a state
/// without a spare, in pairs: first[q] and second[q] are the q-th accepted
/// Marsaglia pair (u·m, v·m). All three spans have the same size; `s` is scratch.
void normal_pairs(Rng& rng, std::span<double> first, std::span<double> second, std::span<double> s);

}  // namespace mppi_detail

}  // namespace strata
