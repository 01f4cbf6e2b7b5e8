#pragma once
/// @file
/// One description of a configuration struct's fields, used by every reader:
/// the scenario file's parameter blocks, `--set key=value`, and documentation.
/// A config struct lists its fields once in `visit_params(ParamVisitor&)`:
///
///   void visit_params(ParamVisitor& v) {
///     v.field("dt_s", dt_s, "control time step", {.min = 1e-4, .max = 10.0});
///     v.field("horizon", horizon, "prediction steps H", {.min = 1, .max = 200});
///     v.choice("solver", solver, "MPC solver", {"native", "mppi", "ipopt"});
///   }
///
/// Readers check types, ranges and finiteness, and reject unknown keys.

#include <limits>
#include <string>
#include <vector>

namespace strata {

/// Inclusive bounds for a numeric field.
struct ParamRange {
  double min = -std::numeric_limits<double>::max();
  double max = std::numeric_limits<double>::max();
};

class ParamVisitor {
 public:
  virtual ~ParamVisitor() = default;
  virtual void field(const char* name, double& value, const char* help, ParamRange range = {}) = 0;
  virtual void field(const char* name, int& value, const char* help, ParamRange range = {}) = 0;
  virtual void field(const char* name, bool& value, const char* help) = 0;
  virtual void field(const char* name, std::string& value, const char* help) = 0;
  /// A string that must be one of `options` (an algorithm name from a registry).
  virtual void choice(const char* name, std::string& value, const char* help,
                      const std::vector<std::string>& options) = 0;
  /// A nested block: `visit` is called with the visitor positioned inside it.
  template <class Struct>
  void block(const char* name, Struct& s, const char* help) {
    enter_block(name, help);
    s.visit_params(*this);
    leave_block();
  }

 protected:
  virtual void enter_block(const char* name, const char* help) = 0;
  virtual void leave_block() = 0;
};

}  // namespace strata
