#pragma once
/// @file
/// Runs a ModeSwitchDiagram on a System: evaluates δ on the variables of the
/// active components and applies a switch by re-configuring the running
/// system (no restart: the components keep their state, only the active set
/// and the active channels change), logging each switch with its cause.
///
/// Typical tick of the executive: `system.step(t)` (components exchange this
/// tick's messages), then `controller.update(t)` (the new configuration takes
/// effect from the next step).

#include <optional>
#include <string>
#include <vector>

#include "strata/adaptation/mode_switch_diagram.h"
#include "strata/adaptation/system.h"

namespace strata {

/// One applied mode switch (for the run trace).
struct ModeSwitchRecord {
  double time_s = 0.0;
  std::string from{};       ///< leaf mode left
  std::string to{};         ///< leaf mode entered
  std::string predicate{};  ///< the text of the predicate that fired
  std::string declared_in{};
  int priority = 0;
  VariableMap values{};  ///< the values the predicate read
};

class ModeController {
 public:
  /// Borrows `diagram` and `system` (both must outlive the controller) and
  /// configures the system for the diagram's initial leaf at `start_time_s`.
  /// @throws InputError if the system lacks a component the diagram uses.
  ModeController(const ModeSwitchDiagram& diagram, System& system, double start_time_s = 0.0);

  /// The current leaf mode.
  const std::string& current_mode() const { return current_; }
  double mode_entered_s() const { return entered_s_; }

  /// The inputs of δ now: the system's variables plus `time_s` and
  /// `time_in_mode_s`.
  VariableMap inputs(double time_s) const;

  /// Evaluates δ at `time_s`; if a transition fires, re-configures the
  /// system, appends to the log and returns the record.
  std::optional<ModeSwitchRecord> update(double time_s);

  /// Every switch so far, in order.
  const std::vector<ModeSwitchRecord>& log() const { return log_; }

 private:
  const ModeSwitchDiagram& diagram_;
  System& system_;
  std::string current_;
  double entered_s_ = 0.0;
  std::vector<ModeSwitchRecord> log_;
};

}  // namespace strata
