#pragma once
/// @file
/// The registry of component types (STYLE: one explicit, sorted registry per
/// slot): type name → one-line description, declared ports, the algorithms
/// the component can run, and a factory. A new algorithm or device plugs in
/// with one `add` call; scenario validation (ModeSwitchDiagram) reads the
/// ports and algorithms from here without creating any component.
///
/// The registry is a value the application fills (the executive registers
/// sensors, person trackers, planners, MPC solvers and the knowledge base,
/// capturing what their factories need), not a global.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "strata/adaptation/component.h"
#include "strata/adaptation/system.h"
#include "strata/core/error.h"

namespace strata {

/// A component instance as declared in a scenario's `adaptation:` block.
struct ComponentDecl {
  std::string name{};       ///< instance name (`planner`)
  std::string type{};       ///< registry type (`rl_planner`)
  std::string algorithm{};  ///< initial algorithm ("" = the type's default)
  SourceLocation location{};
};

using ComponentFactory = std::function<std::unique_ptr<Component>(const ComponentDecl&)>;

/// One registry entry.
struct ComponentInfo {
  std::string type{};
  std::string description{};  ///< one line, for `--help` and listings
  PortSpecs ports{};          ///< must equal the ports of every component the factory makes
  /// The algorithms this component can run (names from the slot's own
  /// registry, e.g. the planners); the first is the default. Empty = no choice.
  std::vector<std::string> algorithms{};
  ComponentFactory factory{};
};

/// The components and channels of a system, as data (no objects yet).
struct SystemSpec {
  std::vector<ComponentDecl> components{};
  std::vector<ChannelSpec> channels{};
};

/// "a, b, c" (or "none" for an empty list), for the "known: ..." part of messages.
std::string join_names(const std::vector<std::string>& names);

class ComponentRegistry {
 public:
  /// Registers a component type.
  /// @throws std::invalid_argument on a duplicate or non-identifier type
  ///   name, malformed ports, duplicate algorithms or a missing factory.
  void add(ComponentInfo info);

  /// The entry for `type`, or nullptr.
  const ComponentInfo* find(std::string_view type) const;
  /// The entry for `type`.
  /// @throws InputError at `location`/`field`: "unknown component type 'x'
  ///   (known: a, b)".
  const ComponentInfo& at(std::string_view type, const SourceLocation& location,
                          const std::string& field) const;

  /// Registered type names, sorted.
  std::vector<std::string> names() const;
  /// One line per type, sorted: `type  description [algorithms: a, b]`.
  std::string describe() const;

  /// The algorithm `decl` runs: decl.algorithm, or the type's default.
  /// @throws InputError if the type is unknown or has no such algorithm.
  std::string resolve_algorithm(const ComponentDecl& decl, const std::string& field) const;

  /// Makes the component of `decl` with the registered factory.
  /// @throws InputError if the type is unknown; std::logic_error if the
  ///   factory returns null or a component whose ports differ from the
  ///   registered ones.
  std::unique_ptr<Component> create(const ComponentDecl& decl) const;

 private:
  std::map<std::string, ComponentInfo, std::less<>> entries_;
};

/// Creates every declared component with `registry`, connects the channels
/// and builds the system (all checks of SystemBuilder::build()).
/// @throws InputError on any wiring error (with the declarations' locations).
System build_system(const SystemSpec& spec, const ComponentRegistry& registry);

/// Checks `spec` against the registry's port declarations without creating
/// components: the same errors as build_system().
void check_system_spec(const SystemSpec& spec, const ComponentRegistry& registry);

}  // namespace strata
