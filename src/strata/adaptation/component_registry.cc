#include "strata/adaptation/component_registry.h"

#include <algorithm>
#include <set>
#include <stdexcept>
#include <utility>

namespace strata {

std::string join_names(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out.empty() ? "none" : out;
}

namespace {

// Stands in for a real component when only the wiring is checked.
class PortsOnly final : public Component {
 public:
  explicit PortsOnly(PortSpecs ports) : Component(std::move(ports)) {}

 private:
  void do_step(ComponentContext&) override {}
};

template <class Make>
System build_with(const SystemSpec& spec, const ComponentRegistry& registry, Make make) {
  SystemBuilder builder;
  for (const auto& decl : spec.components) {
    const std::string field = "components." + decl.name;
    std::string algorithm = registry.resolve_algorithm(decl, field);
    builder.add(decl.name, make(decl),
                {.algorithm = std::move(algorithm), .location = decl.location});
  }
  for (const auto& channel : spec.channels) builder.connect(channel);
  return builder.build();
}

}  // namespace

void ComponentRegistry::add(ComponentInfo info) {
  if (!is_identifier(info.type)) {
    throw std::invalid_argument("component type '" + info.type + "' is not an identifier");
  }
  if (entries_.count(info.type) > 0) {
    throw std::invalid_argument("component type '" + info.type + "' is already registered");
  }
  if (!info.factory) {
    throw std::invalid_argument("component type '" + info.type + "' has no factory");
  }
  validate_port_specs(info.ports);
  std::set<std::string> seen;
  for (const auto& a : info.algorithms) {
    if (a.empty() || !seen.insert(a).second) {
      throw std::invalid_argument("component type '" + info.type +
                                  "': empty or duplicate algorithm '" + a + "'");
    }
  }
  std::string type = info.type;
  entries_.emplace(std::move(type), std::move(info));
}

const ComponentInfo* ComponentRegistry::find(std::string_view type) const {
  auto it = entries_.find(type);
  return it == entries_.end() ? nullptr : &it->second;
}

const ComponentInfo& ComponentRegistry::at(std::string_view type, const SourceLocation& location,
                                           const std::string& field) const {
  const ComponentInfo* info = find(type);
  if (info == nullptr) {
    throw InputError(
        location, field,
        "unknown component type '" + std::string(type) + "' (known: " + join_names(names()) + ")");
  }
  return *info;
}

std::vector<std::string> ComponentRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, info] : entries_) out.push_back(name);
  return out;
}

std::string ComponentRegistry::describe() const {
  std::size_t width = 0;
  for (const auto& [name, info] : entries_) width = std::max(width, name.size());
  std::string out;
  for (const auto& [name, info] : entries_) {
    out += name + std::string(width + 2 - name.size(), ' ') + info.description;
    if (!info.algorithms.empty()) out += " [algorithms: " + join_names(info.algorithms) + "]";
    out += '\n';
  }
  return out;
}

std::string ComponentRegistry::resolve_algorithm(const ComponentDecl& decl,
                                                 const std::string& field) const {
  const ComponentInfo& info = at(decl.type, decl.location, field + ".type");
  if (decl.algorithm.empty()) return info.algorithms.empty() ? "" : info.algorithms.front();
  if (info.algorithms.empty()) {
    throw InputError(decl.location, field + ".algorithm",
                     "component type '" + info.type + "' has no algorithm choice");
  }
  if (std::find(info.algorithms.begin(), info.algorithms.end(), decl.algorithm) ==
      info.algorithms.end()) {
    throw InputError(decl.location, field + ".algorithm",
                     "unknown algorithm '" + decl.algorithm + "' for component type '" + info.type +
                         "' (known: " + join_names(info.algorithms) + ")");
  }
  return decl.algorithm;
}

std::unique_ptr<Component> ComponentRegistry::create(const ComponentDecl& decl) const {
  const ComponentInfo& info = at(decl.type, decl.location, "components." + decl.name + ".type");
  auto component = info.factory(decl);
  if (!component) {
    throw std::logic_error("factory of component type '" + info.type + "' returned null");
  }
  if (!(component->ports() == info.ports)) {
    throw std::logic_error("component type '" + info.type +
                           "': the factory made a component whose ports differ from the "
                           "registered ones");
  }
  return component;
}

System build_system(const SystemSpec& spec, const ComponentRegistry& registry) {
  return build_with(spec, registry,
                    [&](const ComponentDecl& decl) { return registry.create(decl); });
}

void check_system_spec(const SystemSpec& spec, const ComponentRegistry& registry) {
  build_with(spec, registry, [&](const ComponentDecl& decl) {
    return std::make_unique<PortsOnly>(
        registry.at(decl.type, decl.location, "components." + decl.name + ".type").ports);
  });
}

}  // namespace strata
