#pragma once
/// @file
/// The map of dynamics as a figure (issue 24): every cell shaded by its
/// intensity (mean density of persons, control/flow_map.h), and per cell an
/// arrow for each dominant direction, its length the mean speed, its width
/// the share of the cell's walking observations.

#include <string>

#include "strata/control/flow_map.h"

namespace strata {

/// Writes `map` as a PNG. Throws std::invalid_argument on an empty map and
/// InputError (field `png`) if the file cannot be written.
void write_flow_map_png(const FlowMap& map, const std::string& title, const std::string& path);

}  // namespace strata
