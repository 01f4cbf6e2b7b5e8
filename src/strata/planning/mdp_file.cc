#include "strata/planning/mdp_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "strata/core/error.h"

namespace strata {
namespace {

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field,
                         const std::string& message) const {
    fail(node.IsDefined() ? node.Mark() : YAML::Mark::null_mark(), field, message);
  }
  [[noreturn]] void fail(const YAML::Mark& m, const std::string& field,
                         const std::string& message) const {
    SourceLocation loc{source_, 0, 0};
    if (m.line >= 0) {
      loc.line = m.line + 1;
      loc.column = m.column + 1;
    }
    throw InputError(loc, field, message);
  }

  std::string scalar(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "expected a name");
    std::string v = node.Scalar();
    if (v.empty()) fail(node, field, "a name must not be empty");
    return v;
  }

  double number(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "expected a number");
    double v;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node, field, "expected a number, got '" + node.Scalar() + "'");
    }
    if (node.Tag() == "!")
      fail(node, field, "expected a number, got the string \"" + node.Scalar() + "\"");
    if (!std::isfinite(v)) fail(node, field, "must be finite");
    return v;
  }

  std::vector<std::string> names(const YAML::Node& node, const std::string& field,
                                 bool allow_empty) const {
    if (!node.IsSequence()) fail(node, field, "expected a list of names");
    if (!allow_empty && node.size() == 0) fail(node, field, "must not be empty");
    std::vector<std::string> out;
    std::set<std::string> seen;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string f = field + "[" + std::to_string(i) + "]";
      std::string name = scalar(node[i], f);
      if (!seen.insert(name).second) fail(node[i], f, "duplicate name '" + name + "'");
      out.push_back(std::move(name));
    }
    return out;
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

YAML::Node require(const Reader& rd, const YAML::Node& map, const char* key,
                   const std::string& where) {
  YAML::Node v = map[key];
  if (!v.IsDefined() || v.IsNull()) {
    rd.fail(map, where.empty() ? std::string(key) : where + "." + key, "missing key");
  }
  return v;
}

void reject_unknown_keys(const Reader& rd, const YAML::Node& map,
                         std::initializer_list<const char*> known, const std::string& where) {
  // yaml-cpp keeps every entry of a repeated key and lookups see the first:
  // a second `reward:` would be ignored without a word.
  std::set<std::string> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
    if (!seen.insert(key).second) {
      rd.fail(it->first, where.empty() ? key : where + "." + key, "duplicate key");
    }
    bool ok = false;
    for (const char* k : known) ok = ok || key == k;
    if (!ok) {
      std::string list;
      for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      rd.fail(it->first, where.empty() ? key : where + "." + key,
              "unknown key (expected one of: " + list + ")");
    }
  }
}

