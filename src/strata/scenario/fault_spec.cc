#include "strata/scenario/fault_spec.h"

#include <fmt/format.h>

#include <array>
#include <charconv>
#include <cmath>

#include "strata/scenario/yaml_field.h"

namespace strata {
namespace {

// What each kind takes after T: the YAML key, the range and the default of
// A and B (an empty key: the kind takes no such argument).
struct Argument {
  const char* key = "";
  double min = 0.0;
  bool min_open = true;
  double max = 0.0;
  double fallback = 0.0;
};
struct KindInfo {
  FaultKind kind;
  const char* name;
  std::array<Argument, 2> args;
};

constexpr double kMaxAtS = 86400.0;
constexpr Argument kNone{};

// The defaults are the examples: a 3 s dropout, a 2 m jump, 2 s of
// ticks 3 times late; a solver timeout of 2 s outlasts the planner's replan
// after one infeasible solve, so the loop meets it for more than one tick.
constexpr std::array<KindInfo, 5> kKinds{{
    {FaultKind::kSensorDropout,
     "sensor_dropout",
     {Argument{"duration_s", 0.0, true, 3600.0, 3.0}, kNone}},
    {FaultKind::kPersonJump, "person_jump", {Argument{"offset_m", 0.0, true, 100.0, 2.0}, kNone}},
    {FaultKind::kNanMeasurement, "nan_measurement", {kNone, kNone}},
    {FaultKind::kSolverTimeout,
     "solver_timeout",
     {Argument{"duration_s", 0.0, true, 3600.0, 2.0}, kNone}},
    {FaultKind::kSlowTick,
     "slow_tick",
     {Argument{"duration_s", 0.0, true, 3600.0, 2.0}, Argument{"factor", 1.0, true, 100.0, 3.0}}},
}};

const KindInfo* find_kind(std::string_view name) {
  for (const KindInfo& k : kKinds) {
    if (name == k.name) return &k;
  }
  return nullptr;
}

const KindInfo& info_of(FaultKind kind) {
  return kKinds[static_cast<std::size_t>(kind)];
}

std::string range_text(const Argument& a) {
  return fmt::format("{}{}, {}]", a.min_open ? "(" : "[", format_number(a.min),
                     format_number(a.max));
}

bool in_range(const Argument& a, double v) {
  return std::isfinite(v) && (a.min_open ? v > a.min : v >= a.min) && v <= a.max;
}

void set_argument(FaultSpec& f, const Argument& a, double v) {
  const std::string_view key = a.key;
  if (key == "duration_s") f.duration_s = v;
  if (key == "offset_m") f.offset_m = v;
  if (key == "factor") f.factor = v;
}

FaultSpec with_defaults(const KindInfo& k) {
  FaultSpec f{.kind = k.kind};
  for (const Argument& a : k.args) {
    if (*a.key != '\0') set_argument(f, a, a.fallback);
  }
  return f;
}

std::optional<double> parse_number(std::string_view s) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
}

std::string known_kinds() {
  std::string out;
  for (const KindInfo& k : kKinds) out += (out.empty() ? "" : ", ") + std::string(k.name);
  return out;
}

std::string unknown_kind(std::string_view name) {
  return fmt::format("unknown fault kind '{}'{} (one of: {})", one_line(name),
                     did_you_mean(name, fault_kind_names()), known_kinds());
}

}  // namespace

const char* to_string(FaultKind kind) {
  return info_of(kind).name;
}

std::vector<std::string> fault_kind_names() {
  std::vector<std::string> out;
  for (const KindInfo& k : kKinds) out.emplace_back(k.name);
  return out;
}

std::string FaultSpec::text() const {
  const KindInfo& k = info_of(kind);
  std::string out = fmt::format("{}@{}", k.name, format_number(at_s));
  for (const Argument& a : k.args) {
    const std::string_view key = a.key;
    if (key.empty()) break;
    const double v = key == "duration_s" ? duration_s : key == "offset_m" ? offset_m : factor;
    out += ':';
    out += format_number(v);
  }
  return out;
}

