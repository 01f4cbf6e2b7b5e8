#include "strata/adaptation/mode_switch_diagram.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <deque>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace strata {
namespace {

struct Transition {
  std::string to;
  int to_mode = -1;
  int to_leaf = -1;
  Predicate predicate;
  int priority = 0;
  SourceLocation location;
  SourceLocation when_location;
  std::string field;
};

struct ModeEntry {
  std::string component;
  std::string algorithm;  // "" = inherited or the declaration's
  SourceLocation location;
  std::string field;
};

struct Mode {
  std::string name;
  int parent = -1;
  std::vector<int> children;
  std::string initial_child;  // as written ("" = the first child)
  SourceLocation initial_location;
  SourceLocation location;
  std::string field;
  std::vector<ModeEntry> components;
  std::vector<Transition> transitions;
  // Derived:
  int entry_leaf = -1;
  Configuration config;
  std::set<std::string, std::less<>> variables;
  std::vector<std::pair<int, int>> candidates;  // (mode, transition) in firing order; leaves only
};

template <class Set>
std::string join_set(const Set& names) {
  return join_names(std::vector<std::string>(names.begin(), names.end()));
}

// ------------------------------------------------------------ YAML helpers

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  SourceLocation where(const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();
    if (mark.is_null()) return {file_, 0, 0};
    return {file_, mark.line + 1, mark.column + 1};
  }
  [[noreturn]] void fail(const YAML::Node& node, const std::string& field,
                         const std::string& message) const {
    throw InputError(where(node), field, message);
  }

  void expect_map(const YAML::Node& node, const std::string& field) const {
    if (!node.IsMap()) fail(node, field, "expected a map");
  }
  void expect_sequence(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence()) fail(node, field, "expected a list");
  }
  std::string scalar(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "expected a string");
    return node.Scalar();
  }
  std::string identifier(const YAML::Node& node, const std::string& field, const char* what) const {
    std::string s = scalar(node, field);
    if (!is_identifier(s))
      fail(node, field, std::string(what) + " '" + s + "' is not an identifier");
    return s;
  }
  // Rejects keys outside `allowed` and repeated keys (yaml-cpp keeps both).
  void check_keys(const YAML::Node& map, const std::string& field,
                  const std::vector<std::string>& allowed) const {
    std::set<std::string> seen;
    for (const auto& kv : map) {
      const std::string key = scalar(kv.first, field);
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        fail(kv.first, field, "unknown key '" + key + "' (expected: " + join_names(allowed) + ")");
      }
      if (!seen.insert(key).second) fail(kv.first, field, "duplicate key '" + key + "'");
    }
  }
  // The key nodes of a map, in order, rejecting repeats.
  std::vector<std::pair<YAML::Node, YAML::Node>> entries(const YAML::Node& map,
                                                         const std::string& field) const {
    std::vector<std::pair<YAML::Node, YAML::Node>> out;
    std::set<std::string> seen;
    for (const auto& kv : map) {
      const std::string key = scalar(kv.first, field);
      if (!seen.insert(key).second) fail(kv.first, field, "duplicate key '" + key + "'");
      out.emplace_back(kv.first, kv.second);
    }
    return out;
  }
  int integer(const YAML::Node& node, const std::string& field) const {
    try {
      if (node.IsScalar()) return node.as<int>();
    } catch (const YAML::Exception&) {
    }
    fail(node, field, "expected an integer");
  }
  bool boolean(const YAML::Node& node, const std::string& field) const {
    try {
      if (node.IsScalar()) return node.as<bool>();
    } catch (const YAML::Exception&) {
    }
    fail(node, field, "expected true or false");
  }

 private:
  std::string file_;
};

Endpoint parse_endpoint(const Reader& r, const YAML::Node& node, const std::string& field) {
  const std::string text = r.scalar(node, field);
  const auto dot = text.find('.');
  if (dot == std::string::npos || text.find('.', dot + 1) != std::string::npos ||
      !is_identifier(text.substr(0, dot)) || !is_identifier(text.substr(dot + 1))) {
    r.fail(node, field, "expected component.port, got '" + text + "'");
  }
  return {text.substr(0, dot), text.substr(dot + 1)};
}

