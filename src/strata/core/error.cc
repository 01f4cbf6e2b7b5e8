#include "strata/core/error.h"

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

}  // namespace strata
