#include "strata/adaptation/system.h"

#include <algorithm>
#include <optional>
#include <set>
#include <stdexcept>
#include <utility>

namespace strata {

namespace {

struct InputSlot {
  std::optional<Message> message;
  bool updated = false;
  int driver = -1;  // index of the channel feeding this input, -1 if none
};

struct Node {
  std::string name;
  std::unique_ptr<Component> component;
  std::string algorithm;
  SourceLocation location;
  std::vector<InputSlot> inputs;
  std::vector<std::optional<Message>> outputs;
  std::vector<std::int64_t> output_step;          // per output port: the step() that sent it last
  std::vector<std::vector<int>> output_channels;  // per output port
  bool active = true;
};

struct ResolvedChannel {
  int from = -1;
  int from_port = -1;
  int to = -1;
  int to_port = -1;
  bool delayed = false;
};

}  // namespace

struct System::Impl {
  std::vector<Node> nodes;  // in add order
  std::map<std::string, int, std::less<>> index;
  std::vector<ChannelSpec> specs;
  std::vector<ResolvedChannel> channels;  // parallel to specs
  std::vector<int> order;                 // step order (node indices)
  Configuration config;
  std::vector<std::pair<int, Message>> pending;  // delayed deliveries of this step
  std::int64_t steps = 0;                        // step() calls so far

