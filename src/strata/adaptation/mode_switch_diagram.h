#pragma once
/// @file
/// The mode switch diagram MSD = (M, δ, map, m0) of the adaptation layer
/// (SPEC §1.1), read from a scenario's `adaptation:` block and checked before
/// the run.
///
/// Modes M map to component subsets, map: M → 2^C, each active component with
/// its chosen algorithm; the channels active in a mode are those whose both
/// ends are active. Transitions δ: M × P → M carry predicates P over the
/// variables of the active components' ports (message.h: a port `plan` of
/// type plan exposes `plan_feasible`, `plan_length`; a flag or number port
/// exposes its own name) plus the built-ins `time_s` and `time_in_mode_s`
/// (seconds since the current mode was entered).
///
/// Nested modes (a simplified statechart, no history):
///  - A mode with `modes:` is composite; the current mode is always a leaf.
///    Entering a composite mode enters its `initial` child (default: the
///    first child), recursively; m0 may name any mode.
///  - A mode's components are active in all its descendants; a child adds
///    components and may override the algorithm of an inherited one.
///  - The transitions of a mode apply while any of its descendants is
///    current. A transition whose target resolves to the current leaf is not
///    enabled; so `to: <an ancestor or the declaring composite mode itself>`
///    restarts that mode from its initial leaf unless already there. A leaf's
///    transition to itself is rejected (it could never fire).
///  - next_mode evaluates the transitions of the current leaf and of all its
///    ancestors; of the enabled ones the highest `priority` fires; ties go to
///    the outer mode (Stateflow's rule: an outer mode can always preempt its
///    children), then to declaration order. A predicate reading a variable
///    with no value yet is not enabled. At most one transition fires per call.
///
/// YAML format (every key except `modes` optional; unknown keys are errors):
///
///   adaptation:
///     components:                      # instance name: registry type
///       sensor: pose_sensor            #   (or {type: .., algorithm: ..})
///       tracker: person_tracker
///       planner: {type: rl_planner, algorithm: sarsa}   # initial/default algorithm
///       mpc: {type: mpc, algorithm: native}
///       holder: hold_position
///       kb: knowledge_base
///     channels:                        # directed, uniquely named: output -> input
///       - {id: pose_planner, from: sensor.pose, to: planner.pose}
///       - {id: plan, from: planner.reference, to: mpc.reference}
///       - {id: feasibility, from: mpc.result, to: planner.mpc, delayed: true}
///     initial: deliver                 # m0 (default: the first mode)
///     modes:
///       deliver:
///         components: [sensor, tracker, kb]
///         initial: drive               # default: the first child
///         transitions:
///           - {to: done, when: "tasks_left == 0", priority: 100}
///         modes:
///           drive:
///             components: [planner: sarsa, mpc: native]   # name or name: algorithm
///             transitions:
///               - {to: wait, when: "!plan_feasible", priority: 10}
///               - {to: careful, when: "min_person_distance < 1.0"}
///           careful:
///             components: [planner: sarsa, mpc: ipopt]
///             transitions:
///               - {to: drive, when: "min_person_distance > 1.5"}
///           wait:
///             components: [holder]
///             transitions:
///               - {to: drive, when: "time_in_mode_s > 2 && way_clear"}
///       done:
///         components: [sensor]
///
/// A predicate starting with `!` must be quoted (a plain `!x` is a YAML tag).
/// `priority` is an integer (default 0). `components:` may also be a map
/// `{planner: sarsa, sensor: ~}`.
///
/// Checks (each a one-line InputError `file:line:column: field: message`,
/// the field a dotted path such as `adaptation.modes.drive.transitions[0].when`):
/// shape and unknown keys; unknown component types and algorithms (from the
/// ComponentRegistry); the wiring (as SystemBuilder::build()); unknown,
/// duplicate or non-identifier mode names; unknown components in a mode;
/// in every leaf mode: required inputs driven by active components, no
/// variable exposed twice; predicate syntax (the column points into the
/// expression); predicates reading variables that some leaf in which they
/// are evaluated does not provide; modes unreachable from m0.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "strata/adaptation/component_registry.h"
#include "strata/adaptation/message.h"
#include "strata/adaptation/predicate.h"
#include "strata/adaptation/system.h"
#include "strata/core/error.h"

