#pragma once
/// @file
/// The exception family for bad input at Strata's boundary (files, command
/// line, registries). Inside the layers, outcomes are plain return values.

#include <stdexcept>
#include <string>
#include <string_view>

namespace strata {

/// Where in an input file a problem is: 1-based line and column; 0 = unknown.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

/// Bad user input. `what()` is the one-line message
/// `file:line:column: field: message` (parts that are unknown are left out).
class InputError : public std::runtime_error {
 public:
  InputError(SourceLocation location, std::string field, std::string message);

  const SourceLocation& location() const { return location_; }
  const std::string& field() const { return field_; }
  /// The message without location and field.
  const std::string& message() const { return message_; }

 private:
  SourceLocation location_;
  std::string field_;
  std::string message_;
};

/// Formats `file:line:column: field: message` the way InputError::what() does.
std::string format_input_error(const SourceLocation& location, const std::string& field,
                               const std::string& message);

/// Throws InputError at the first character that YAML 1.2 does not allow in a
/// stream: the C0 controls other than tab, line feed and carriage return, and
/// DEL. Every YAML loader calls it before yaml-cpp, which (0.7) can loop
/// without end on a NUL inside a flow collection of a multi-document stream.
void check_yaml_characters(std::string_view text, const std::string& file);

}  // namespace strata
