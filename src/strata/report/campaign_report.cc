#include "strata/report/campaign_report.h"

#include <fmt/format.h>

#include <fstream>
#include <set>
#include <vector>

#include "strata/core/error.h"
#include "strata/report/replay_assets.h"

namespace strata {
namespace {

// Keys of a scenario block that are not metrics of the table.
bool is_metric(const std::string& key, const nlohmann::json& v) {
  if (key == "per_seed" || key == "name" || key == "file" || key == "scenarios" ||
      key == "totals") {
    return false;
  }
  return v.is_number() || v.is_boolean() || v.is_string() || v.is_null();
}

// The run folder of `seed` under `dir`, relative to it ("" when none holds
// a replay.html).
std::string replay_link(const std::filesystem::path& dir, const std::vector<std::string>& folders,
                        const nlohmann::json& seed) {
  if (!seed.is_number_integer() && !seed.is_number_unsigned()) return "";
  const std::string leaf = fmt::format("seed-{}", seed.get<std::uint64_t>());
  for (const std::string& f : folders) {
    const std::filesystem::path rel =
        f.empty() ? std::filesystem::path(leaf) : std::filesystem::path(f) / leaf;
    std::error_code ec;
    if (std::filesystem::is_regular_file(dir / rel / "replay.html", ec)) {
      return (rel / "replay.html").generic_string();
    }
  }
  return "";
}

nlohmann::json scenario_block(const std::filesystem::path& dir, const nlohmann::json& block,
                              const std::string& name, const std::vector<std::string>& folders) {
  nlohmann::json metrics = nlohmann::json::object();
  for (auto it = block.begin(); it != block.end(); ++it) {
    if (is_metric(it.key(), it.value())) metrics[it.key()] = it.value();
  }
  nlohmann::json cells = nlohmann::json::array();
  if (block.contains("per_seed") && block["per_seed"].is_array()) {
    for (const nlohmann::json& row : block["per_seed"]) {
      if (!row.is_object()) continue;
      nlohmann::json cell = row;
      cell["href"] = replay_link(dir, folders, row.value("seed", nlohmann::json()));
      cells.push_back(std::move(cell));
    }
  }
  return {{"name", name},
          {"file", block.value("file", "")},
          {"person_model", block.value("person_model", "")},
          {"metrics", metrics},
          {"per_seed", cells}};
}

}  // namespace

std::string campaign_report_html(const std::filesystem::path& dir, const nlohmann::json& campaign) {
  if (!campaign.is_object() ||
      (!campaign.contains("scenarios") && !campaign.contains("per_seed"))) {
    throw InputError({dir.string(), 0, 0}, "campaign", "neither `scenarios` nor `per_seed`");
  }
  nlohmann::json data;
  nlohmann::json scenarios = nlohmann::json::array();
  if (campaign.contains("scenarios") && campaign["scenarios"].is_array()) {
    for (const nlohmann::json& s : campaign["scenarios"]) {
      if (!s.is_object()) continue;
      const std::string name = s.value("name", "scenario");
      std::vector<std::string> folders = {name};
      const std::string file = s.value("file", "");
      if (!file.empty()) folders.push_back(std::filesystem::path(file).stem().string());
      folders.push_back("");
      scenarios.push_back(scenario_block(dir, s, name, folders));
    }
    nlohmann::json totals = nlohmann::json::object();
    const nlohmann::json& source = campaign.contains("totals") && campaign["totals"].is_object()
                                       ? campaign["totals"]
                                       : campaign;
    for (auto it = source.begin(); it != source.end(); ++it) {
      if (is_metric(it.key(), it.value())) totals[it.key()] = it.value();
    }
    data["totals"] = totals;
  } else {
    const std::string name = campaign.value("name", campaign.value("scenario", "campaign"));
    scenarios.push_back(scenario_block(dir, campaign, name, {""}));
    data["totals"] = nullptr;
  }
  data["scenarios"] = scenarios;
  data["title"] = scenarios.size() == 1
                      ? fmt::format("Campaign: {}", scenarios[0]["name"].get<std::string>())
                      : fmt::format("Campaign: {} scenarios", scenarios.size());
  const std::string json =
      script_safe_json(data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  const std::string title = escape_html(data["title"].get<std::string>());
  return fill_page(detail::report_html_text(), {{"/*STRATA_CSS*/", detail::report_css_text()},
                                                {"/*STRATA_JS*/", detail::report_js_text()},
                                                {"/*STRATA_DATA*/", json},
                                                {"STRATA_TITLE", title}});
}

void write_campaign_report(const std::filesystem::path& dir, const nlohmann::json& campaign) {
  const std::string page = campaign_report_html(dir, campaign);
  const std::filesystem::path path = dir / "report.html";
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError({path.string(), 0, 0}, "--out", "cannot write file");
  out.write(page.data(), static_cast<std::streamsize>(page.size()));
  if (!out) throw InputError({path.string(), 0, 0}, "--out", "write failed");
}

}  // namespace strata
