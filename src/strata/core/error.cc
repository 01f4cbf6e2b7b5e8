#include "strata/core/error.h"

#include <cstdio>
#include <utility>

namespace strata {

std::string format_input_error(const SourceLocation& location, const std::string& field,
                               const std::string& message) {
  std::string out;
  if (!location.file.empty()) {
    out += location.file;
    if (location.line > 0) {
      out += ':';
      out += std::to_string(location.line);
      if (location.column > 0) {
        out += ':';
        out += std::to_string(location.column);
      }
    }
    out += ": ";
  }
  if (!field.empty()) out += field + ": ";
  out += message;
  return out;
}

InputError::InputError(SourceLocation location, std::string field, std::string message)
    : std::runtime_error(format_input_error(location, field, message)),
      location_(std::move(location)),
      field_(std::move(field)),
      message_(std::move(message)) {}

void check_yaml_characters(std::string_view text, const std::string& file) {
  int line = 1;
  int column = 1;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "0x%02X", c);
      throw InputError({file, line, column}, "",
                       std::string("control character ") + code +
                           " is not allowed in YAML (only tab, line feed and carriage return are)");
    }
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
}

}  // namespace strata