std::optional<FaultSpec> parse_fault_text(std::string_view text, std::string& error) {
  const std::size_t at = text.find('@');
  if (at == std::string_view::npos) {
    error =
        fmt::format("expected KIND@T[:A[:B]] (e.g. sensor_dropout@20:3), got '{}'", one_line(text));
    return std::nullopt;
  }
  const std::string_view name = text.substr(0, at);
  const KindInfo* k = find_kind(name);
  if (k == nullptr) {
    error = unknown_kind(name);
    return std::nullopt;
  }
  std::vector<std::string_view> parts;
  std::string_view rest = text.substr(at + 1);
  while (true) {
    const std::size_t colon = rest.find(':');
    parts.push_back(rest.substr(0, colon));
    if (colon == std::string_view::npos) break;
    rest = rest.substr(colon + 1);
  }
  std::size_t takes = 0;
  for (const Argument& a : k->args) takes += *a.key != '\0' ? 1 : 0;
  if (parts.size() > 1 + takes) {
    error =
        fmt::format("{} takes {} (got {} numbers after '@' in '{}')", k->name,
                    takes == 0   ? std::string("no argument after T")
                    : takes == 1 ? fmt::format("at most T:{}", k->args[0].key)
                                 : fmt::format("at most T:{}:{}", k->args[0].key, k->args[1].key),
                    parts.size(), one_line(text));
    return std::nullopt;
  }
  FaultSpec f = with_defaults(*k);
  const std::optional<double> t = parse_number(parts[0]);
  if (!t || !std::isfinite(*t) || *t < 0.0 || *t > kMaxAtS) {
    error = fmt::format("T must be a number of seconds in [0, {}], got '{}'",
                        format_number(kMaxAtS), one_line(parts[0]));
    return std::nullopt;
  }
  f.at_s = *t;
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const Argument& a = k->args[i - 1];
    const std::optional<double> v = parse_number(parts[i]);
    if (!v || !in_range(a, *v)) {
      error = fmt::format("{}: {} must be a number in {}, got '{}'", k->name, a.key, range_text(a),
                          one_line(parts[i]));
      return std::nullopt;
    }
    set_argument(f, a, *v);
  }
  return f;
}

FaultSpec read_fault(const YamlField& field) {
  if (field.is_scalar()) {
    std::string error;
    const std::optional<FaultSpec> f = parse_fault_text(field.as_string(), error);
    if (!f) field.fail(error);
    return *f;
  }
  if (!field.is_map()) field.fail("expected a map {kind: .., at_s: ..} or a string KIND@T[:A[:B]]");
  field.check_keys({"kind", "at_s", "duration_s", "offset_m", "factor"});
  const YamlField kind = field.required("kind");
  const std::string name = kind.as_string();
  const KindInfo* k = find_kind(name);
  if (k == nullptr) kind.fail(unknown_kind(name));
  FaultSpec f = with_defaults(*k);
  f.at_s = field.required("at_s").as_double({.min = 0.0, .max = kMaxAtS});
  for (const char* key : {"duration_s", "offset_m", "factor"}) {
    const YamlField v = field[key];
    if (!v.node().IsDefined()) continue;
    const Argument* arg = nullptr;
    for (const Argument& a : k->args) {
      if (std::string_view(a.key) == key) arg = &a;
    }
    if (arg == nullptr) field.fail_at_key(key, fmt::format("not used by a {} fault", k->name));
    const double x = v.as_double({.min = arg->min, .max = arg->max});
    if (!in_range(*arg, x)) {
      v.fail(fmt::format("must be in {}, got {}", range_text(*arg), format_number(x)));
    }
    set_argument(f, *arg, x);
  }
  return f;
}

}  // namespace strata
