#include "strata/scenario/yaml_field.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

namespace strata {
namespace {

SourceLocation location_of(const std::string& file, const YAML::Mark& mark) {
  if (mark.is_null() || mark.line < 0) return {file, 1, 1};
  return {file, mark.line + 1, mark.column + 1};
}

std::string child_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

bool quoted(const YAML::Node& n) {
  return n.Tag() == "!";
}

// YAML 1.1/1.2 spellings of infinity and NaN, and what strtod also accepts.
bool is_non_finite_literal(std::string_view s) {
  std::string lower;
  for (char c : s) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!lower.empty() && (lower[0] == '+' || lower[0] == '-')) lower.erase(0, 1);
  if (!lower.empty() && lower[0] == '.') lower.erase(0, 1);
  return lower == "nan" || lower == "inf" || lower == "infinity";
}

bool parse_plain_double(const std::string& s, double* out) {
  if (s.empty()) return false;
  const char* begin = s.data();
  const char* end = begin + s.size();
  if (*begin == '+') ++begin;  // from_chars rejects a leading '+'
  const auto [ptr, ec] = std::from_chars(begin, end, *out);
  return ec == std::errc() && ptr == end;
}

std::string range_text(ParamRange range) {
  const double lo = range.min, hi = range.max;
  const bool has_lo = lo > -std::numeric_limits<double>::max();
  const bool has_hi = hi < std::numeric_limits<double>::max();
  if (has_lo && has_hi) return "in [" + format_number(lo) + ", " + format_number(hi) + "]";
  if (has_lo) return ">= " + format_number(lo);
  if (has_hi) return "<= " + format_number(hi);
  return "finite";
}

}  // namespace

std::string format_number(double v) {
  return fmt::format("{}", v);
}

std::string one_line(std::string_view text, std::size_t max_chars) {
  std::string out;
  for (char c : text) {
    if (out.size() >= max_chars) {
      out += "...";
      break;
    }
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      out += fmt::format("\\x{:02x}", u);
    } else {
      out += c;
    }
  }
  return out;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string closest_match(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  return best_d <= limit && best_d < word.size() ? best : std::string();
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string m = closest_match(word, candidates);
  return m.empty() ? std::string() : " (did you mean '" + m + "'?)";
}

YAML::Node parse_yaml_document(const std::string& text, const std::string& file) {
  check_yaml_characters(text, file);
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(location_of(file, e.mark), "", "invalid YAML: " + e.msg);
  }
}

YamlField::YamlField(YAML::Node node, std::string file)
    : node_(std::move(node)), file_(std::move(file)), fallback_(YAML::Mark::null_mark()) {}

YamlField::YamlField(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)),
      file_(std::move(file)),
      path_(std::move(path)),
      fallback_(YAML::Mark::null_mark()) {}

YamlField::YamlField(YAML::Node node, std::string file, std::string path, YAML::Mark fallback)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)), fallback_(fallback) {}

SourceLocation YamlField::location() const {
  return location_of(file_, mark());
}

void YamlField::fail(const std::string& message) const {
  throw InputError(location(), one_line(path_.empty() ? "scenario" : path_, 200),
                   one_line(message, 300));
}

void YamlField::fail_at_key(std::string_view key, const std::string& message) const {
  YAML::Mark key_mark = mark();
  if (is_map()) {
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == key) {
        key_mark = it->first.Mark();
        break;
      }
    }
  }
  throw InputError(location_of(file_, key_mark), one_line(child_path(path_, key), 200),
                   one_line(message, 300));
}

YAML::Mark YamlField::mark() const {
  return node_.IsDefined() ? node_.Mark() : fallback_;
}

YamlField YamlField::operator[](std::string_view key) const {
  if (!is_map()) {
    return YamlField(YAML::Node(YAML::NodeType::Undefined), file_, child_path(path_, key), mark());
  }
  const YAML::Node& n = node_;  // const lookup: never inserts
  return YamlField(n[std::string(key)], file_, child_path(path_, key), mark());
}

YamlField YamlField::required(std::string_view key) const {
  YamlField f = (*this)[key];
  if (!f.node_.IsDefined()) f.fail("required key is missing");
  return f;
}

YamlField YamlField::at(std::size_t i) const {
  const YAML::Node& n = node_;
  return YamlField(n[i], file_, path_ + "[" + std::to_string(i) + "]", mark());
}

std::string YamlField::describe() const {
  if (!node_.IsDefined() || node_.IsNull()) return "nothing";
  if (is_map()) return "a map";
  if (is_sequence()) return "a list";
  return "'" + one_line(node_.Scalar(), 40) + "'";
}

void YamlField::require_map() const {
  if (!is_map()) fail("expected a map, got " + describe());
}

void YamlField::require_sequence(std::size_t max_size) const {
  if (!is_sequence()) fail("expected a list, got " + describe());
  if (node_.size() > max_size) {
    fail("too many entries (" + std::to_string(node_.size()) + ", at most " +
         std::to_string(max_size) + ")");
  }
}

std::vector<std::string> YamlField::keys() const {
  std::vector<std::string> out;
  for (auto it = node_.begin(); it != node_.end(); ++it) out.push_back(it->first.Scalar());
  return out;
}

