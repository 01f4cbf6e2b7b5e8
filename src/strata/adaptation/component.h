#pragma once
/// @file
/// A component of the adaptation layer's system (C, CH) (SPEC §1.1): a
/// sensor, a person tracker, a planner, an MPC solver, the knowledge base, ...
/// Each component type declares its typed input and output ports once (a
/// PortSpecs value, like BehaviorTree.CPP's provided ports); the System checks
/// the wiring against these declarations when it is built and delivers the
/// messages.
///
/// Interface (Drake model): the public `step`, `activate`, `deactivate` are
/// non-virtual and call the private `do_*` hooks, which subclasses override.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "strata/adaptation/message.h"

namespace strata {

/// One typed port. Names are identifiers ([A-Za-z_][A-Za-z0-9_]*) because
/// they also name the predicate variables of the port (message.h).
struct PortSpec {
  std::string name{};
  PortType type = PortType::kNumber;
  /// A required input must be driven by a channel (in the whole system and in
  /// every mode that activates the component). Ignored for outputs.
  bool required = true;
  std::string description{};

  bool operator==(const PortSpec&) const = default;
};

/// The ports of a component type, declared once.
struct PortSpecs {
  std::vector<PortSpec> inputs{};
  std::vector<PortSpec> outputs{};

  /// Index of the input/output named `name`, or -1.
  int input_index(std::string_view name) const;
  int output_index(std::string_view name) const;
  /// "a, b, c" (for messages); "none" when empty.
  std::string input_list() const;
  std::string output_list() const;

  bool operator==(const PortSpecs&) const = default;
};

/// Checks port names (identifiers, unique per direction).
/// @throws std::invalid_argument naming the offending port (a programming
///   error of the component's author, not user input).
void validate_port_specs(const PortSpecs& ports);

/// Is `name` an identifier [A-Za-z_][A-Za-z0-9_]*? (component, port, mode names)
bool is_identifier(std::string_view name);

class System;

/// What a component sees during its step: the messages on its inputs and a
/// way to send on its outputs. Made by the System only.
class ComponentContext {
 public:
  double time_s() const { return time_s_; }
  const std::string& component_name() const;
  /// The algorithm chosen for the component by the current configuration
  /// ("" when the component has no algorithm choice).
  const std::string& algorithm() const;

  /// The last message received on input `port`, or nullptr if none yet (or
  /// since its channel was deactivated).
  /// @throws std::logic_error if the component has no such input.
  const Message* input(std::string_view port) const;
  /// input(port) as a T, or nullptr if no message yet.
  /// @throws std::logic_error if the port is unknown or carries another type.
  template <class T>
  const T* input_as(std::string_view port) const {
    const Message* m = input(port);
    if (m == nullptr) return nullptr;
    const T* value = std::get_if<T>(m);
    if (value == nullptr) throw_wrong_type(port);
    return value;
  }
  /// Did a message arrive on `port` since this component's previous step?
  bool input_updated(std::string_view port) const;

  /// Sends `message` on output `port`: delivered to every input the port
  /// drives over an active channel (at once, or after this step on a delayed
  /// channel).
  /// @throws std::logic_error if the port is unknown or the type differs from
  ///   the declared one.
  void send(std::string_view port, Message message);

 private:
  friend class System;
  ComponentContext(System& system, int component, double time_s)
      : system_(system), component_(component), time_s_(time_s) {}
  [[noreturn]] void throw_wrong_type(std::string_view port) const;

  System& system_;
  int component_;
  double time_s_;
};

/// Base class of all components. Owned by the System (unique_ptr).
class Component {
 public:
  virtual ~Component();
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  /// The declared ports (fixed for the component's life).
  const PortSpecs& ports() const { return ports_; }

  /// One tick while active: read inputs, send outputs.
  void step(ComponentContext& context) {
    do_step(context);
    ++step_count_;
  }
  /// Called when the component becomes active, or stays active with another
  /// algorithm (`algorithm` = "" when the component has no choice).
  void activate(std::string_view algorithm) { do_activate(algorithm); }
  /// Called when the component leaves the active set.
  void deactivate() { do_deactivate(); }

  /// Steps completed so far (all activations). Whether a step produced an
  /// output is System::fresh_output's to say, not this count's.
  std::int64_t step_count() const { return step_count_; }

 protected:
  /// @throws std::invalid_argument if the ports are malformed (validate_port_specs).
  explicit Component(PortSpecs ports);

 private:
  virtual void do_step(ComponentContext& context) = 0;
  virtual void do_activate(std::string_view algorithm);
  virtual void do_deactivate();

  PortSpecs ports_;
  std::int64_t step_count_ = 0;
};

}  // namespace strata
