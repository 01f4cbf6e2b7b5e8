#pragma once
/// @file
/// The adaptation layer's system (C, CH) (SPEC §1.1): components C and
/// directed, uniquely named channels CH ⊆ C × C × Id from an output port to an
/// input port, built once by a single-use SystemBuilder (Drake's
/// DiagramBuilder model) and validated when built.
///
/// Execution. `System::step(t)` steps every *active* component once, in a
/// fixed order that is topological over the channels: a producer steps before
/// its consumers, so a message sent on an ordinary channel reaches its
/// consumer in the same step. A cycle of channels is an error unless at least
/// one channel on it is marked `delayed`: a delayed channel is left out of the
/// ordering and its message is delivered after the step, so the consumer sees
/// it in the next step (a unit delay, e.g. MPC feasibility fed back to the
/// planner). Ties in the order are broken by the order of `add`.
/// An input holds the last message received (sample and hold); outputs keep
/// the last message sent.
///
/// Re-configuration without restart. The System keeps all components; a
/// Configuration names the active ones (and the algorithm of each). A channel
/// is active when both its ends are active. `configure` calls `deactivate` on
/// components that leave the set, `activate(algorithm)` on those that enter
/// it or change algorithm, and clears the inputs fed by channels that became
/// inactive, so a component never reads a message from a deactivated source.
/// After `build()` every component is active with the algorithm given to add.

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "strata/adaptation/component.h"
#include "strata/adaptation/message.h"
#include "strata/core/error.h"

namespace strata {

/// One end of a channel: a component instance and one of its ports.
struct Endpoint {
  std::string component{};
  std::string port{};
};

/// A channel (from, to, id): `from` names an output port, `to` an input port.
struct ChannelSpec {
  std::string id{};
  Endpoint from{};
  Endpoint to{};
  bool delayed = false;       ///< unit delay; breaks ordering cycles (see file comment)
  SourceLocation location{};  ///< where it was declared, for errors (may be empty)
};

/// The active components by name, each with its algorithm ("" = none).
struct Configuration {
  std::map<std::string, std::string, std::less<>> components{};

  bool operator==(const Configuration&) const = default;
};

class SystemBuilder;

/// A validated system of components and channels. Move-only.
class System {
 public:
  System(System&&) noexcept;
  System& operator=(System&&) noexcept;
  ~System();

  /// Steps the active components once, in step order, at time `time_s`.
  void step(double time_s);

  /// Makes `config` the active set (see file comment).
  /// @throws InputError (field `components.<name>`) if it names an unknown
  ///   component, or (field = port path `component.port`) if an active
  ///   component's required input is not driven by an active channel; the
  ///   system is unchanged then.
  void configure(const Configuration& config);
  const Configuration& configuration() const;

  /// All component names in step order.
  std::vector<std::string> step_order() const;
  /// Active component names in step order.
  std::vector<std::string> active_components() const;
  /// Ids of the active channels, sorted.
  std::vector<std::string> active_channels() const;
  /// All channels in declaration order.
  const std::vector<ChannelSpec>& channels() const;
  bool is_active(std::string_view component) const;

  /// The component named `name`, or nullptr.
  Component* component(std::string_view name) const;
  /// The last message sent on `component.port`, or nullptr.
  const Message* output(std::string_view component, std::string_view port) const;
  /// The message sent on `component.port` during the latest step(), or
  /// nullptr when the component did not send on it then (it was inactive,
  /// or returned without sending). An actuator's command must come from
  /// here: output() keeps the previous tick's message, which would be
  /// applied again.
  const Message* fresh_output(std::string_view component, std::string_view port) const;
  /// The predicate variables (message.h) of the last message on every output
  /// port of every active component. Ports that have sent nothing yet give no
  /// variables.
  VariableMap variables() const;

 private:
  friend class SystemBuilder;
  friend class ComponentContext;
  struct Impl;
  explicit System(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Options of SystemBuilder::add.
struct AddOptions {
  std::string algorithm{};    ///< the initial algorithm ("" = none)
  SourceLocation location{};  ///< where the component was declared, for errors
};

/// Collects components and channels, then `build()` validates and returns the
/// System. Single use: after build() the builder is empty and must not be used.
class SystemBuilder {
 public:
  SystemBuilder();
  ~SystemBuilder();
  SystemBuilder(const SystemBuilder&) = delete;
  SystemBuilder& operator=(const SystemBuilder&) = delete;

  /// Adds `component` under the instance name `name`; returns a plain
  /// pointer for the caller's use (the System owns the component).
  template <class T>
  T* add(std::string name, std::unique_ptr<T> component, AddOptions options = {}) {
    T* raw = component.get();
    add_component(std::move(name), std::unique_ptr<Component>(std::move(component)),
                  std::move(options));
    return raw;
  }

  /// Declares channel `channel_id` from output `from_component.from_port` to
  /// input `to_component.to_port`.
  void connect(std::string from_component, std::string from_port, std::string to_component,
               std::string to_port, std::string channel_id);
  /// The general form (delayed channels, source locations).
  void connect(ChannelSpec channel);

  /// Validates and returns the system. Checks, in this order, each failure a
  /// one-line InputError:
  ///  - component names: identifiers, unique          (field `components.<name>`)
  ///  - per channel: id an identifier and unique      (field `channels.<id>`)
  ///    unknown component or port                     (field `channels.<id>.from|to`)
  ///    port types differ                             (field `channels.<id>`)
  ///    input already driven by another channel       (field `channels.<id>.to`)
  ///  - required inputs not connected                 (field `<component>.<port>`)
  ///  - a cycle without a delayed channel             (field `channels.<id>`)
  /// @throws std::logic_error if called twice.
  System build();

 private:
  void add_component(std::string name, std::unique_ptr<Component> component, AddOptions options);
  struct Pending;
  std::unique_ptr<Pending> pending_;
};

}  // namespace strata