// ------------------------------------------------------------ diagram

struct DiagramData {
  SystemSpec spec;
  std::vector<Mode> modes;  // pre-order
  std::map<std::string, int, std::less<>> index;
  std::string initial;
  int initial_mode = -1;

  const Mode& mode(std::string_view name) const {
    auto it = index.find(name);
    if (it == index.end()) throw std::invalid_argument("unknown mode '" + std::string(name) + "'");
    return modes[static_cast<std::size_t>(it->second)];
  }
  std::string path(int m) const {
    std::string out = modes[static_cast<std::size_t>(m)].name;
    for (int p = modes[static_cast<std::size_t>(m)].parent; p >= 0;
         p = modes[static_cast<std::size_t>(p)].parent) {
      out = modes[static_cast<std::size_t>(p)].name + "/" + out;
    }
    return out;
  }
  bool is_ancestor_or_self(int ancestor, int m) const {
    for (; m >= 0; m = modes[static_cast<std::size_t>(m)].parent) {
      if (m == ancestor) return true;
    }
    return false;
  }
  std::vector<int> leaves_under(int m) const {
    std::vector<int> out;
    for (std::size_t i = 0; i < modes.size(); ++i) {
      if (modes[i].children.empty() && is_ancestor_or_self(m, static_cast<int>(i))) {
        out.push_back(static_cast<int>(i));
      }
    }
    return out;
  }
};

class Parser {
 public:
  Parser(const std::string& file, const ComponentRegistry& registry, DiagramData& impl)
      : r_(file), registry_(registry), d_(impl) {}

  void run(const YAML::Node& root) {
    const std::string top = "adaptation";
    r_.expect_map(root, top);
    r_.check_keys(root, top, {"components", "channels", "initial", "modes"});
    if (root["components"]) parse_components(root["components"], top + ".components");
    if (root["channels"]) parse_channels(root["channels"], top + ".channels");
    try {
      check_system_spec(d_.spec, registry_);
    } catch (const InputError& e) {
      const bool declared =
          e.field().rfind("components.", 0) == 0 || e.field().rfind("channels.", 0) == 0;
      throw InputError(e.location(), declared ? top + "." + e.field() : e.field(), e.message());
    }
    if (!root["modes"]) r_.fail(root, top, "missing key 'modes'");
    const YAML::Node modes = root["modes"];
    r_.expect_map(modes, top + ".modes");
    if (modes.size() == 0) r_.fail(modes, top + ".modes", "at least one mode is needed");
    for (const auto& [key, value] : r_.entries(modes, top + ".modes")) {
      parse_mode(key, value, -1, top + ".modes");
    }
    resolve_initial(root, top);
    derive_configurations();
    compile_transitions();
    check_reachable();
  }

 private:
  void parse_components(const YAML::Node& node, const std::string& field) {
    r_.expect_map(node, field);
    for (const auto& [key, value] : r_.entries(node, field)) {
      const std::string name = r_.identifier(key, field, "component name");
      const std::string f = field + "." + name;
      ComponentDecl decl{.name = name, .location = r_.where(key)};
      if (value.IsScalar()) {
        decl.type = value.Scalar();
      } else {
        r_.expect_map(value, f);
        r_.check_keys(value, f, {"type", "algorithm"});
        if (!value["type"]) r_.fail(value, f, "missing key 'type'");
        decl.type = r_.scalar(value["type"], f + ".type");
        if (value["algorithm"]) decl.algorithm = r_.scalar(value["algorithm"], f + ".algorithm");
      }
      const SourceLocation type_location = r_.where(value.IsMap() ? value["type"] : value);
      registry_.at(decl.type, type_location, f + ".type");
      if (value.IsMap() && value["algorithm"]) {
        ComponentDecl located = decl;
        located.location = r_.where(value["algorithm"]);
        registry_.resolve_algorithm(located, f);
      }
      d_.spec.components.push_back(std::move(decl));
    }
  }

