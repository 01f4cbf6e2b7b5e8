#include "strata/executive/settings.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include "strata/core/error.h"
#include "strata/core/params.h"
#include "strata/scenario/yaml_field.h"

namespace strata {
namespace {

[[noreturn]] void fail(const std::string& key, const std::string& message) {
  throw InputError({"--set", 0, 0}, key, message);
}

double parse_number(const std::string& key, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size())
    fail(key, "'" + text + "' is not a number");
  if (!std::isfinite(v)) fail(key, "'" + text + "' is not finite");
  return v;
}

void check_range(const std::string& key, double v, const ParamRange& r) {
  if (v < r.min || v > r.max) {
    fail(key, fmt::format("{} is outside [{}, {}]", v, r.min, r.max));
  }
}

// Finds the field at `path` (relative to the visited block) and assigns it.
class SetVisitor final : public ParamVisitor {
 public:
  SetVisitor(std::string key, std::string path, std::string value)
      : key_(std::move(key)), path_(std::move(path)), value_(std::move(value)) {}
  bool found() const { return found_; }

  void field(const char* name, double& value, const char*, ParamRange range) override {
    if (!match(name)) return;
    const double v = parse_number(key_, value_);
    check_range(key_, v, range);
    value = v;
  }
  void field(const char* name, int& value, const char*, ParamRange range) override {
    if (!match(name)) return;
    const double v = parse_number(key_, value_);
    if (v != std::floor(v)) fail(key_, "'" + value_ + "' is not an integer");
    check_range(key_, v, range);
    value = static_cast<int>(v);
  }
  void field(const char* name, bool& value, const char*) override {
    if (!match(name)) return;
    if (value_ == "true") {
      value = true;
    } else if (value_ == "false") {
      value = false;
    } else {
      fail(key_, "'" + value_ + "' is not true or false");
    }
  }
  void field(const char* name, std::string& value, const char*) override {
    if (match(name)) value = value_;
  }
  void choice(const char* name, std::string& value, const char*,
              const std::vector<std::string>& options) override {
    if (!match(name)) return;
    for (const std::string& o : options) {
      if (o == value_) {
        value = value_;
        return;
      }
    }
    std::string known;
    for (const std::string& o : options) known += (known.empty() ? "" : ", ") + o;
    fail(key_, "'" + value_ + "' is not one of: " + known);
  }

 protected:
  void enter_block(const char* name, const char*) override { prefix_.push_back(name); }
  void leave_block() override { prefix_.pop_back(); }

 private:
  bool match(const char* name) {
    std::string full;
    for (const std::string& p : prefix_) full += p + ".";
    full += name;
    if (full != path_) return false;
    found_ = true;
    return true;
  }
  std::string key_, path_, value_;
  std::vector<std::string> prefix_;
  bool found_ = false;
};

template <class Block>
bool set_in(Block& block, const std::string& key, const std::string& rest,
            const std::string& value) {
  SetVisitor v(key, rest, value);
  block.visit_params(v);
  return v.found();
}

}  // namespace

void apply_scenario_executive(const Scenario& scenario, ExecutiveConfig& executive) {
  if (!scenario.executive.IsDefined() || scenario.executive.IsNull()) return;
  read_params(YamlField(scenario.executive, scenario.source, "executive"), executive);
}

void apply_setting(const std::string& assignment, Scenario& sc, ExecutiveConfig& executive) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    fail(assignment, "expected key=value (e.g. control.horizon=12)");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  const auto dot = key.find('.');
  const std::string head = key.substr(0, dot);
  const std::string rest = dot == std::string::npos ? "" : key.substr(dot + 1);
  bool found = false;
  if (head == "planning") {
    found = set_in(sc.planning, key, rest, value);
  } else if (head == "control") {
    found = set_in(sc.control, key, rest, value);
  } else if (head == "knowledge_base") {
    found = set_in(sc.knowledge_base, key, rest, value);
  } else if (head == "executive") {
    found = set_in(executive, key, rest, value);
  } else if (key == "duration_s") {
    const double v = parse_number(key, value);
    check_range(key, v, {.min = 1e-3, .max = 86400.0});
    sc.duration_s = v;
    found = true;
  } else if (key == "seed") {
    const double v = parse_number(key, value);
    if (v < 0 || v != std::floor(v) || v > 9.0e15) fail(key, "not a non-negative integer");
    sc.seed = static_cast<std::uint64_t>(v);
    found = true;
  } else if (key == "measurement_noise" || key == "sensing.measurement_noise") {
    const double v = parse_number(key, value);
    check_range(key, v, {.min = 0.0, .max = 10.0});
    sc.measurement_noise_m = v;
    found = true;
  } else if (key == "robot.radius") {
    const double v = parse_number(key, value);
    check_range(key, v, {.min = 0.01, .max = 10.0});
    sc.robot.radius_m = v;
    found = true;
  } else if (key == "robot.slow_radius") {
    const double v = parse_number(key, value);
    check_range(key, v, {.min = 0.0, .max = 100.0});
    sc.robot.slow_radius_m = v;
    found = true;
  } else if (key == "robot.accel_limit" || key == "robot.turn_accel_limit") {
    // `inf` (or `.inf`, as YAML spells it) is the paper's robot.
    const double v = value == "inf" || value == ".inf" ? std::numeric_limits<double>::infinity()
                                                       : parse_number(key, value);
    if (!(v > 0.0)) fail(key, "'" + value + "' is not positive");
    (key == "robot.accel_limit" ? sc.robot.accel_limit_m_s2 : sc.robot.turn_accel_limit_rad_s2) = v;
    found = true;
  }
  if (!found) {
    fail(key,
         "unknown parameter (known: planning.*, control.*, knowledge_base.*, executive.*, "
         "duration_s, seed, measurement_noise, robot.radius, robot.slow_radius, "
         "robot.accel_limit, robot.turn_accel_limit)");
  }
}

}  // namespace strata
