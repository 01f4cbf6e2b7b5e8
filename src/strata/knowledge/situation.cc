#include "strata/knowledge/situation.h"

#include <algorithm>
#include <cmath>

namespace strata {

void canonicalize(Situation& s) {
  const Eigen::Vector2d x = s.robot.head<2>();
  std::stable_sort(s.persons.begin(), s.persons.end(),
                   [&x](const PersonSnapshot& a, const PersonSnapshot& b) {
                     const double da = (a.position - x).squaredNorm();
                     const double db = (b.position - x).squaredNorm();
                     if (da != db) return da < db;
                     if (a.position[0] != b.position[0]) return a.position[0] < b.position[0];
                     return a.position[1] < b.position[1];
                   });
}

SituationKey situation_key(const Situation& s, const SimilarityWeights& w) {
  SituationKey k{};
  const Eigen::Vector2d x = s.robot.head<2>();
  int i = 0;
  k[i++] = w.robot_position * x[0];
  k[i++] = w.robot_position * x[1];
  k[i++] = w.robot_heading * std::cos(s.robot[2]);
  k[i++] = w.robot_heading * std::sin(s.robot[2]);
  for (int p = 0; p < kKeyPersons; ++p) {
    Eigen::Vector2d rel(kAbsentPersonOffset, kAbsentPersonOffset);
    if (p < static_cast<int>(s.persons.size()))
      rel = s.persons[static_cast<std::size_t>(p)].position - x;
    k[i++] = w.person_position * rel[0];
    k[i++] = w.person_position * rel[1];
  }
  const Eigen::Vector3d end = s.reference.empty() ? Eigen::Vector3d::Zero() : s.reference.back();
  k[i++] = w.reference * end[0];
  k[i++] = w.reference * end[1];
  return k;
}

double key_distance(const SituationKey& a, const SituationKey& b) {
  double d = 0.0;
  for (int i = 0; i < kKeyDim; ++i)
    d += (a[static_cast<std::size_t>(i)] - b[static_cast<std::size_t>(i)]) *
         (a[static_cast<std::size_t>(i)] - b[static_cast<std::size_t>(i)]);
  return std::sqrt(d);
}

}  // namespace strata
