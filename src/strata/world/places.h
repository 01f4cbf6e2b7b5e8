#pragma once
/// @file
/// Named places of a world (kitchenette, table, fridge, ...) and the pose a
/// robot takes to serve them.

#include <span>
#include <string>
#include <string_view>

#include "strata/core/geometry.h"

namespace strata {

/// A named place and its approach pose (position in metres, heading φ in the
/// paper's convention, see geometry.h).
struct Place {
  std::string name;
  Pose2 approach;
};

/// The place called `name`, or nullptr.
inline const Place* find_place(std::span<const Place> places, std::string_view name) {
  for (const Place& p : places) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

}  // namespace strata