  void parse_channels(const YAML::Node& node, const std::string& field) {
    r_.expect_sequence(node, field);
    for (std::size_t i = 0; i < node.size(); ++i) {
      const YAML::Node item = node[i];
      const std::string f = field + "[" + std::to_string(i) + "]";
      r_.expect_map(item, f);
      r_.check_keys(item, f, {"id", "from", "to", "delayed"});
      for (const char* key : {"id", "from", "to"}) {
        if (!item[key]) r_.fail(item, f, std::string("missing key '") + key + "'");
      }
      ChannelSpec spec{.id = r_.identifier(item["id"], f + ".id", "channel id"),
                       .from = parse_endpoint(r_, item["from"], f + ".from"),
                       .to = parse_endpoint(r_, item["to"], f + ".to"),
                       .location = r_.where(item)};
      if (item["delayed"]) spec.delayed = r_.boolean(item["delayed"], f + ".delayed");
      d_.spec.channels.push_back(std::move(spec));
    }
  }

  const ComponentDecl* find_component(std::string_view name) const {
    for (const auto& c : d_.spec.components) {
      if (c.name == name) return &c;
    }
    return nullptr;
  }

  void add_mode_component(Mode& mode, const YAML::Node& name_node, const YAML::Node* algorithm,
                          const std::string& field) {
    ModeEntry entry;
    entry.component = r_.scalar(name_node, field);
    entry.location = r_.where(name_node);
    entry.field = field;
    if (find_component(entry.component) == nullptr) {
      r_.fail(name_node, field,
              "unknown component '" + entry.component + "' (declared: " + declared_names() + ")");
    }
    if (algorithm != nullptr && !algorithm->IsNull()) {
      entry.algorithm = r_.scalar(*algorithm, field);
      entry.location = r_.where(*algorithm);
    }
    for (const auto& other : mode.components) {
      if (other.component == entry.component) {
        r_.fail(name_node, field, "component '" + entry.component + "' listed twice");
      }
    }
    mode.components.push_back(std::move(entry));
  }

  std::string declared_names() const {
    std::vector<std::string> names;
    for (const auto& c : d_.spec.components) names.push_back(c.name);
    return join_names(names);
  }

