#pragma once
/// @file
/// The HTML, script and style of the replay page and the campaign report
/// (files in report/replay/, embedded at build time by embed_text.cmake),
/// and the two steps both pages are assembled by.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace strata {

namespace detail {
std::string_view replay_html_text();
std::string_view replay_css_text();
std::string_view replay_js_text();
std::string_view report_html_text();
std::string_view report_css_text();
std::string_view report_js_text();
}  // namespace detail

/// `json` made safe inside <script type="application/json">: every '<' (it
/// can only stand inside a JSON string) becomes \u003c, so no "</script>" or
/// "<!--" in a name or message can end the element early.
std::string script_safe_json(std::string_view json);

/// Text for HTML element content and attribute values (& < > " ' escaped).
std::string escape_html(std::string_view text);

/// `page` with each marker (e.g. "/*STRATA_JS*/") replaced by its text; each
/// marker must occur exactly once (std::logic_error otherwise: the embedded
/// template is broken).
std::string fill_page(std::string_view page,
                      const std::vector<std::pair<std::string_view, std::string_view>>& parts);

}  // namespace strata
