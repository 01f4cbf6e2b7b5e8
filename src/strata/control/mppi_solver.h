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

#include "strata/control/mpc_solver.h"

namespace strata {

std::unique_ptr<MpcSolver> make_mppi_solver(const ControlConfig& config);

}  // namespace strata
