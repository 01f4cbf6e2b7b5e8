#pragma once
/// @file
/// A situation θ of the knowledge base (SPEC §1.3): what the robot saw when it
/// optimised, and what it did — robot state, persons' positions and
/// velocities, the reference relative to the robot, the goal, the input
/// sequence over H and its cost J.
///
/// Similarity (the paper's: robot state and persons' positions, plus where
/// the reference goes): the weighted Euclidean distance between keys
///
///   key(θ) = ( w_p·x1, w_p·x2, w_h·cos φ, w_h·sin φ,          robot
///              w_q·(q_i − x) for the kKeyPersons nearest persons, nearest first,
///              w_r·(y_H − x) )                                 end of the reference
///
/// Heading wrap-around: φ enters as (cos φ, sin φ), so headings π − ε and
/// −π + ε are close; the chord 2 sin(Δφ/2) ≈ Δφ for small differences.
/// Canonical order of persons: by distance to the robot (then x, then y);
/// fewer persons than kKeyPersons are padded with a far-away standing person
/// (kAbsentPersonOffset ahead of the robot in x1 and x2). Persons' velocities,
/// the rest of the reference and the goal are part of θ but not of the key:
/// they would add 8 dimensions and make an exact k-d tree search slow (see
/// nearest_neighbors.h); the knowledge base's hit test re-simulates the stored
/// inputs on the full current problem instead, so nothing is reused unchecked.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "strata/knowledge/knowledge_config.h"

namespace strata {

inline constexpr int kKeyPersons = 2;
inline constexpr int kKeyDim = 4 + 2 * kKeyPersons + 2;
inline constexpr double kAbsentPersonOffset = 10.0;
using SituationKey = std::array<double, kKeyDim>;

struct PersonSnapshot {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  double radius_m = 0.25;
};

struct Situation {
  std::uint64_t id = 0;                             ///< assigned by the knowledge base
  Eigen::Vector3d robot = Eigen::Vector3d::Zero();  ///< (x1, x2, φ)
  std::vector<PersonSnapshot> persons;              ///< canonical order
  std::vector<Eigen::Vector3d> reference;           ///< y_p − x (positions), wrapped heading diff
  bool has_goal = false;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();  ///< absolute
  std::vector<Eigen::Vector2d> inputs;             ///< u_0..u_{H−1}
  double cost = 0.0;                               ///< J the inputs achieved
};

/// Sorts the persons into the canonical order (nearest to the robot first).
void canonicalize(Situation& s);

/// The key of a situation (persons must be canonical). The reference must
/// have at least one entry.
SituationKey situation_key(const Situation& s, const SimilarityWeights& w);

/// Distance between keys (the documented weighted Euclidean distance).
double key_distance(const SituationKey& a, const SituationKey& b);

}  // namespace strata
