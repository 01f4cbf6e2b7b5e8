#pragma once
/// @file
/// ROS map_server map files (a YAML file plus a PGM or PNG image) loaded as
/// map_server (ROS 1 `map_server/image_loader.cpp`) interprets them.
///
/// YAML keys: `image` (path, relative to the YAML file's folder unless
/// absolute), `resolution` (m/cell, > 0), `origin` [x, y, yaw] (pose of the
/// lower-left pixel, REP-103 yaw), `negate` (0/1 or false/true),
/// `occupied_thresh` and `free_thresh` (in [0, 1], free < occupied), optional
/// `mode` (`trinary` default, `scale`, `raw`). Other keys are ignored, as
/// map_server does, but reported in RosMap::warnings.
///
/// Image: binary P5 or ASCII P2 PGM, comment lines (`#` to end of line)
/// anywhere in the header, maxval 1..65535 (16-bit samples big-endian in P5);
/// or PNG (told by its signature, whatever the file's name): grey,
/// grey+alpha, RGB or RGBA, as 8-bit samples (16-bit ones by their high byte,
/// grey below 8 bits widened, a palette expanded to its colours, a tRNS
/// chunk as alpha; as SDL_image hands them to map_server).
///
/// A PNG pixel is first made one grey value v (0..255, M = 255) by
/// map_server's rule, the mean of its channels: in `trinary` mode of all of
/// them, alpha included (grey+alpha counts as RGBA with r = g = b, so
/// v = (3·g + a) / 4); in `scale` and `raw` of the colour channels only.
/// Then v is classified as a PGM sample below, except that in `scale` a
/// fully transparent pixel (alpha 0) between the thresholds is unknown (−1),
/// and that `raw` rounds a fractional mean. Deviations from map_server, where
/// its image library gets in the way: a palette image is read as its colours
/// (map_server averages the palette indices), and an RGB image without alpha
/// is opaque (map_server's `scale` takes its blue channel for alpha).
///
/// Per pixel of value v with maxval M (M = 255 for ordinary maps):
///   p = (M − v) / M, or p = v / M when negate is set;
///   trinary: p > occupied_thresh → occupied (100), p < free_thresh → free (0),
///            otherwise unknown (−1). A p exactly equal to a threshold is
///            therefore neither occupied nor free.
///   scale:   the same three classes and CellStates as trinary; the
///            in-between pixels keep the graded nav_msgs value
///            1 + ⌊98·(p − free)/(occupied − free)⌋ (1..99) in
///            RosMap::occupancy, and are CellState::kUnknown in the grid.
///   raw:     the nav_msgs value is the sample itself, w = v (or M − v with
///            negate) when w ≤ 100, else −1 (ROS 2's rule; a nav_msgs cell
///            cannot hold more). CellState: −1 → unknown, else with
///            q = w / 100: q > occupied_thresh → occupied,
///            q < free_thresh → free, otherwise unknown.
/// Image row 0 is the TOP of the map; grid row 0 is the bottom.
///
/// Every problem throws InputError `file:line:column: field: message`: YAML
/// positions come from yaml-cpp, PGM header positions are counted in the
/// image file; size caps (kMaxGridSide, kMaxGridCells) are checked before
/// anything is allocated.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "strata/core/error.h"
#include "strata/world/occupancy_grid.h"

namespace strata {

enum class MapMode : std::uint8_t { kTrinary, kScale, kRaw };

/// "trinary", "scale" or "raw".
std::string_view to_string(MapMode mode);

/// A greyscale PGM image as stored in the file.
struct PgmImage {
  int width = 0;
  int height = 0;
  int maxval = 255;
  bool ascii = false;                  ///< P2 (true) or P5 (false)
  std::vector<std::uint16_t> samples;  ///< row-major, row 0 = TOP row of the image
};

/// Reads a P5 or P2 PGM file. `path` is used verbatim in error messages.
/// Throws InputError (field `image`).
PgmImage read_pgm(const std::string& path);

/// A PNG image as 8-bit samples, after the transforms described above.
struct PngImage {
  int width = 0;
  int height = 0;
  int channels = 1;                   ///< 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA
  int bit_depth = 8;                  ///< in the file
  bool palette = false;               ///< the file held palette indices
  std::vector<std::uint8_t> samples;  ///< row-major, channels interleaved, row 0 = TOP row
};

/// "grey", "grey+alpha", "RGB" or "RGBA".
std::string_view png_color_name(int channels);

/// Does the file start with the PNG signature?
bool is_png_file(const std::string& path);

/// Reads a PNG file through libpng. Throws InputError (field `image`).
PngImage read_png(const std::string& path);

/// The map_server YAML fields, validated.
struct RosMapMetadata {
  std::string image;              ///< as written in the YAML
  std::string image_path;         ///< resolved against the YAML file's folder
  SourceLocation image_location;  ///< where `image` is written in the YAML
  double resolution = 0.0;
  GridOrigin origin;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::kTrinary;
};

/// Parses and validates the YAML text of a map file; `yaml_path` names it in
/// errors and anchors a relative `image`. Does not open the image. Returns
/// unknown-key warnings through `warnings` when non-null. Throws InputError.
RosMapMetadata parse_ros_map_yaml(const std::string& yaml_text, const std::string& yaml_path,
                                  std::vector<std::string>* warnings = nullptr);

/// A loaded map: the grid Strata plans on, plus what map_server would publish.
struct RosMap {
  std::string yaml_path;
  RosMapMetadata metadata;
  int image_maxval = 255;
  bool image_ascii = false;
  std::string image_format = "P5";  ///< "P5", "P2" or "PNG"
  int image_channels = 1;           ///< PNG: 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA
  OccupancyGrid grid;
  /// nav_msgs/OccupancyGrid data (−1 unknown, 0..100), same layout as `grid`
  /// (row-major, row 0 at the bottom), for every mode.
  std::vector<std::int8_t> occupancy;
  std::vector<std::string> warnings;  ///< ignored keys and the like, one line each
};

/// Classifies one sample (0 <= sample <= maxval) by the rules above: the
/// nav_msgs value (−1..100).
std::int8_t occupancy_value(const RosMapMetadata& metadata, int maxval, int sample);
/// The CellState of a nav_msgs value under the metadata's mode and thresholds.
CellState cell_state_of(const RosMapMetadata& metadata, std::int8_t occupancy);

/// Builds the grid from an already read image (row flip, classification).
/// Throws std::invalid_argument when the image is inconsistent (sample count
/// not width x height, a sample above maxval): read_pgm never returns one.
RosMap ros_map_from_image(const RosMapMetadata& metadata, const PgmImage& image);

/// The nav_msgs value (−1..100) of one PNG pixel (`channels` samples) by
/// the rules above.
std::int8_t png_occupancy_value(const RosMapMetadata& metadata, const std::uint8_t* pixel,
                                int channels);

/// Builds the grid from an already read PNG image. Throws
/// std::invalid_argument when the image is inconsistent (read_png never returns one).
RosMap ros_map_from_png(const RosMapMetadata& metadata, const PngImage& image);

/// Loads `yaml_path` and its image. Throws InputError.
RosMap load_ros_map(const std::string& yaml_path);

}  // namespace strata