namespace YAML {
class Node;
}

namespace strata {

/// Variables every mode provides (filled in by ModeController).
inline constexpr const char* kBuiltinVariables[] = {"time_s", "time_in_mode_s"};

/// A transition that fired.
struct ModeSwitch {
  std::string from{};         ///< the current leaf
  std::string to{};           ///< the new leaf
  std::string target{};       ///< the mode named in `to:` (may be composite)
  std::string declared_in{};  ///< the mode that declares the transition
  std::string predicate{};    ///< its text
  int priority = 0;
  VariableMap values{};  ///< the values of the variables the predicate read
};

class ModeSwitchDiagram {
 public:
  /// Parses and checks the `adaptation:` block `node` of file `file`.
  /// @throws InputError (see the file comment).
  static ModeSwitchDiagram parse(const YAML::Node& node, const std::string& file,
                                 const ComponentRegistry& registry);

  ModeSwitchDiagram(ModeSwitchDiagram&&) noexcept;
  ModeSwitchDiagram& operator=(ModeSwitchDiagram&&) noexcept;
  ~ModeSwitchDiagram();

  /// The declared components and channels (build_system() makes the System).
  const SystemSpec& system_spec() const;

  /// m0 as written, and the leaf entered at the start.
  const std::string& initial_mode() const;
  const std::string& initial_leaf() const;
  /// All modes in declaration order (pre-order), and the leaves only.
  std::vector<std::string> modes() const;
  std::vector<std::string> leaf_modes() const;
  bool has_mode(std::string_view mode) const;
  bool is_leaf(std::string_view mode) const;
  /// The parent of `mode` ("" for a top-level mode).
  std::string parent(std::string_view mode) const;
  /// "deliver/drive": the names from the top level down.
  std::string path(std::string_view mode) const;
  /// The leaf entered when `mode` is entered.
  const std::string& entry_leaf(std::string_view mode) const;

  /// map(mode): the active components and their algorithms (inherited ones
  /// included; the innermost algorithm choice wins).
  /// @throws std::invalid_argument for an unknown mode.
  const Configuration& configuration(std::string_view mode) const;
  /// The ids of the channels active in `mode` (both ends active), sorted —
  /// what System::active_channels() reports once the mode is applied.
  std::vector<std::string> channels(std::string_view mode) const;
  /// The variables provided in `mode` (sorted; built-ins included).
  std::vector<std::string> variables(std::string_view mode) const;

  /// The diagram as an indented text tree, one mode per line with its own
  /// components (and algorithm choices), then its transitions; `*` marks the
  /// leaf entered first. For `strata validate`-style listings and logs.
  std::string describe() const;

  /// δ: the transition that fires from leaf `current` for `inputs`, or
  /// nullopt. A function of its arguments (see predicate.h on threads).
  /// @throws std::invalid_argument if `current` is not a leaf mode.
  std::optional<ModeSwitch> next_mode(std::string_view current, const VariableMap& inputs) const;

 private:
  struct Impl;
  explicit ModeSwitchDiagram(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Reads `path` and parses its `adaptation:` block (or the whole document
/// if it has no such key).
/// @throws InputError on unreadable files, YAML syntax errors and every
///   error of ModeSwitchDiagram::parse.
ModeSwitchDiagram load_mode_switch_diagram(const std::string& path,
                                           const ComponentRegistry& registry);
/// The same for YAML text; `source_name` names it in errors.
ModeSwitchDiagram parse_mode_switch_diagram_text(const std::string& yaml,
                                                 const std::string& source_name,
                                                 const ComponentRegistry& registry);

}  // namespace strata
