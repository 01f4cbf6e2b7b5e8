#pragma once
/// @file
/// `strata plan --figure`: the paper's Fig. 4 (total reward per run) as the
/// mean of several seeds with a band from the lowest to the highest seed's
/// return, one curve per initialisation, and the optimum as a dashed line.

#include <string>
#include <vector>

namespace strata::cli {

struct SeedCurves {
  std::string label;                         ///< e.g. "SARSA from zero"
  std::vector<std::vector<double>> returns;  ///< per seed, per run
};

/// Throws InputError (field "--figure") if the PNG cannot be written,
/// std::invalid_argument on empty input.
void write_fig4_png(const std::vector<SeedCurves>& curves, double optimal_return,
                    const std::string& title, const std::string& path);

}  // namespace strata::cli
