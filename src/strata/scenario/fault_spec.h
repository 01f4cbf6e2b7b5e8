#pragma once
/// @file
/// Faults injected into a mission at simulated time T (issue 16): what a
/// scenario's `faults:` list and `strata run --fault` name. The executive
/// applies them (executive/faults.h); this is only their description.
///
/// Compact form `KIND@T[:A[:B]]` (T, A, B plain decimal numbers):
///
///   sensor_dropout@T[:D]     no person measurements for D s (default 3)
///   person_jump@T[:M]        one measured person off by M m for one tick (default 2)
///   nan_measurement@T        a NaN in the pose and in every person measurement, one tick
///   solver_timeout@T[:D]     the MPC returns no solution for D s (default 2)
///   slow_tick@T[:D[:F]]      for D s the control tick comes F times late (default 2, 3)
///
/// YAML form, one entry of `faults:` (or the compact form as a string):
///
///   faults:
///     - {kind: sensor_dropout, at_s: 20, duration_s: 3}
///     - {kind: person_jump, at_s: 60, offset_m: 2}
///     - {kind: slow_tick, at_s: 50, duration_s: 2, factor: 3}
///     - nan_measurement@40
///
/// Ranges: T in [0, 86400] s, D in (0, 3600] s, M in (0, 100] m, F in (1, 100].

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace strata {

class YamlField;

enum class FaultKind : int {
  kSensorDropout,
  kPersonJump,
  kNanMeasurement,
  kSolverTimeout,
  kSlowTick
};

const char* to_string(FaultKind kind);
/// Every kind's name, in the enum's order.
std::vector<std::string> fault_kind_names();

struct FaultSpec {
  FaultKind kind = FaultKind::kSensorDropout;
  double at_s = 0.0;
  /// sensor_dropout, solver_timeout, slow_tick; 0 for the one-tick kinds.
  double duration_s = 0.0;
  double offset_m = 0.0;  ///< person_jump
  double factor = 1.0;    ///< slow_tick: the control period is factor · Δt

  /// The compact form, e.g. "slow_tick@50:2:3" (numbers in shortest round-trip form).
  std::string text() const;
};

/// Parses the compact form; on failure returns nullopt and sets `error` to a
/// message without location (the caller names where the text came from).
std::optional<FaultSpec> parse_fault_text(std::string_view text, std::string& error);

/// One entry of a `faults:` list: a map {kind, at_s, duration_s, offset_m,
/// factor} (only the keys its kind uses) or a compact string. Throws
/// InputError at the offending field.
FaultSpec read_fault(const YamlField& field);

}  // namespace strata
