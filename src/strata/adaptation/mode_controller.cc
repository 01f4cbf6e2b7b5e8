#include "strata/adaptation/mode_controller.h"

namespace strata {

ModeController::ModeController(const ModeSwitchDiagram& diagram, System& system,
                               double start_time_s)
    : diagram_(diagram),
      system_(system),
      current_(diagram.initial_leaf()),
      entered_s_(start_time_s) {
  system_.configure(diagram_.configuration(current_));
}

VariableMap ModeController::inputs(double time_s) const {
  VariableMap vars = system_.variables();
  vars["time_s"] = time_s;
  vars["time_in_mode_s"] = time_s - entered_s_;
  return vars;
}

std::optional<ModeSwitchRecord> ModeController::update(double time_s) {
  const auto fired = diagram_.next_mode(current_, inputs(time_s));
  if (!fired) return std::nullopt;
  system_.configure(diagram_.configuration(fired->to));
  ModeSwitchRecord record{.time_s = time_s,
                          .from = fired->from,
                          .to = fired->to,
                          .predicate = fired->predicate,
                          .declared_in = fired->declared_in,
                          .priority = fired->priority,
                          .values = fired->values};
  current_ = fired->to;
  entered_s_ = time_s;
  log_.push_back(record);
  return record;
}

}  // namespace strata
