#pragma once
/// @file
/// The one forecast of a person (SPEC §5): weighted hypotheses of its motion
/// over a horizon. control/person_prediction.h makes it from observations;
/// the planning layer, the MPC, the braking check and the mode switch
/// diagram's threat test all read this one type, and it travels between
/// components over channels (adaptation/message.h).

#include <string>
#include <vector>

#include "strata/core/geometry.h"

namespace strata {

/// One forbidden disc moving over a horizon: a person's positions at
/// t_k .. t_{k+H} (H + 1 entries) under one hypothesis of its motion. A
/// person with several hypotheses contributes one disc per hypothesis
/// (PersonForecast::append_discs).
struct PredictedDisc {
  double radius_m = 0.25;
  std::vector<Vec2> positions;
};

/// What a hypothesis assumes of the person.
enum class HypothesisKind : int {
  kConstantVelocity = 0,  ///< keeps its smoothed velocity
  kStop,                  ///< stands where it was last seen
  kAlongWay,              ///< continues along the arc it was seen to walk (its turn rate)
  kVeerLeft,              ///< turns left of its heading (the fan of Schöller et al. 2020)
  kVeerRight,             ///< turns right of its heading
  kSlowDown,              ///< keeps its heading and slows to a halt over the horizon
  kFlow,  ///< walks on at its speed along the map of dynamics, turning where it turns
};
/// Number of kinds (for tables indexed by kind).
inline constexpr int kHypothesisKinds = 7;
const char* to_string(HypothesisKind k);

/// One hypothesis: the person's positions at t0, t0 + step_s, .., t0 + steps·step_s.
struct ForecastHypothesis {
  HypothesisKind kind = HypothesisKind::kConstantVelocity;
  double weight = 1.0;  ///< probability; the weights of a forecast sum to 1
  std::vector<Vec2> positions;
  /// Per position (empty: not estimated), the radius around it meant to hold
  /// the person's true position with probability 0.9 if this hypothesis is
  /// what the person does.
  std::vector<double> uncertainty_m{};
};

/// The one forecast of a person: weighted hypotheses over a common time
/// grid, the most likely first.
///
/// How the layers consume it:
///  - the MPC: append_discs() gives one forbidden disc per hypothesis of weight
///    ≥ control.hypothesis_min_weight, sampled at the MPC's steps, for the
///    constraints ‖pos(x_j) − q_h(t_{k+j})‖ ≥ r + r_i + m;
///  - a braking check: position_at(h, t) for every such hypothesis h and every
///    time t of the braking manoeuvre until rest (beyond the horizon the last
///    position is held, so a check that runs longer stays conservative only
///    if the horizon covers the stop: ask for one that long);
///  - planning: the weights as probabilities of time-indexed occupancy,
///    position_at(h, t) on the time axis the executive follows.
struct PersonForecast {
  std::string name{};  ///< the tracked person's name (persons come and go)
  int person = -1;
  double radius_m = 0.25;
  double t0_s = 0.0;                           ///< time of the newest observation
  double step_s = 0.1;                         ///< time between consecutive positions
  std::vector<ForecastHypothesis> hypotheses;  ///< most likely first

  int steps() const {
    return hypotheses.empty() ? 0 : static_cast<int>(hypotheses.front().positions.size()) - 1;
  }
  const ForecastHypothesis& most_likely() const { return hypotheses.front(); }
  /// Position of hypothesis h at absolute time t_s, linear between the grid
  /// points, held at the first and last. Precondition: h < hypotheses.size().
  Vec2 position_at(std::size_t h, double t_s) const;
  /// Appends one disc per hypothesis with weight ≥ min_weight, positions at
  /// t0_s + j·dt_s for j = 0..horizon.
  void append_discs(double min_weight, double dt_s, int horizon,
                    std::vector<PredictedDisc>& out) const;
};

using PersonForecasts = std::vector<PersonForecast>;

}  // namespace strata