  void parse_mode_components(Mode& mode, const YAML::Node& node, const std::string& field) {
    if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) {
        const YAML::Node item = node[i];
        const std::string f = field + "[" + std::to_string(i) + "]";
        if (item.IsMap()) {
          if (item.size() != 1) r_.fail(item, f, "expected a name or one 'name: algorithm' pair");
          const auto kv = *item.begin();
          const YAML::Node value = kv.second;
          add_mode_component(mode, kv.first, &value, f);
        } else {
          add_mode_component(mode, item, nullptr, f);
        }
      }
    } else if (node.IsMap()) {
      for (const auto& [key, value] : r_.entries(node, field)) {
        add_mode_component(mode, key, &value, field + "." + key.Scalar());
      }
    } else if (!node.IsNull()) {
      r_.fail(node, field, "expected a list of components");
    }
  }

  void parse_mode(const YAML::Node& key, const YAML::Node& value, int parent,
                  const std::string& parent_field) {
    Mode mode;
    mode.name = r_.identifier(key, parent_field, "mode name");
    mode.field = parent_field + "." + mode.name;
    mode.location = r_.where(key);
    mode.parent = parent;
    if (d_.index.count(mode.name) > 0) {
      r_.fail(key, mode.field,
              "duplicate mode name (also " + d_.path(d_.index.at(mode.name)) +
                  "); mode names are global");
    }
    const int id = static_cast<int>(d_.modes.size());
    d_.index[mode.name] = id;
    if (parent >= 0) d_.modes[static_cast<std::size_t>(parent)].children.push_back(id);
    const std::string field = mode.field;
    d_.modes.push_back(std::move(mode));
    if (value.IsNull()) return;
    r_.expect_map(value, field);
    r_.check_keys(value, field, {"components", "description", "initial", "modes", "transitions"});
    if (value["description"]) r_.scalar(value["description"], field + ".description");
    if (value["components"]) {
      parse_mode_components(d_.modes[static_cast<std::size_t>(id)], value["components"],
                            field + ".components");
    }
    if (value["transitions"]) parse_transitions(id, value["transitions"], field + ".transitions");
    if (value["modes"]) {
      const YAML::Node children = value["modes"];
      r_.expect_map(children, field + ".modes");
      if (children.size() == 0) r_.fail(children, field + ".modes", "expected at least one mode");
      for (const auto& [k, v] : r_.entries(children, field + ".modes")) {
        parse_mode(k, v, id, field + ".modes");
      }
    }
    if (value["initial"]) {
      Mode& m = d_.modes[static_cast<std::size_t>(id)];
      m.initial_child = r_.identifier(value["initial"], field + ".initial", "mode name");
      m.initial_location = r_.where(value["initial"]);
      if (!value["modes"]) r_.fail(value["initial"], field + ".initial", "mode has no sub-modes");
    }
  }

  void parse_transitions(int mode, const YAML::Node& node, const std::string& field) {
    r_.expect_sequence(node, field);
    for (std::size_t i = 0; i < node.size(); ++i) {
      const YAML::Node item = node[i];
      const std::string f = field + "[" + std::to_string(i) + "]";
      r_.expect_map(item, f);
      r_.check_keys(item, f, {"priority", "to", "when"});
      for (const char* key : {"to", "when"}) {
        if (!item[key]) r_.fail(item, f, std::string("missing key '") + key + "'");
      }
      const YAML::Node when = item["when"];
      const std::string wf = f + ".when";
      if (!when.IsScalar()) r_.fail(when, wf, "expected an expression");
      if (when.Tag() != "?" && when.Tag() != "!" && when.Tag().rfind("!", 0) == 0 &&
          when.Tag().rfind("tag:", 0) != 0) {
        r_.fail(when, wf,
                "'" + when.Tag() + "' is read as a YAML tag; quote the expression, e.g. when: \"" +
                    when.Tag() + (when.Scalar().empty() ? "" : " " + when.Scalar()) + "\"");
      }
      SourceLocation when_location = r_.where(when);
      const bool quoted = when.Tag() == "!";
      std::optional<Predicate> predicate;
      try {
        predicate.emplace(when.Scalar());
      } catch (const PredicateError& e) {
        SourceLocation at = when_location;
        if (at.column > 0) {
          at.column +=
              std::min(e.error().column, static_cast<int>(when.Scalar().size())) + (quoted ? 1 : 0);
        }
        throw InputError(at, wf, "bad expression '" + when.Scalar() + "': " + e.error().message);
      }
      Transition t{.to = r_.identifier(item["to"], f + ".to", "mode name"),
                   .predicate = std::move(*predicate),
                   .location = r_.where(item["to"]),
                   .when_location = when_location,
                   .field = f};
      if (item["priority"]) t.priority = r_.integer(item["priority"], f + ".priority");
      d_.modes[static_cast<std::size_t>(mode)].transitions.push_back(std::move(t));
    }
  }

  int entry_leaf(int m) const {
    while (!d_.modes[static_cast<std::size_t>(m)].children.empty()) {
      const Mode& mode = d_.modes[static_cast<std::size_t>(m)];
      int next = mode.children.front();
      if (!mode.initial_child.empty()) next = d_.index.at(mode.initial_child);
      m = next;
    }
    return m;
  }

  void resolve_initial(const YAML::Node& root, const std::string& top) {
    for (Mode& mode : d_.modes) {
      if (mode.initial_child.empty()) continue;
      auto it = d_.index.find(mode.initial_child);
      if (it == d_.index.end() ||
          d_.modes[static_cast<std::size_t>(it->second)].parent != d_.index.at(mode.name)) {
        throw InputError(mode.initial_location, mode.field + ".initial",
                         "'" + mode.initial_child + "' is not a sub-mode of '" + mode.name + "'");
      }
    }
    if (root["initial"]) {
      d_.initial = r_.identifier(root["initial"], top + ".initial", "mode name");
      if (d_.index.count(d_.initial) == 0) {
        r_.fail(root["initial"], top + ".initial", "unknown mode '" + d_.initial + "'");
      }
    } else {
      d_.initial = d_.modes.front().name;
    }
    d_.initial_mode = d_.index.at(d_.initial);
    for (std::size_t m = 0; m < d_.modes.size(); ++m) {
      d_.modes[m].entry_leaf = entry_leaf(static_cast<int>(m));
    }
  }

  void derive_configurations() {
    for (std::size_t m = 0; m < d_.modes.size(); ++m) {  // pre-order: parents first
      Mode& mode = d_.modes[m];
      if (mode.parent >= 0) mode.config = d_.modes[static_cast<std::size_t>(mode.parent)].config;
      for (const ModeEntry& entry : mode.components) {
        ComponentDecl decl = *find_component(entry.component);
        auto inherited = mode.config.components.find(entry.component);
        if (!entry.algorithm.empty()) {
          decl.algorithm = entry.algorithm;
          decl.location = entry.location;
        } else if (inherited != mode.config.components.end()) {
          continue;  // listed again without a choice: keep the inherited algorithm
        }
        mode.config.components[entry.component] = registry_.resolve_algorithm(decl, entry.field);
      }
      // Variables: every output port of every active component.
      std::map<std::string, std::string> exposed_by;
      for (const char* builtin : kBuiltinVariables) exposed_by[builtin] = "built-in";
      for (const auto& [name, algorithm] : mode.config.components) {
        const ComponentInfo* info = registry_.find(find_component(name)->type);
        for (const PortSpec& port : info->ports.outputs) {
          for (const std::string& v : variable_names(port.name, port.type)) {
            auto [it, fresh] = exposed_by.emplace(v, name + "." + port.name);
            if (!fresh && mode.children.empty()) {
              throw InputError(mode.location, mode.field,
                               "variable '" + v + "' is exposed by both " + it->second + " and " +
                                   name + "." + port.name + " in mode '" + mode.name + "'");
            }
          }
        }
      }
      for (const auto& [v, by] : exposed_by) mode.variables.insert(v);
      if (mode.children.empty()) check_inputs_driven(mode);
    }
  }

  void check_inputs_driven(const Mode& mode) const {
    const auto& active = mode.config.components;
    for (const auto& [name, algorithm] : active) {
      const ComponentInfo* info = registry_.find(find_component(name)->type);
      for (const PortSpec& port : info->ports.inputs) {
        if (!port.required) continue;
        for (const ChannelSpec& ch : d_.spec.channels) {
          if (ch.to.component != name || ch.to.port != port.name) continue;
          if (active.count(ch.from.component) == 0) {
            throw InputError(mode.location, mode.field,
                             "input " + name + "." + port.name + " is driven by channel '" + ch.id +
                                 "' from '" + ch.from.component +
                                 "', which is not active in mode '" + mode.name + "'");
          }
        }
      }
    }
  }

  void compile_transitions() {
    for (std::size_t m = 0; m < d_.modes.size(); ++m) {
      Mode& mode = d_.modes[m];
      for (Transition& t : mode.transitions) {
        auto it = d_.index.find(t.to);
        if (it == d_.index.end()) {
          throw InputError(t.location, t.field + ".to", "unknown mode '" + t.to + "'");
        }
        if (it->second == static_cast<int>(m) && mode.children.empty()) {
          throw InputError(t.location, t.field + ".to",
                           "a leaf mode's transition to itself can never fire");
        }
        t.to_mode = it->second;
        t.to_leaf = d_.modes[static_cast<std::size_t>(t.to_mode)].entry_leaf;
        for (int leaf : d_.leaves_under(static_cast<int>(m))) {
          const Mode& l = d_.modes[static_cast<std::size_t>(leaf)];
          for (const std::string& v : t.predicate.variables()) {
            if (l.variables.count(v) > 0) continue;
            throw InputError(t.when_location, t.field + ".when",
                             "variable '" + v + "' is not provided in mode '" + d_.path(leaf) +
                                 "' (provided: " + join_set(l.variables) + ")");
          }
        }
      }
    }
    // Firing order per leaf: priority (high first), then outer modes first,
    // then declaration order.
    for (std::size_t leaf = 0; leaf < d_.modes.size(); ++leaf) {
      Mode& l = d_.modes[leaf];
      if (!l.children.empty()) continue;
      std::vector<int> chain;
      for (int m = static_cast<int>(leaf); m >= 0;
           m = d_.modes[static_cast<std::size_t>(m)].parent) {
        chain.insert(chain.begin(), m);
      }
      for (int m : chain) {
        for (std::size_t t = 0; t < d_.modes[static_cast<std::size_t>(m)].transitions.size(); ++t) {
          l.candidates.emplace_back(m, static_cast<int>(t));
        }
      }
      std::stable_sort(l.candidates.begin(), l.candidates.end(), [&](auto a, auto b) {
        return transition(a).priority > transition(b).priority;
      });
    }
  }

  const Transition& transition(std::pair<int, int> ref) const {
    return d_.modes[static_cast<std::size_t>(ref.first)]
        .transitions[static_cast<std::size_t>(ref.second)];
  }

  void check_reachable() const {
    std::vector<bool> reached(d_.modes.size(), false);
    std::deque<int> queue{d_.modes[static_cast<std::size_t>(d_.initial_mode)].entry_leaf};
    reached[static_cast<std::size_t>(queue.front())] = true;
    while (!queue.empty()) {
      const int leaf = queue.front();
      queue.pop_front();
      for (const auto& ref : d_.modes[static_cast<std::size_t>(leaf)].candidates) {
        const int next = transition(ref).to_leaf;
        if (!reached[static_cast<std::size_t>(next)]) {
          reached[static_cast<std::size_t>(next)] = true;
          queue.push_back(next);
        }
      }
    }
    // A composite mode is reached when one of its leaves is; report the
    // outermost unreachable mode (pre-order visits parents first).
    for (std::size_t m = 0; m < d_.modes.size(); ++m) {
      bool any = false;
      for (int leaf : d_.leaves_under(static_cast<int>(m))) {
        any = any || reached[static_cast<std::size_t>(leaf)];
      }
      if (!any) {
        const Mode& mode = d_.modes[m];
        throw InputError(
            mode.location, mode.field,
            "mode '" + mode.name + "' is unreachable from the initial mode '" + d_.initial + "'");
      }
    }
  }

  Reader r_;
  const ComponentRegistry& registry_;
  DiagramData& d_;
};

}  // namespace