TransitionSystem parse(const YAML::Node& root, const Reader& rd) {
  if (!root.IsMap()) {
    // An empty document has no mark: its problem is at the file's start.
    YAML::Mark start;
    start.line = 0;
    start.column = 0;
    rd.fail(root.IsDefined() && !root.IsNull() ? root.Mark() : start, "",
            "an MDP file is a map with states, actions, start, goals, transitions");
  }
  reject_unknown_keys(rd, root, {"states", "actions", "start", "goals", "forbidden", "transitions"},
                      "");
  const std::vector<std::string> states =
      rd.names(require(rd, root, "states", ""), "states", false);
  const std::vector<std::string> actions =
      rd.names(require(rd, root, "actions", ""), "actions", false);
  std::unordered_map<std::string, StateId> state_id;
  for (std::size_t i = 0; i < states.size(); ++i) state_id[states[i]] = static_cast<StateId>(i);
  std::unordered_map<std::string, ActionId> action_id;
  for (std::size_t i = 0; i < actions.size(); ++i) action_id[actions[i]] = static_cast<ActionId>(i);
  auto lookup_state = [&](const YAML::Node& n, const std::string& field) {
    const std::string name = rd.scalar(n, field);
    auto it = state_id.find(name);
    if (it == state_id.end()) rd.fail(n, field, "unknown state '" + name + "'");
    return it->second;
  };

  TransitionSystemBuilder b(static_cast<int>(states.size()), static_cast<int>(actions.size()));
  for (std::size_t i = 0; i < states.size(); ++i)
    b.set_state_name(static_cast<StateId>(i), states[i]);
  for (std::size_t i = 0; i < actions.size(); ++i)
    b.set_action_name(static_cast<ActionId>(i), actions[i]);
  const StateId start = lookup_state(require(rd, root, "start", ""), "start");
  b.set_start(start);
  const YAML::Node goals = require(rd, root, "goals", "");
  rd.names(goals, "goals", true);
  std::set<StateId> goal_ids;
  for (std::size_t i = 0; i < goals.size(); ++i) {
    const StateId g = lookup_state(goals[i], "goals[" + std::to_string(i) + "]");
    goal_ids.insert(g);
    b.add_goal(g);
  }
  if (const YAML::Node forbidden = root["forbidden"];
      forbidden.IsDefined() && !forbidden.IsNull()) {
    rd.names(forbidden, "forbidden", true);
    for (std::size_t i = 0; i < forbidden.size(); ++i) {
      const std::string f = "forbidden[" + std::to_string(i) + "]";
      const StateId s = lookup_state(forbidden[i], f);
      // Entering a forbidden state is refused, so a forbidden goal could
      // never be reached and a forbidden start contradicts the episode.
      if (goal_ids.count(s) != 0) rd.fail(forbidden[i], f, "'" + states[s] + "' is also a goal");
      if (s == start) rd.fail(forbidden[i], f, "'" + states[s] + "' is the start state");
      b.add_forbidden(s);
    }
  }

  const YAML::Node tr = require(rd, root, "transitions", "");
  if (!tr.IsSequence()) rd.fail(tr, "transitions", "expected a list of transitions");
  struct PairSum {
    double sum = 0.0;
    YAML::Mark first = YAML::Mark::null_mark();
    std::string field;
  };
  std::map<std::pair<StateId, ActionId>, PairSum> sums;
  std::set<std::tuple<StateId, ActionId, StateId>> seen;
  b.reserve(tr.size());
  for (std::size_t i = 0; i < tr.size(); ++i) {
    const YAML::Node e = tr[i];
    const std::string f = "transitions[" + std::to_string(i) + "]";
    if (!e.IsMap()) rd.fail(e, f, "expected a map {from, action, to, p, reward}");
    reject_unknown_keys(rd, e, {"from", "action", "to", "p", "reward"}, f);
    const StateId from = lookup_state(require(rd, e, "from", f), f + ".from");
    const YAML::Node an = require(rd, e, "action", f);
    const std::string aname = rd.scalar(an, f + ".action");
    auto ait = action_id.find(aname);
    if (ait == action_id.end()) rd.fail(an, f + ".action", "unknown action '" + aname + "'");
    const StateId to = lookup_state(require(rd, e, "to", f), f + ".to");
    const YAML::Node pn = require(rd, e, "p", f);
    const double p = rd.number(pn, f + ".p");
    if (!(p > 0.0 && p <= 1.0)) rd.fail(pn, f + ".p", "probability must lie in (0, 1]");
    const YAML::Node rn = require(rd, e, "reward", f);
    const double reward = rd.number(rn, f + ".reward");
    if (std::abs(reward) > kMdpMaxRewardMagnitude) {
      rd.fail(rn, f + ".reward", "must lie in [-1e9, 1e9] so that returns stay finite");
    }
    if (!seen.insert({from, ait->second, to}).second) {
      rd.fail(e, f,
              "duplicate entry for (" + states[from] + ", " + aname + ", " + states[to] + ")");
    }
    PairSum& ps = sums[{from, ait->second}];
    if (ps.field.empty()) {
      ps.first = e.Mark();
      ps.field = f;
    }
    ps.sum += p;
    b.add(from, ait->second, to, p, reward);
  }
  for (const auto& [key, ps] : sums) {
    if (std::abs(ps.sum - 1.0) > kMdpProbabilityTolerance) {
      std::ostringstream msg;
      msg.precision(12);
      msg << "probabilities of (" << states[key.first] << ", " << actions[key.second] << ") sum to "
          << ps.sum << ", not 1";
      rd.fail(ps.first, ps.field + ".p", msg.str());
    }
  }
  // Checked above with locations; the builder's own check cannot fail now.
  return std::move(b).build(kMdpProbabilityTolerance);
}

