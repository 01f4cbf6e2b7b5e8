#pragma once
/// @file
/// Numbers for people to read. A size measured on a grid (cells x
/// resolution) carries binary noise: 604 x 0.05 is 30.200000000000003 in
/// double, which the shortest round-trip form prints in full. Such a
/// quantity is known to the precision of the step it was counted in, so it
/// is printed with the decimals the step has.

#include <string>

namespace strata {

/// The decimal places of `step` as a person writes it: 0.05 → 2,
/// 0.025 → 3, 1 → 0, 2.5 → 1; at most `max_decimals` (1/3 → max_decimals).
int decimals_of(double step, int max_decimals = 6);

/// `value` (a multiple of `step`, e.g. a map side) rounded to the decimals of
/// `step`, trailing zeros dropped: (30.200000000000003, 0.05) → "30.2",
/// (15.350000000000001, 0.05) → "15.35", (8.000000000000002, 0.05) → "8".
std::string format_measured(double value, double step);

/// The double nearest to `value` rounded to the decimals of `step`, for
/// machine-readable output that people read too (JSON prints 30.2).
double round_measured(double value, double step);

}  // namespace strata