  bool channel_active(int c) const {
    const auto& ch = channels[static_cast<std::size_t>(c)];
    return nodes[static_cast<std::size_t>(ch.from)].active &&
           nodes[static_cast<std::size_t>(ch.to)].active;
  }
  void deliver(int c, Message message) {
    const auto& ch = channels[static_cast<std::size_t>(c)];
    InputSlot& slot =
        nodes[static_cast<std::size_t>(ch.to)].inputs[static_cast<std::size_t>(ch.to_port)];
    slot.message = std::move(message);
    slot.updated = true;
  }
  const Node* find(std::string_view name) const {
    auto it = index.find(name);
    return it == index.end() ? nullptr : &nodes[static_cast<std::size_t>(it->second)];
  }
};

// ---------------------------------------------------------------- context

namespace {
Node& node_of(std::vector<Node>& nodes, int component) {
  return nodes[static_cast<std::size_t>(component)];
}
}  // namespace

const std::string& ComponentContext::component_name() const {
  return node_of(system_.impl_->nodes, component_).name;
}

const std::string& ComponentContext::algorithm() const {
  return node_of(system_.impl_->nodes, component_).algorithm;
}

const Message* ComponentContext::input(std::string_view port) const {
  const Node& node = node_of(system_.impl_->nodes, component_);
  const int i = node.component->ports().input_index(port);
  if (i < 0) {
    throw std::logic_error("component '" + node.name + "' has no input port '" + std::string(port) +
                           "'");
  }
  const auto& slot = node.inputs[static_cast<std::size_t>(i)];
  return slot.message ? &*slot.message : nullptr;
}

bool ComponentContext::input_updated(std::string_view port) const {
  const Node& node = node_of(system_.impl_->nodes, component_);
  const int i = node.component->ports().input_index(port);
  if (i < 0) {
    throw std::logic_error("component '" + node.name + "' has no input port '" + std::string(port) +
                           "'");
  }
  return node.inputs[static_cast<std::size_t>(i)].updated;
}

void ComponentContext::throw_wrong_type(std::string_view port) const {
  const Node& node = node_of(system_.impl_->nodes, component_);
  const int i = node.component->ports().input_index(port);
  throw std::logic_error(
      "component '" + node.name + "': input '" + std::string(port) + "' carries " +
      to_string(node.component->ports().inputs[static_cast<std::size_t>(i)].type) +
      ", read as another type");
}

void ComponentContext::send(std::string_view port, Message message) {
  auto& impl = *system_.impl_;
  Node& node = node_of(impl.nodes, component_);
  const auto& outputs = node.component->ports().outputs;
  const int i = node.component->ports().output_index(port);
  if (i < 0) {
    throw std::logic_error("component '" + node.name + "' has no output port '" +
                           std::string(port) + "'");
  }
  const PortType declared = outputs[static_cast<std::size_t>(i)].type;
  if (type_of(message) != declared) {
    throw std::logic_error("component '" + node.name + "' sent " + to_string(type_of(message)) +
                           " on output '" + std::string(port) + "' of type " + to_string(declared));
  }
  for (int c : node.output_channels[static_cast<std::size_t>(i)]) {
    if (!impl.channel_active(c)) continue;
    if (impl.channels[static_cast<std::size_t>(c)].delayed) {
      impl.pending.emplace_back(c, message);
    } else {
      impl.deliver(c, message);
    }
  }
  node.outputs[static_cast<std::size_t>(i)] = std::move(message);
  node.output_step[static_cast<std::size_t>(i)] = impl.steps;
}

// ---------------------------------------------------------------- system

System::System(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
System::System(System&&) noexcept = default;
System& System::operator=(System&&) noexcept = default;
System::~System() = default;

void System::step(double time_s) {
  ++impl_->steps;
  for (int i : impl_->order) {
    Node& node = impl_->nodes[static_cast<std::size_t>(i)];
    if (!node.active) continue;
    ComponentContext context(*this, i, time_s);
    node.component->step(context);
    for (auto& slot : node.inputs) slot.updated = false;
  }
  auto pending = std::move(impl_->pending);
  impl_->pending.clear();
  for (auto& [channel, message] : pending) impl_->deliver(channel, std::move(message));
}

void System::configure(const Configuration& config) {
  Impl& impl = *impl_;
  for (const auto& [name, algorithm] : config.components) {
    if (impl.find(name) == nullptr) {
      throw InputError({}, "components." + name, "unknown component '" + name + "'");
    }
  }
  auto will_be_active = [&](int node) {
    return config.components.count(impl.nodes[static_cast<std::size_t>(node)].name) > 0;
  };
  for (int i : impl.order) {
    const Node& node = impl.nodes[static_cast<std::size_t>(i)];
    if (!will_be_active(i)) continue;
    const auto& inputs = node.component->ports().inputs;
    for (std::size_t p = 0; p < inputs.size(); ++p) {
      if (!inputs[p].required) continue;
      const int c = node.inputs[p].driver;
      const int from = impl.channels[static_cast<std::size_t>(c)].from;
      if (!will_be_active(from)) {
        throw InputError({}, node.name + "." + inputs[p].name,
                         "required input is driven by channel '" +
                             impl.specs[static_cast<std::size_t>(c)].id + "' from '" +
                             impl.nodes[static_cast<std::size_t>(from)].name +
                             "', which is not active");
      }
    }
  }

  std::vector<bool> was_channel_active(impl.channels.size());
  for (std::size_t c = 0; c < impl.channels.size(); ++c) {
    was_channel_active[c] = impl.channel_active(static_cast<int>(c));
  }
  std::vector<bool> was_active(impl.nodes.size());
  for (std::size_t i = 0; i < impl.nodes.size(); ++i) {
    was_active[i] = impl.nodes[i].active;
    impl.nodes[i].active = will_be_active(static_cast<int>(i));
  }
  for (std::size_t c = 0; c < impl.channels.size(); ++c) {
    if (was_channel_active[c] && !impl.channel_active(static_cast<int>(c))) {
      const auto& ch = impl.channels[c];
      auto& slot =
          impl.nodes[static_cast<std::size_t>(ch.to)].inputs[static_cast<std::size_t>(ch.to_port)];
      slot.message.reset();
      slot.updated = false;
    }
  }
  // Leaving components first, so a component that enters may take over
  // resources the leaving one held.
  for (int i : impl.order) {
    Node& node = impl.nodes[static_cast<std::size_t>(i)];
    if (was_active[static_cast<std::size_t>(i)] && !node.active) node.component->deactivate();
  }
  for (int i : impl.order) {
    Node& node = impl.nodes[static_cast<std::size_t>(i)];
    if (!node.active) continue;
    const std::string& algorithm = config.components.find(node.name)->second;
    if (!was_active[static_cast<std::size_t>(i)] || algorithm != node.algorithm) {
      node.algorithm = algorithm;
      node.component->activate(node.algorithm);
    }
  }
  impl.config = config;
}

const Configuration& System::configuration() const {
  return impl_->config;
}

std::vector<std::string> System::step_order() const {
  std::vector<std::string> out;
  for (int i : impl_->order) out.push_back(impl_->nodes[static_cast<std::size_t>(i)].name);
  return out;
}

std::vector<std::string> System::active_components() const {
  std::vector<std::string> out;
  for (int i : impl_->order) {
    const Node& node = impl_->nodes[static_cast<std::size_t>(i)];
    if (node.active) out.push_back(node.name);
  }
  return out;
}

std::vector<std::string> System::active_channels() const {
  std::vector<std::string> out;
  for (std::size_t c = 0; c < impl_->channels.size(); ++c) {
    if (impl_->channel_active(static_cast<int>(c))) out.push_back(impl_->specs[c].id);
  }
  std::sort(out.begin(), out.end());
  return out;
}

const std::vector<ChannelSpec>& System::channels() const {
  return impl_->specs;
}

bool System::is_active(std::string_view component) const {
  const Node* node = impl_->find(component);
  return node != nullptr && node->active;
}

Component* System::component(std::string_view name) const {
  const Node* node = impl_->find(name);
  return node == nullptr ? nullptr : node->component.get();
}

const Message* System::output(std::string_view component, std::string_view port) const {
  const Node* node = impl_->find(component);
  if (node == nullptr) return nullptr;
  const int i = node->component->ports().output_index(port);
  if (i < 0) return nullptr;
  const auto& value = node->outputs[static_cast<std::size_t>(i)];
  return value ? &*value : nullptr;
}

const Message* System::fresh_output(std::string_view component, std::string_view port) const {
  const Node* node = impl_->find(component);
  if (node == nullptr) return nullptr;
  const int i = node->component->ports().output_index(port);
  if (i < 0) return nullptr;
  const auto p = static_cast<std::size_t>(i);
  if (node->output_step[p] != impl_->steps || impl_->steps == 0) return nullptr;
  return node->outputs[p] ? &*node->outputs[p] : nullptr;
}

VariableMap System::variables() const {
  VariableMap out;
  for (int i : impl_->order) {
    const Node& node = impl_->nodes[static_cast<std::size_t>(i)];
    if (!node.active) continue;
    const auto& outputs = node.component->ports().outputs;
    for (std::size_t p = 0; p < outputs.size(); ++p) {
      if (node.outputs[p]) append_variables(outputs[p].name, *node.outputs[p], out);
    }
  }
  return out;
}

// ---------------------------------------------------------------- builder

struct SystemBuilder::Pending {
  struct Entry {
    std::string name;
    std::unique_ptr<Component> component;
    AddOptions options;
  };
  std::vector<Entry> components;
  std::vector<ChannelSpec> channels;
};

SystemBuilder::SystemBuilder() : pending_(std::make_unique<Pending>()) {}
SystemBuilder::~SystemBuilder() = default;

void SystemBuilder::add_component(std::string name, std::unique_ptr<Component> component,
                                  AddOptions options) {
  if (!pending_) throw std::logic_error("SystemBuilder used after build()");
  if (!component) throw std::invalid_argument("SystemBuilder::add: null component '" + name + "'");
  pending_->components.push_back({std::move(name), std::move(component), std::move(options)});
}

void SystemBuilder::connect(std::string from_component, std::string from_port,
                            std::string to_component, std::string to_port, std::string channel_id) {
  connect(ChannelSpec{.id = std::move(channel_id),
                      .from = {std::move(from_component), std::move(from_port)},
                      .to = {std::move(to_component), std::move(to_port)}});
}

void SystemBuilder::connect(ChannelSpec channel) {
  if (!pending_) throw std::logic_error("SystemBuilder used after build()");
  pending_->channels.push_back(std::move(channel));
}

namespace {

// Kahn's algorithm over the non-delayed channels; among the ready components
// the one added first goes first, so the order is reproducible.
std::vector<int> topological_order(std::size_t n, const std::vector<ResolvedChannel>& channels,
                                   std::vector<int>* unordered) {
  std::vector<int> indegree(n, 0);
  for (const auto& ch : channels) {
    if (!ch.delayed) ++indegree[static_cast<std::size_t>(ch.to)];
  }
  std::vector<int> order;
  std::vector<bool> done(n, false);
  for (;;) {
    int next = -1;
    for (std::size_t i = 0; i < n; ++i) {
      if (!done[i] && indegree[i] == 0) {
        next = static_cast<int>(i);
        break;
      }
    }
    if (next < 0) break;
    done[static_cast<std::size_t>(next)] = true;
    order.push_back(next);
    for (const auto& ch : channels) {
      if (!ch.delayed && ch.from == next) --indegree[static_cast<std::size_t>(ch.to)];
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!done[i]) unordered->push_back(static_cast<int>(i));
  }
  return order;
}

// A cycle of non-delayed channels among the components left unordered by
// Kahn's algorithm (each of them has a predecessor that is also left over).
std::vector<int> find_cycle(const std::vector<int>& unordered,
                            const std::vector<ResolvedChannel>& channels) {
  std::set<int> left(unordered.begin(), unordered.end());
  // Walk backwards along incoming channels until a component repeats.
  std::vector<int> path_channels;  // path_channels[k] enters walk_nodes[k]
  std::vector<int> walk_nodes;
  std::map<int, int> position;  // node -> index in walk_nodes
  int node = unordered.front();
  while (position.find(node) == position.end()) {
    position[node] = static_cast<int>(walk_nodes.size());
    walk_nodes.push_back(node);
    int incoming = -1;
    for (std::size_t c = 0; c < channels.size(); ++c) {
      if (!channels[c].delayed && channels[c].to == node && left.count(channels[c].from) > 0) {
        incoming = static_cast<int>(c);
        break;
      }
    }
    path_channels.push_back(incoming);
    node = channels[static_cast<std::size_t>(incoming)].from;
  }
  std::vector<int> cycle(path_channels.begin() + position[node], path_channels.end());
  std::reverse(cycle.begin(), cycle.end());  // now in message direction
  return cycle;
}

}  // namespace

System SystemBuilder::build() {
  if (!pending_) throw std::logic_error("SystemBuilder::build() called twice");
  auto pending = std::move(pending_);
  auto impl = std::make_unique<System::Impl>();

  for (auto& entry : pending->components) {
    const std::string field = "components." + entry.name;
    if (!is_identifier(entry.name)) {
      throw InputError(entry.options.location, field,
                       "component name '" + entry.name + "' is not an identifier");
    }
    if (impl->index.count(entry.name) > 0) {
      throw InputError(entry.options.location, field, "duplicate component name");
    }
    Node node;
    node.name = entry.name;
    node.algorithm = entry.options.algorithm;
    node.location = entry.options.location;
    const PortSpecs& ports = entry.component->ports();
    node.inputs.resize(ports.inputs.size());
    node.outputs.resize(ports.outputs.size());
    node.output_step.assign(ports.outputs.size(), -1);
    node.output_channels.resize(ports.outputs.size());
    node.component = std::move(entry.component);
    impl->index[node.name] = static_cast<int>(impl->nodes.size());
    impl->nodes.push_back(std::move(node));
  }

  std::map<std::string, int, std::less<>> channel_ids;
  for (auto& spec : pending->channels) {
    const std::string field = "channels." + spec.id;
    if (!is_identifier(spec.id)) {
      throw InputError(spec.location, spec.id.empty() ? std::string("channels") : field,
                       "channel id '" + spec.id + "' is not an identifier");
    }
    if (!channel_ids.emplace(spec.id, static_cast<int>(impl->specs.size())).second) {
      throw InputError(spec.location, field, "duplicate channel id");
    }
    ResolvedChannel ch;
    ch.delayed = spec.delayed;
    auto from = impl->index.find(spec.from.component);
    if (from == impl->index.end()) {
      throw InputError(spec.location, field + ".from",
                       "unknown component '" + spec.from.component + "'");
    }
    ch.from = from->second;
    const PortSpecs& from_ports = impl->nodes[static_cast<std::size_t>(ch.from)].component->ports();
    ch.from_port = from_ports.output_index(spec.from.port);
    if (ch.from_port < 0) {
      throw InputError(spec.location, field + ".from",
                       "component '" + spec.from.component + "' has no output port '" +
                           spec.from.port + "' (outputs: " + from_ports.output_list() + ")");
    }
    auto to = impl->index.find(spec.to.component);
    if (to == impl->index.end()) {
      throw InputError(spec.location, field + ".to",
                       "unknown component '" + spec.to.component + "'");
    }
    ch.to = to->second;
    Node& to_node = impl->nodes[static_cast<std::size_t>(ch.to)];
    const PortSpecs& to_ports = to_node.component->ports();
    ch.to_port = to_ports.input_index(spec.to.port);
    if (ch.to_port < 0) {
      throw InputError(spec.location, field + ".to",
                       "component '" + spec.to.component + "' has no input port '" + spec.to.port +
                           "' (inputs: " + to_ports.input_list() + ")");
    }
    const PortType from_type = from_ports.outputs[static_cast<std::size_t>(ch.from_port)].type;
    const PortType to_type = to_ports.inputs[static_cast<std::size_t>(ch.to_port)].type;
    if (from_type != to_type) {
      throw InputError(spec.location, field,
                       "type mismatch: " + spec.from.component + "." + spec.from.port + " is " +
                           to_string(from_type) + " but " + spec.to.component + "." + spec.to.port +
                           " is " + to_string(to_type));
    }
    InputSlot& slot = to_node.inputs[static_cast<std::size_t>(ch.to_port)];
    if (slot.driver >= 0) {
      throw InputError(spec.location, field + ".to",
                       "input " + spec.to.component + "." + spec.to.port +
                           " is already driven by channel '" +
                           impl->specs[static_cast<std::size_t>(slot.driver)].id + "'");
    }
    slot.driver = static_cast<int>(impl->specs.size());
    impl->nodes[static_cast<std::size_t>(ch.from)]
        .output_channels[static_cast<std::size_t>(ch.from_port)]
        .push_back(slot.driver);
    impl->channels.push_back(ch);
    impl->specs.push_back(std::move(spec));
  }

  for (const Node& node : impl->nodes) {
    const auto& inputs = node.component->ports().inputs;
    for (std::size_t p = 0; p < inputs.size(); ++p) {
      if (inputs[p].required && node.inputs[p].driver < 0) {
        throw InputError(node.location, node.name + "." + inputs[p].name,
                         "required input is not connected");
      }
    }
  }

  std::vector<int> unordered;
  impl->order = topological_order(impl->nodes.size(), impl->channels, &unordered);
  if (!unordered.empty()) {
    const std::vector<int> cycle = find_cycle(unordered, impl->channels);
    std::string path;
    for (int c : cycle) {
      path +=
          impl->nodes[static_cast<std::size_t>(impl->channels[static_cast<std::size_t>(c)].from)]
              .name;
      path += " -> ";
    }
    path += impl->nodes[static_cast<std::size_t>(
                            impl->channels[static_cast<std::size_t>(cycle.front())].from)]
                .name;
    const ChannelSpec& first = impl->specs[static_cast<std::size_t>(cycle.front())];
    throw InputError(
        first.location, "channels." + first.id,
        "channels form a cycle without a delayed channel: " + path + " (mark one of them delayed)");
  }

  for (const Node& node : impl->nodes) impl->config.components[node.name] = node.algorithm;
  System system(std::move(impl));
  for (int i : system.impl_->order) {
    Node& node = system.impl_->nodes[static_cast<std::size_t>(i)];
    node.component->activate(node.algorithm);
  }
  return system;
}

}  // namespace strata
