#pragma once
/// @file
/// The paper's robot as a HybridAutomaton (SPEC §1.3): X = R^3 with
/// x = (x1, x2, φ), U = [u_min, u_max] ⊂ R^2 with u = (v, ω), locations
///
///   z1 "z1" (kitchen):        x⁺ = x + (sin φ·u1, cos φ·u1, u2)ᵀ·Δt,   inv: no person within
///   r_slow z2 "z2" (near a person):  x⁺ = x + 0.5·(sin φ·u1, cos φ·u1, u2)ᵀ·Δt, inv: a person
///   within r_slow
///
/// and the transitions z1 → z2 (guard: near_any_person) and z2 → z1 (its
/// negation), both without reset. The flows are robot_flow() of robot.h.
/// The guards read the shared variable kPersonPositionsVar: the persons'
/// positions flattened as (p1x, p1y, p2x, p2y, ...); absent means no persons.

#include <span>
#include <vector>

#include "strata/hybrid/automaton.h"
#include "strata/hybrid/robot.h"

namespace strata {

/// Name of the shared variable holding the persons' positions.
inline constexpr const char* kPersonPositionsVar = "person_positions";

/// Location ids of the robot automaton (the RobotLocation values).
inline constexpr LocationId kRobotZ1 = static_cast<LocationId>(RobotLocation::kZ1);
inline constexpr LocationId kRobotZ2 = static_cast<LocationId>(RobotLocation::kZ2);

/// Builds the robot automaton; U is the box of `params`' input bounds.
HybridAutomaton make_robot_automaton(const RobotParams& params);

/// Flattens positions into the layout of kPersonPositionsVar.
Eigen::VectorXd flatten_positions(std::span<const Vec2> positions);
/// The inverse of flatten_positions (an odd trailing entry is ignored).
std::vector<Vec2> unflatten_positions(const Eigen::VectorXd& flat);

}  // namespace strata
