#include "strata/report/replay_assets.h"

#include <algorithm>
#include <stdexcept>

namespace strata {

std::string script_safe_json(std::string_view json) {
  std::string out;
  out.reserve(json.size() + json.size() / 64);
  for (const char c : json) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

std::string escape_html(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string fill_page(std::string_view page,
                      const std::vector<std::pair<std::string_view, std::string_view>>& parts) {
  std::size_t total = page.size();
  for (const auto& [marker, text] : parts) total += text.size();
  // Markers in order of appearance, each once.
  std::vector<std::pair<std::size_t, std::size_t>> at;  // position, part index
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string_view marker = parts[i].first;
    const std::size_t p = page.find(marker);
    if (p == std::string_view::npos || page.find(marker, p + 1) != std::string_view::npos) {
      throw std::logic_error("page template: marker " + std::string(marker) +
                             " must occur exactly once");
    }
    at.emplace_back(p, i);
  }
  std::sort(at.begin(), at.end());
  std::string out;
  out.reserve(total);
  std::size_t from = 0;
  for (const auto& [p, i] : at) {
    out.append(page.substr(from, p - from));
    out.append(parts[i].second);
    from = p + parts[i].first.size();
  }
  out.append(page.substr(from));
  return out;
}

}  // namespace strata