struct ModeSwitchDiagram::Impl : DiagramData {};

ModeSwitchDiagram::ModeSwitchDiagram(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ModeSwitchDiagram::ModeSwitchDiagram(ModeSwitchDiagram&&) noexcept = default;
ModeSwitchDiagram& ModeSwitchDiagram::operator=(ModeSwitchDiagram&&) noexcept = default;
ModeSwitchDiagram::~ModeSwitchDiagram() = default;

ModeSwitchDiagram ModeSwitchDiagram::parse(const YAML::Node& node, const std::string& file,
                                           const ComponentRegistry& registry) {
  auto impl = std::make_unique<Impl>();
  Parser(file, registry, *impl).run(node);
  return ModeSwitchDiagram(std::move(impl));
}

const SystemSpec& ModeSwitchDiagram::system_spec() const {
  return impl_->spec;
}
const std::string& ModeSwitchDiagram::initial_mode() const {
  return impl_->initial;
}
const std::string& ModeSwitchDiagram::initial_leaf() const {
  const int leaf = impl_->modes[static_cast<std::size_t>(impl_->initial_mode)].entry_leaf;
  return impl_->modes[static_cast<std::size_t>(leaf)].name;
}

std::vector<std::string> ModeSwitchDiagram::modes() const {
  std::vector<std::string> out;
  for (const Mode& m : impl_->modes) out.push_back(m.name);
  return out;
}

std::vector<std::string> ModeSwitchDiagram::leaf_modes() const {
  std::vector<std::string> out;
  for (const Mode& m : impl_->modes) {
    if (m.children.empty()) out.push_back(m.name);
  }
  return out;
}

bool ModeSwitchDiagram::has_mode(std::string_view mode) const {
  return impl_->index.count(mode) > 0;
}

bool ModeSwitchDiagram::is_leaf(std::string_view mode) const {
  return impl_->mode(mode).children.empty();
}

std::string ModeSwitchDiagram::parent(std::string_view mode) const {
  const int p = impl_->mode(mode).parent;
  return p < 0 ? std::string() : impl_->modes[static_cast<std::size_t>(p)].name;
}

std::string ModeSwitchDiagram::path(std::string_view mode) const {
  impl_->mode(mode);
  return impl_->path(impl_->index.find(mode)->second);
}

const std::string& ModeSwitchDiagram::entry_leaf(std::string_view mode) const {
  return impl_->modes[static_cast<std::size_t>(impl_->mode(mode).entry_leaf)].name;
}

const Configuration& ModeSwitchDiagram::configuration(std::string_view mode) const {
  return impl_->mode(mode).config;
}

std::vector<std::string> ModeSwitchDiagram::channels(std::string_view mode) const {
  const auto& active = impl_->mode(mode).config.components;
  std::vector<std::string> out;
  for (const ChannelSpec& ch : impl_->spec.channels) {
    if (active.count(ch.from.component) > 0 && active.count(ch.to.component) > 0) {
      out.push_back(ch.id);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> ModeSwitchDiagram::variables(std::string_view mode) const {
  const auto& vars = impl_->mode(mode).variables;
  return {vars.begin(), vars.end()};
}

std::string ModeSwitchDiagram::describe() const {
  std::string out;
  const int first = impl_->modes[static_cast<std::size_t>(impl_->initial_mode)].entry_leaf;
  for (std::size_t m = 0; m < impl_->modes.size(); ++m) {
    const Mode& mode = impl_->modes[m];
    int depth = 0;
    for (int p = mode.parent; p >= 0; p = impl_->modes[static_cast<std::size_t>(p)].parent) {
      ++depth;
    }
    const std::string indent(static_cast<std::size_t>(2 * depth), ' ');
    std::vector<std::string> own;
    for (const ModeEntry& e : mode.components) {
      own.push_back(e.algorithm.empty() ? e.component : e.component + ": " + e.algorithm);
    }
    out += indent + mode.name + (static_cast<int>(m) == first ? " *" : "") + " [" +
           (own.empty() ? std::string() : join_names(own)) + "]\n";
    for (const Transition& t : mode.transitions) {
      out += indent + "  -> " + t.to + " when " + t.predicate.text();
      if (t.priority != 0) out += " (priority " + std::to_string(t.priority) + ")";
      out += '\n';
    }
  }
  return out;
}

std::optional<ModeSwitch> ModeSwitchDiagram::next_mode(std::string_view current,
                                                       const VariableMap& inputs) const {
  const Mode& leaf = impl_->mode(current);
  if (!leaf.children.empty()) {
    throw std::invalid_argument("next_mode: '" + std::string(current) + "' is not a leaf mode");
  }
  const int leaf_id = impl_->index.find(current)->second;
  for (const auto& [m, t] : leaf.candidates) {
    const Mode& owner = impl_->modes[static_cast<std::size_t>(m)];
    const Transition& tr = owner.transitions[static_cast<std::size_t>(t)];
    if (tr.to_leaf == leaf_id) continue;
    if (tr.predicate.evaluate(inputs) != true) continue;
    ModeSwitch out{.from = leaf.name,
                   .to = impl_->modes[static_cast<std::size_t>(tr.to_leaf)].name,
                   .target = tr.to,
                   .declared_in = owner.name,
                   .predicate = tr.predicate.text(),
                   .priority = tr.priority};
    for (const std::string& v : tr.predicate.variables()) out.values[v] = inputs.find(v)->second;
    return out;
  }
  return std::nullopt;
}

// ------------------------------------------------------------ loading

namespace {

ModeSwitchDiagram parse_document(const YAML::Node& doc, const std::string& source,
                                 const ComponentRegistry& registry) {
  if (doc.IsMap() && doc["adaptation"]) {
    return ModeSwitchDiagram::parse(doc["adaptation"], source, registry);
  }
  return ModeSwitchDiagram::parse(doc, source, registry);
}

}  // namespace

ModeSwitchDiagram parse_mode_switch_diagram_text(const std::string& yaml,
                                                 const std::string& source_name,
                                                 const ComponentRegistry& registry) {
  check_yaml_characters(yaml, source_name);
  YAML::Node doc;
  try {
    doc = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError({source_name, e.mark.line + 1, e.mark.column + 1}, "", e.msg);
  }
  return parse_document(doc, source_name, registry);
}

ModeSwitchDiagram load_mode_switch_diagram(const std::string& path,
                                           const ComponentRegistry& registry) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "", "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_mode_switch_diagram_text(text.str(), path, registry);
}

}  // namespace strata