// JSON is read by the YAML parser (it is YAML's flow style, and the marks
// give lines), but that parser also takes what JSON forbids: trailing
// commas, unquoted words, text after the document. A `.json` file must be
// strict JSON first.
void check_strict_json(const std::string& text, const std::string& source_name) {
  try {
    const nlohmann::json parsed = nlohmann::json::parse(text);
    (void)parsed;
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based, at or just past the offending character.
    const std::size_t at = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    int line = 1, column = 1;
    for (std::size_t i = 0; i < at; ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string what = e.what();
    // "[json.exception.parse_error.101] parse error at line L, column C: <what>"
    if (const auto at_column = what.find("column "); at_column != std::string::npos) {
      if (const auto colon = what.find(": ", at_column); colon != std::string::npos) {
        what = what.substr(colon + 2);
      }
    }
    throw InputError({source_name, line, column}, "", "invalid JSON: " + what);
  } catch (const nlohmann::json::exception&) {
    // Not a syntax error but a value JSON cannot hold here (a number like
    // 1e999 overflows a double): the YAML reading below reports it at its
    // field, as in a .yaml file.
  }
}

// The line (1-based) where a second YAML document starts, 0 if there is none:
// a `---` marker after the first document's content, or content after a
// `...` end marker. Markers stand at the start of a line, followed by white
// space or the line's end (YAML 1.2, 9.1).
int second_document_line(const std::string& text) {
  bool content = false;
  bool ended = false;
  int line = 0;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string_view l(text.data() + begin, end - begin);
    ++line;
    const auto marker = [&](std::string_view m) {
      return l.substr(0, 3) == m && (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
    };
    const std::size_t first = l.find_first_not_of(" \t\r");
    const bool blank = first == std::string_view::npos || l[first] == '#';
    if (marker("---")) {
      if (content || ended) return line;
      content = l.find_first_not_of(" \t\r", 3) != std::string_view::npos &&
                l[l.find_first_not_of(" \t\r", 3)] != '#';
    } else if (marker("...")) {
      ended = true;
    } else if (!blank && !(l[0] == '%' && !content)) {
      if (ended) return line;
      content = true;
    }
    begin = end + 1;
  }
  return 0;
}

}  // namespace

TransitionSystem load_mdp_text(const std::string& text, const std::string& source_name) {
  Reader rd(source_name);
  std::string extension = std::filesystem::path(source_name).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".json") {
    check_strict_json(text, source_name);
  }
  check_yaml_characters(text, source_name);
  if (const int line = second_document_line(text); line > 0) {
    throw InputError({source_name, line, 1}, "",
                     "an MDP file holds one document, this is a second");
  }
  // One document: YAML::Load, not LoadAll, which (yaml-cpp 0.7) can run
  // without end on some malformed streams that Load rejects at once.
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError({source_name, e.mark.line + 1, e.mark.column + 1}, "",
                     "syntax error: " + e.msg);
  }
  try {
    return parse(root, rd);
  } catch (const YAML::Exception& e) {
    throw InputError({source_name, e.mark.line + 1, e.mark.column + 1}, "", e.msg);
  }
}

TransitionSystem load_mdp_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "", "cannot open the MDP file");
  // A device or a pipe may never end (/dev/zero); a regular file is read
  // whole only below the cap.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError({path, 0, 0}, "", "cannot open the MDP file: not a regular file");
  }
  if (const auto bytes = std::filesystem::file_size(path, ec); !ec && bytes > kMdpMaxFileBytes) {
    throw InputError({path, 0, 0}, "",
                     "file too large (" + std::to_string(bytes) + " bytes, at most " +
                         std::to_string(kMdpMaxFileBytes) + ")");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return load_mdp_text(ss.str(), path);
}

}  // namespace strata
