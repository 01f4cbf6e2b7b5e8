// `strata map MAP_YAML [--json] [--png FILE]`: loads a ROS map_server map and
// prints what Strata sees in it.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "strata/cli/commands.h"
#include "strata/core/number_text.h"
#include "strata/report/map_image.h"
#include "strata/world/ros_map.h"

namespace strata::cli {
namespace {

struct MapOptions {
  std::string yaml;
  bool json = false;
  std::string png;
};

double percent(std::size_t n, std::size_t total) {
  return total == 0 ? 0.0 : 100.0 * static_cast<double>(n) / static_cast<double>(total);
}

int run_map(const MapOptions& o) {
  const RosMap map = load_ros_map(o.yaml);
  for (const std::string& w : map.warnings) spdlog::warn("{}", w);
  const OccupancyGrid& g = map.grid;
  const RosMapMetadata& m = map.metadata;
  const std::size_t n_free = g.count(CellState::kFree);
  const std::size_t n_occ = g.count(CellState::kOccupied);
  const std::size_t n_unk = g.count(CellState::kUnknown);
  if (!o.png.empty()) MapImage(g).write_png(o.png);

  if (o.json) {
    nlohmann::ordered_json j;
    j["width"] = g.width();
    j["height"] = g.height();
    j["resolution"] = g.resolution();
    j["origin"] = {m.origin.x, m.origin.y, m.origin.yaw};
    j["free"] = n_free;
    j["occupied"] = n_occ;
    j["unknown"] = n_unk;
    j["width_m"] = round_measured(g.width_m(), g.resolution());
    j["height_m"] = round_measured(g.height_m(), g.resolution());
    j["mode"] = std::string(to_string(m.mode));
    j["negate"] = m.negate;
    j["occupied_thresh"] = m.occupied_thresh;
    j["free_thresh"] = m.free_thresh;
    j["image"] = m.image_path;
    j["image_format"] = map.image_format;
    j["image_maxval"] = map.image_maxval;
    if (map.image_format == "PNG")
      j["image_color"] = std::string(png_color_name(map.image_channels));
    if (!o.png.empty()) j["png"] = o.png;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  const std::size_t n = g.size();
  std::cout << fmt::format(
      "map       {}\n"
      "image     {} ({}, maxval {})\n"
      "rules     mode {}, negate {}, occupied_thresh {}, free_thresh {}\n"
      "grid      {} x {} cells at {} m = {} m x {} m\n"
      "origin    x {} m, y {} m, yaw {} rad (lower-left corner of cell (0, 0))\n"
      "free      {:>9} ({:.1f} %)\n"
      "occupied  {:>9} ({:.1f} %)\n"
      "unknown   {:>9} ({:.1f} %)\n",
      o.yaml, m.image_path,
      map.image_format == "PNG" ? "PNG " + std::string(png_color_name(map.image_channels))
                                : map.image_format,
      map.image_maxval, to_string(m.mode), m.negate ? 1 : 0, m.occupied_thresh, m.free_thresh,
      g.width(), g.height(), g.resolution(), format_measured(g.width_m(), g.resolution()),
      format_measured(g.height_m(), g.resolution()), m.origin.x, m.origin.y, m.origin.yaw, n_free,
      percent(n_free, n), n_occ, percent(n_occ, n), n_unk, percent(n_unk, n));
  if (!o.png.empty()) std::cout << "picture   " << o.png << "\n";
  return 0;
}

}  // namespace

void add_map_command(CLI::App& app, int& exit_code) {
  // shared_ptr: the options must outlive this function, until CLI11 runs the callback.
  auto opts = std::make_shared<MapOptions>();
  CLI::App* cmd = app.add_subcommand(
      "map", "Load a ROS map_server map (YAML + PGM or PNG) and print what Strata sees in it");
  cmd->add_option("MAP_YAML", opts->yaml, "the map's YAML file")->required();
  cmd->add_flag(
      "--json", opts->json,
      "print a JSON object (width, height, resolution, origin, free, occupied, unknown, ...)");
  cmd->add_option("--png", opts->png, "write a picture of the grid to this PNG file");
  cmd->callback([opts, &exit_code] { exit_code = run_map(*opts); });
}

}  // namespace strata::cli
