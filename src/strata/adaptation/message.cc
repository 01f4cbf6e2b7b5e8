#include "strata/adaptation/message.h"

#include <array>
#include <type_traits>

namespace strata {
namespace {

// The enum doubles as the variant index; keep both lists in step.
static_assert(std::is_same_v<std::variant_alternative_t<int(PortType::kPose), Message>, Pose2>);
static_assert(std::is_same_v<std::variant_alternative_t<int(PortType::kPersonTracks), Message>,
                             PersonTracks>);
static_assert(
    std::is_same_v<std::variant_alternative_t<int(PortType::kPlan), Message>, PlanMessage>);
static_assert(
    std::is_same_v<std::variant_alternative_t<int(PortType::kReferenceTrajectory), Message>,
                   ReferenceTrajectory>);
static_assert(std::is_same_v<std::variant_alternative_t<int(PortType::kMpcResult), Message>,
                             MpcResultMessage>);
static_assert(std::is_same_v<std::variant_alternative_t<int(PortType::kFlag), Message>, bool>);
static_assert(std::is_same_v<std::variant_alternative_t<int(PortType::kNumber), Message>, double>);
static_assert(std::is_same_v<std::variant_alternative_t<int(PortType::kPersonForecasts), Message>,
                             PersonForecasts>);
static_assert(
    std::is_same_v<std::variant_alternative_t<int(PortType::kVelocity), Message>, RobotVelocity>);
static_assert(std::variant_size_v<Message> == 9);

constexpr std::array<const char*, 9> kNames = {
    "pose",   "person_tracks",    "plan",    "reference_trajectory", "mpc_result", "flag",
    "number", "person_forecasts", "velocity"};

std::string join(std::string_view port, const char* suffix) {
  std::string out(port);
  out += '_';
  out += suffix;
  return out;
}

double as_number(bool b) {
  return b ? 1.0 : 0.0;
}

}  // namespace

PortType type_of(const Message& message) {
  return static_cast<PortType>(message.index());
}

const char* to_string(PortType type) {
  return kNames.at(static_cast<std::size_t>(type));
}

std::optional<PortType> port_type_from_string(std::string_view text) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (text == kNames[i]) return static_cast<PortType>(i);
  }
  return std::nullopt;
}

std::vector<std::string> variable_names(std::string_view port, PortType type) {
  switch (type) {
    case PortType::kPose:
      return {join(port, "x"), join(port, "y"), join(port, "phi")};
    case PortType::kPersonTracks:
      return {join(port, "count")};
    case PortType::kPlan:
      return {join(port, "feasible"), join(port, "length")};
    case PortType::kReferenceTrajectory:
      return {join(port, "length")};
    case PortType::kMpcResult:
      return {join(port, "feasible"), join(port, "braking"), join(port, "cost"),
              join(port, "solve_time_us")};
    case PortType::kPersonForecasts:
      return {join(port, "count")};
    case PortType::kVelocity:
      return {join(port, "speed"), join(port, "turn_rate")};
    case PortType::kFlag:
    case PortType::kNumber:
      return {std::string(port)};
  }
  return {};
}

void append_variables(std::string_view port, const Message& message, VariableMap& out) {
  struct Visitor {
    std::string_view port;
    VariableMap& out;
    void operator()(const Pose2& p) const {
      out[join(port, "x")] = p.x;
      out[join(port, "y")] = p.y;
      out[join(port, "phi")] = p.phi;
    }
    void operator()(const PersonTracks& t) const {
      out[join(port, "count")] = static_cast<double>(t.size());
    }
    void operator()(const PlanMessage& p) const {
      out[join(port, "feasible")] = as_number(p.feasible);
      out[join(port, "length")] = static_cast<double>(p.actions.size());
    }
    void operator()(const ReferenceTrajectory& r) const {
      out[join(port, "length")] = static_cast<double>(r.poses.size());
    }
    void operator()(const MpcResultMessage& r) const {
      out[join(port, "feasible")] = as_number(r.feasible);
      out[join(port, "braking")] = as_number(r.braking);
      out[join(port, "cost")] = r.cost;
      out[join(port, "solve_time_us")] = r.solve_time_us;
    }
    void operator()(const PersonForecasts& f) const {
      out[join(port, "count")] = static_cast<double>(f.size());
    }
    void operator()(const RobotVelocity& v) const {
      out[join(port, "speed")] = v.speed_m_s;
      out[join(port, "turn_rate")] = v.turn_rate_rad_s;
    }
    void operator()(bool b) const { out[std::string(port)] = as_number(b); }
    void operator()(double d) const { out[std::string(port)] = d; }
  };
  std::visit(Visitor{port, out}, message);
}

}  // namespace strata
