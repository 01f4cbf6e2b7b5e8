#pragma once
/// @file
/// The scenario's `knowledge_base:` block. The knowledge layer owns these fields.

#include <string>

#include "strata/core/params.h"

namespace strata {

/// Weights of the situation distance (knowledge/situation.h): each block of
/// the key is multiplied by its weight, so the key's Euclidean distance is
/// the documented weighted distance. Units: 1/m for positions, 1/rad
/// (approximately, via the chord) for the heading.
struct SimilarityWeights {
  double robot_position = 1.0;
  double robot_heading = 0.5;
  double person_position = 1.0;
  double reference = 1.0;

  void visit_params(ParamVisitor& v) {
    v.field("robot_position", robot_position, "weight of the robot position, 1/m", {.min = 0.0});
    v.field("robot_heading", robot_heading, "weight of the robot heading (cos, sin)", {.min = 0.0});
    v.field("person_position", person_position, "weight of person positions, 1/m", {.min = 0.0});
    v.field("reference", reference, "weight of the reference relative to the robot, 1/m",
            {.min = 0.0});
  }
};

struct KnowledgeConfig {
  bool enabled = true;
  int capacity = 100000;         ///< situations kept before the oldest are evicted
  std::string index = "kdtree";  ///< nearest-neighbour backend: kdtree, nanoflann or linear
  /// Beyond this key distance nothing is similar: the lookup searches only
  /// this ball, and "nothing within it" is its exact answer (cold start).
  /// Why a small ball: a stored input sequence is a useful start only for a
  /// situation close to its own (in the key's weighted metres: a few
  /// centimetres of robot position and heading, a few of each near person);
  /// beyond that the shifted previous solution starts the solver as well,
  /// and the hit test re-simulates every candidate anyway. The ball also
  /// bounds the lookup's cost: at 10⁵ entries a situation unlike the stored
  /// ones takes ~1.1 µs in this ball and ~2.4 µs in 0.5 (`strata bench mpc`).
  double max_distance = 0.15;
  /// The nearest situations tried in turn, nearest first, until one passes
  /// the hit test. A store that outlives missions holds many situations
  /// near a new one whose persons stood elsewhere; trying only the nearest
  /// then misses a slightly farther one that would do. OMPL Lightning
  /// recalls its 10 nearest paths for the same reason (Berenson et al. 2012).
  int candidates = 10;
  double hit_relative_tolerance = 0.05;  ///< re-simulated cost may exceed the promise by this share
  double hit_absolute_tolerance = 1e-3;  ///< ... plus this much
  SimilarityWeights weights;

  void visit_params(ParamVisitor& v) {
    v.field("enabled", enabled, "use the knowledge base");
    v.field("capacity", capacity, "stored situations before eviction", {.min = 1, .max = 10000000});
    v.choice("index", index, "nearest-neighbour index", {"kdtree", "nanoflann", "linear"});
    v.field("max_distance", max_distance, "largest key distance still similar",
            {.min = 0.0, .max = 1e6});
    v.field("candidates", candidates, "nearest situations tried for a hit, nearest first",
            {.min = 1, .max = 1000});
    v.field("hit_relative_tolerance", hit_relative_tolerance,
            "a stored strategy is reused if its re-simulated cost is within this share",
            {.min = 0.0, .max = 100.0});
    v.field("hit_absolute_tolerance", hit_absolute_tolerance, "... plus this absolute cost",
            {.min = 0.0, .max = 1e6});
    v.block("weights", weights, "weights of the situation distance");
  }
};

}  // namespace strata