void YamlField::check_keys(const std::vector<std::string>& allowed) const {
  require_map();
  std::vector<std::string> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const YAML::Node key = it->first;
    if (!key.IsScalar()) {
      throw InputError(location_of(file_, key.Mark()), path_.empty() ? "scenario" : path_,
                       "keys must be plain names");
    }
    const std::string& k = key.Scalar();
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      throw InputError(location_of(file_, key.Mark()),
                       one_line(child_path(path_, one_line(k, 40)), 200),
                       "unknown key" + did_you_mean(k, allowed));
    }
    if (std::find(seen.begin(), seen.end(), k) != seen.end()) {
      throw InputError(location_of(file_, key.Mark()), one_line(child_path(path_, k), 200),
                       "duplicate key");
    }
    seen.push_back(k);
  }
}

double YamlField::as_double(ParamRange range) const {
  if (!is_scalar()) fail("expected a number, got " + describe());
  const std::string& s = node_.Scalar();
  if (quoted(node_)) fail("expected a number, got the string \"" + s + "\"");
  if (is_non_finite_literal(s)) fail("must be a finite number, got '" + s + "'");
  double v = 0.0;
  if (!parse_plain_double(s, &v)) fail("expected a number, got " + describe());
  if (!std::isfinite(v)) fail("must be a finite number, got '" + s + "'");
  if (v < range.min || v > range.max) {
    fail("must be " + range_text(range) + ", got " + format_number(v));
  }
  return v;
}

int YamlField::as_int(ParamRange range) const {
  if (!is_scalar() || quoted(node_)) fail("expected an integer, got " + describe());
  const std::string& s = node_.Scalar();
  long long v = 0;
  const char* begin = s.data();
  const char* end = begin + s.size();
  if (begin != end && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec == std::errc::result_out_of_range) fail("integer out of range, got " + describe());
  if (ec != std::errc() || ptr != end) fail("expected an integer, got " + describe());
  const double d = static_cast<double>(v);
  const double lo = std::max(range.min, static_cast<double>(std::numeric_limits<int>::min()));
  const double hi = std::min(range.max, static_cast<double>(std::numeric_limits<int>::max()));
  if (d < lo || d > hi) fail("must be " + range_text({lo, hi}) + ", got " + s);
  return static_cast<int>(v);
}

std::uint64_t YamlField::as_uint64() const {
  if (!is_scalar() || quoted(node_)) fail("expected a non-negative integer, got " + describe());
  const std::string& s = node_.Scalar();
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range) fail("integer out of range, got " + describe());
  if (ec != std::errc() || ptr != s.data() + s.size()) {
    fail("expected a non-negative integer, got " + describe());
  }
  return v;
}

bool YamlField::as_bool() const {
  if (is_scalar() && !quoted(node_)) {
    const std::string& s = node_.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  fail("expected true or false, got " + describe());
}

std::string YamlField::as_string(bool allow_empty) const {
  if (!is_scalar()) fail("expected a string, got " + describe());
  const std::string& s = node_.Scalar();
  if (!allow_empty && s.empty()) fail("must not be empty");
  return s;
}

Vec2 YamlField::as_vec2() const {
  if (!is_sequence() || node_.size() != 2) fail("expected [x, y], got " + describe());
  return {at(0).as_double(), at(1).as_double()};
}

std::pair<double, double> YamlField::as_interval(ParamRange range) const {
  if (!is_sequence() || node_.size() != 2) fail("expected [min, max], got " + describe());
  const double lo = at(0).as_double(range);
  const double hi = at(1).as_double(range);
  if (lo > hi) {
    fail("min must not exceed max, got [" + format_number(lo) + ", " + format_number(hi) + "]");
  }
  return {lo, hi};
}

YamlParamReader::YamlParamReader(const YamlField& block) {
  stack_.push_back({block, {}});
}

YamlField YamlParamReader::child(const char* name) {
  Level& top = stack_.back();
  top.known.emplace_back(name);
  return top.field[name];
}

void YamlParamReader::field(const char* name, double& value, const char*, ParamRange range) {
  const YamlField f = child(name);
  if (f.present()) value = f.as_double(range);
}

void YamlParamReader::field(const char* name, int& value, const char*, ParamRange range) {
  const YamlField f = child(name);
  if (f.present()) value = f.as_int(range);
}

void YamlParamReader::field(const char* name, bool& value, const char*) {
  const YamlField f = child(name);
  if (f.present()) value = f.as_bool();
}

void YamlParamReader::field(const char* name, std::string& value, const char*) {
  const YamlField f = child(name);
  if (f.present()) value = f.as_string();
}

void YamlParamReader::choice(const char* name, std::string& value, const char*,
                             const std::vector<std::string>& options) {
  const YamlField f = child(name);
  if (!f.present()) return;
  const std::string s = f.as_string();
  if (std::find(options.begin(), options.end(), s) == options.end()) {
    std::string list;
    for (const std::string& o : options) list += (list.empty() ? "" : ", ") + o;
    const std::string hint = closest_match(s, options);
    f.fail("unknown choice '" + s + "'" +
           (hint.empty() ? " (one of: " + list + ")" : " (did you mean '" + hint + "'?)"));
  }
  value = s;
}

void YamlParamReader::enter_block(const char* name, const char*) {
  YamlField f = child(name);
  // An absent nested block reads as an empty one, so its defaults stay.
  if (f.present()) f.require_map();
  stack_.push_back({f, {}});
}

void YamlParamReader::leave_block() {
  finish();
  stack_.pop_back();
}

void YamlParamReader::finish() {
  const Level& top = stack_.back();
  if (top.field.present()) top.field.check_keys(top.known);
}

}  // namespace strata
