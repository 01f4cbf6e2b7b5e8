#include "strata/adaptation/component.h"

#include <set>
#include <utility>

namespace strata {
namespace {

int find_port(const std::vector<PortSpec>& ports, std::string_view name) {
  for (std::size_t i = 0; i < ports.size(); ++i) {
    if (ports[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::string list_ports(const std::vector<PortSpec>& ports) {
  if (ports.empty()) return "none";
  std::string out;
  for (const auto& p : ports) {
    if (!out.empty()) out += ", ";
    out += p.name;
  }
  return out;
}

void validate_direction(const std::vector<PortSpec>& ports, const char* direction) {
  std::set<std::string, std::less<>> seen;
  for (const auto& p : ports) {
    if (!is_identifier(p.name)) {
      throw std::invalid_argument(std::string(direction) + " port name '" + p.name +
                                  "' is not an identifier");
    }
    if (!seen.insert(p.name).second) {
      throw std::invalid_argument(std::string("duplicate ") + direction + " port '" + p.name + "'");
    }
  }
}

}  // namespace

int PortSpecs::input_index(std::string_view name) const {
  return find_port(inputs, name);
}
int PortSpecs::output_index(std::string_view name) const {
  return find_port(outputs, name);
}
std::string PortSpecs::input_list() const {
  return list_ports(inputs);
}
std::string PortSpecs::output_list() const {
  return list_ports(outputs);
}

bool is_identifier(std::string_view name) {
  if (name.empty()) return false;
  auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  if (!alpha(name.front())) return false;
  for (char c : name) {
    if (!alpha(c) && !(c >= '0' && c <= '9')) return false;
  }
  return true;
}

void validate_port_specs(const PortSpecs& ports) {
  validate_direction(ports.inputs, "input");
  validate_direction(ports.outputs, "output");
}

Component::Component(PortSpecs ports) : ports_(std::move(ports)) {
  validate_port_specs(ports_);
}

Component::~Component() = default;

void Component::do_activate(std::string_view) {}
void Component::do_deactivate() {}

}  // namespace strata
