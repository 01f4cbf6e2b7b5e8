#pragma once
/// @file
/// Strict reading of YAML input files with one-line errors
/// `file:line:column: field: what is wrong` (InputError), the field written as
/// a dotted path like `robot.radius` or `persons[1].route[0]`.
///
/// A YamlField is a node plus where it is. Readers are strict: numbers must be
/// plain (unquoted) and finite, integers integral, booleans `true`/`false`,
/// maps may hold only the keys the reader knows (an unknown key gets a
/// "did you mean" suggestion by edit distance), and a key may not repeat.
/// The layers that own a scenario block (adaptation, ...) use it too, so
/// every error reads the same.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "strata/core/error.h"
#include "strata/core/geometry.h"
#include "strata/core/params.h"

namespace strata {

/// Levenshtein distance (insertions, deletions, substitutions of bytes).
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate closest to `word` by edit distance, if it is close enough to
/// be a plausible typo (distance ≤ max(2, |word|/3) and < |word|); else "".
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

/// " (did you mean 'x'?)" for the closest candidate, or "".
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

/// Parses a whole YAML document; syntax errors become InputError with the
/// parser's position. `file` names the source in messages.
YAML::Node parse_yaml_document(const std::string& text, const std::string& file);

class YamlField {
 public:
  /// The document root (path "").
  YamlField(YAML::Node node, std::string file);
  /// A node read on its own, named `path` in messages (e.g. a raw block kept
  /// by the scenario: YamlField(scenario.adaptation, scenario.source, "adaptation")).
  YamlField(YAML::Node node, std::string file, std::string path);

  /// Present: defined and not null (`key:` with no value counts as absent).
  bool present() const { return node_.IsDefined() && !node_.IsNull(); }
  bool is_map() const { return node_.IsDefined() && node_.IsMap(); }
  bool is_sequence() const { return node_.IsDefined() && node_.IsSequence(); }
  bool is_scalar() const { return node_.IsDefined() && node_.IsScalar(); }
  const YAML::Node& node() const { return node_; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  /// The node's position, or its parent's when the node is absent.
  SourceLocation location() const;

  /// Throws InputError at this field.
  [[noreturn]] void fail(const std::string& message) const;
  /// Throws InputError at the position of `key` inside this map (the key
  /// itself, not its value), field path `this.key`.
  [[noreturn]] void fail_at_key(std::string_view key, const std::string& message) const;

  /// Child of a map (absent children are allowed; check present()).
  /// Precondition: is_map() (call require_map first).
  YamlField operator[](std::string_view key) const;
  /// Like operator[] but an absent child is an error "required key is missing".
  YamlField required(std::string_view key) const;
  /// Element i of a sequence. Precondition: is_sequence().
  YamlField at(std::size_t i) const;
  std::size_t size() const { return node_.IsDefined() ? node_.size() : 0; }

  /// Fails unless the node is a map / a sequence (with at most max_size entries).
  void require_map() const;
  void require_sequence(std::size_t max_size) const;
  /// Requires a map whose keys are all plain scalars from `allowed`, without
  /// repeats; an unknown key fails with a "did you mean".
  void check_keys(const std::vector<std::string>& allowed) const;
  /// The keys of a map in document order (require_map first).
  std::vector<std::string> keys() const;

  /// A finite number within [range.min, range.max].
  double as_double(ParamRange range = {}) const;
  /// An integer within [range.min, range.max].
  int as_int(ParamRange range = {}) const;
  std::uint64_t as_uint64() const;
  bool as_bool() const;
  /// A scalar; `allow_empty` false rejects "".
  std::string as_string(bool allow_empty = false) const;
  /// `[x, y]`, both finite.
  Vec2 as_vec2() const;
  /// `[lo, hi]` with range.min ≤ lo ≤ hi ≤ range.max.
  std::pair<double, double> as_interval(ParamRange range = {}) const;

 private:
  YamlField(YAML::Node node, std::string file, std::string path, YAML::Mark fallback);
  std::string describe() const;
  YAML::Mark mark() const;  // the node's, or the fallback when absent  // what the node is, for
                            // "expected X, got Y"

  YAML::Node node_;
  std::string file_;
  std::string path_;
  YAML::Mark fallback_;
};

/// Text from the input made safe for a one-line message: control characters
/// are escaped (\n, \t, \xNN) and text beyond max_chars is cut with "...".
std::string one_line(std::string_view text, std::size_t max_chars = 60);

/// Formats a number for messages: shortest round-trip form.
std::string format_number(double v);

/// Reads a config struct's fields (its visit_params) from a YAML map: types,
/// ranges, finiteness and choices are checked, unknown keys rejected with a
/// "did you mean", absent keys keep their defaults.
template <class Config>
void read_params(const YamlField& block, Config& config);

/// The ParamVisitor behind read_params.
class YamlParamReader : public ParamVisitor {
 public:
  /// Precondition: block.is_map().
  explicit YamlParamReader(const YamlField& block);
  void field(const char* name, double& value, const char* help, ParamRange range = {}) override;
  void field(const char* name, int& value, const char* help, ParamRange range = {}) override;
  void field(const char* name, bool& value, const char* help) override;
  void field(const char* name, std::string& value, const char* help) override;
  void choice(const char* name, std::string& value, const char* help,
              const std::vector<std::string>& options) override;
  /// Fails on keys of the block that no field claimed.
  void finish();

 protected:
  void enter_block(const char* name, const char* help) override;
  void leave_block() override;

 private:
  struct Level {
    YamlField field;
    std::vector<std::string> known;
  };
  YamlField child(const char* name);
  std::vector<Level> stack_;
};

template <class Config>
void read_params(const YamlField& block, Config& config) {
  if (!block.present()) return;
  block.require_map();
  YamlParamReader reader(block);
  config.visit_params(reader);
  reader.finish();
}

}  // namespace strata
