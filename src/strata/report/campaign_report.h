#pragma once
/// @file
/// The report of a campaign (`strata campaign --out DIR` writes
/// DIR/report.html): the metrics table per scenario, a histogram of the
/// missions' smallest clearances, and success per seed as a strip of cells
/// that link to each mission's replay.html. One self-contained page like the
/// replay page (report/replay/report.*, embedded at build time).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace strata {

/// The page for the campaign JSON `campaign`, whose run folders are in
/// `dir`. Accepts both forms of that JSON: one scenario with `per_seed` at
/// the top level and run folders DIR/seed-N, and `scenarios: [{name, file,
/// person_model, success_rate, ..., per_seed: [...]}]` (with `totals`) and
/// run folders DIR/<scenario>/seed-N. A seed's cell links to the first of
/// <name>/seed-N, <file's stem>/seed-N and seed-N under `dir` that holds a
/// replay.html. Throws InputError (field `campaign`) when `campaign` has
/// neither `per_seed` nor `scenarios`.
std::string campaign_report_html(const std::filesystem::path& dir, const nlohmann::json& campaign);

/// Writes campaign_report_html() to DIR/report.html. Throws InputError
/// (field `--out`) when the file cannot be written.
void write_campaign_report(const std::filesystem::path& dir, const nlohmann::json& campaign);

}  // namespace strata
