#include "strata/world/ros_map.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace strata {
namespace {

constexpr std::array<std::string_view, 7> kKnownKeys = {
    "image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"};
// A map YAML is a handful of lines; anything much bigger is not one.
constexpr std::uintmax_t kMaxYamlBytes = 1u << 20;

SourceLocation location(const std::string& file, const YAML::Mark& mark) {
  if (mark.line < 0) return {file};
  return {file, mark.line + 1, mark.column + 1};
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "'" + n.Scalar() + "'";
}

struct Entry {
  YAML::Node key;
  YAML::Node value;
};

class MapYaml {
 public:
  MapYaml(const std::string& file, const YAML::Node& root) : file_(file), root_(root) {
    for (const auto& kv : root) {
      if (!kv.first.IsScalar()) {
        throw InputError(location(file_, kv.first.Mark()), "",
                         "keys of a map file must be plain names");
      }
      const std::string name = kv.first.Scalar();
      const auto [it, inserted] = entries_.emplace(name, Entry{kv.first, kv.second});
      if (!inserted) {
        throw InputError(
            location(file_, kv.first.Mark()), name,
            "duplicate key (first on line " + std::to_string(it->second.key.Mark().line + 1) + ")");
      }
    }
  }

  // Keys map_server does not know, with the nearest known key when close.
  void collect_unknown(std::vector<std::string>* warnings) const {
    for (const auto& [name, e] : entries_) {
      if (std::find(kKnownKeys.begin(), kKnownKeys.end(), name) != kKnownKeys.end()) continue;
      std::string msg = "not a map_server key, ignored";
      if (const auto close = closest_known(name); !close.empty()) {
        msg += " (did you mean '" + close + "'?)";
      }
      if (warnings)
        warnings->push_back(format_input_error(location(file_, e.key.Mark()), name, msg));
    }
  }

  const Entry* find(const std::string& key) const {
    const auto it = entries_.find(key);
    return it == entries_.end() ? nullptr : &it->second;
  }

  const Entry& require(const std::string& key) const {
    if (const Entry* e = find(key)) return *e;
    std::string msg = "missing required key";
    for (const auto& [name, e] : entries_) {
      if (std::find(kKnownKeys.begin(), kKnownKeys.end(), name) == kKnownKeys.end() &&
          closest_known(name) == key) {
        msg += " (line " + std::to_string(e.key.Mark().line + 1) + " has '" + name + "': a typo?)";
        break;
      }
    }
    throw InputError(location(file_, root_.Mark()), key, msg);
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& field,
                         const std::string& msg) const {
    throw InputError(location(file_, at.Mark()), field, msg);
  }

  double number(const YAML::Node& n, const std::string& field, const std::string& what = "") const {
    const std::string prefix = what.empty() ? "" : what + " ";
    double v = 0.0;
    if (!n.IsScalar()) fail(n, field, prefix + "must be a number, found " + describe(n));
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, field, prefix + "must be a number, found " + describe(n));
    }
    if (!std::isfinite(v)) fail(n, field, prefix + "must be a finite number, found " + describe(n));
    return v;
  }

 private:
  static std::string closest_known(const std::string& name) {
    std::string best;
    std::size_t best_d = 3;  // at most two edits, or a known key inside the name
    for (const auto k : kKnownKeys) {
      std::size_t d = edit_distance(name, k);
      if (name.find(k) != std::string::npos) d = std::min<std::size_t>(d, 1);
      if (d < best_d) {
        best_d = d;
        best = std::string(k);
      }
    }
    return best;
  }

  std::string file_;
  YAML::Node root_;
  std::map<std::string, Entry> entries_;
};

}  // namespace

std::string_view to_string(MapMode mode) {
  switch (mode) {
    case MapMode::kTrinary:
      return "trinary";
    case MapMode::kScale:
      return "scale";
    case MapMode::kRaw:
      return "raw";
  }
  return "trinary";
}

RosMapMetadata parse_ros_map_yaml(const std::string& yaml_text, const std::string& yaml_path,
                                  std::vector<std::string>* warnings) {
  check_yaml_characters(yaml_text, yaml_path);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(location(yaml_path, e.mark), "", "invalid YAML: " + e.msg);
  }
  if (!root.IsMap()) {
    throw InputError(location(yaml_path, root.Mark()), "",
                     "a map file must be a YAML mapping with keys image, resolution, origin, "
                     "negate, occupied_thresh, free_thresh, found " +
                         describe(root));
  }
  const MapYaml doc(yaml_path, root);
  doc.collect_unknown(warnings);
  RosMapMetadata m;

  const Entry& image = doc.require("image");
  if (!image.value.IsScalar() || image.value.Scalar().empty()) {
    doc.fail(image.value, "image", "must name the image file, found " + describe(image.value));
  }
  m.image = image.value.Scalar();
  m.image_location = location(yaml_path, image.value.Mark());
  const std::filesystem::path image_path(m.image);
  m.image_path = image_path.is_absolute()
                     ? m.image
                     : (std::filesystem::path(yaml_path).parent_path() / image_path).string();

  const Entry& res = doc.require("resolution");
  m.resolution = doc.number(res.value, "resolution");
  if (!(m.resolution > 0.0)) {
    doc.fail(res.value, "resolution",
             "must be positive (metres per cell), found " + describe(res.value));
  }

  const Entry& origin = doc.require("origin");
  if (!origin.value.IsSequence() || origin.value.size() != 3) {
    doc.fail(origin.value, "origin",
             "must be a list of 3 numbers [x, y, yaw], found " +
                 (origin.value.IsSequence() ? std::to_string(origin.value.size()) + " elements"
                                            : describe(origin.value)));
  }
  m.origin.x = doc.number(origin.value[0], "origin", "x");
  m.origin.y = doc.number(origin.value[1], "origin", "y");
  m.origin.yaw = doc.number(origin.value[2], "origin", "yaw");

  const Entry& negate = doc.require("negate");
  {
    const YAML::Node& n = negate.value;
    bool ok = false;
    if (n.IsScalar()) {
      int i = 0;
      bool b = false;
      if (YAML::convert<int>::decode(n, i)) {
        if (i != 0 && i != 1) doc.fail(n, "negate", "must be 0 or 1, found " + describe(n));
        m.negate = i == 1;
        ok = true;
      } else if (YAML::convert<bool>::decode(n, b)) {
        m.negate = b;
        ok = true;
      }
    }
    if (!ok) doc.fail(n, "negate", "must be 0 or 1, found " + describe(n));
  }

  const Entry& occ = doc.require("occupied_thresh");
  m.occupied_thresh = doc.number(occ.value, "occupied_thresh");
  if (m.occupied_thresh < 0.0 || m.occupied_thresh > 1.0) {
    doc.fail(occ.value, "occupied_thresh", "must be in [0, 1], found " + describe(occ.value));
  }
  const Entry& fr = doc.require("free_thresh");
  m.free_thresh = doc.number(fr.value, "free_thresh");
  if (m.free_thresh < 0.0 || m.free_thresh > 1.0) {
    doc.fail(fr.value, "free_thresh", "must be in [0, 1], found " + describe(fr.value));
  }
  if (!(m.free_thresh < m.occupied_thresh)) {
    doc.fail(fr.value, "free_thresh",
             "must be less than occupied_thresh (" + occ.value.Scalar() + "), found " +
                 describe(fr.value));
  }

  if (const Entry* mode = doc.find("mode")) {
    const std::string s = mode->value.IsScalar() ? mode->value.Scalar() : "";
    if (s == "trinary") {
      m.mode = MapMode::kTrinary;
    } else if (s == "scale") {
      m.mode = MapMode::kScale;
    } else if (s == "raw") {
      m.mode = MapMode::kRaw;
    } else {
      doc.fail(mode->value, "mode",
               "must be trinary, scale or raw, found " + describe(mode->value));
    }
  }
  return m;
}

std::int8_t occupancy_value(const RosMapMetadata& m, int maxval, int sample) {
  if (m.mode == MapMode::kRaw) {
    const int w = m.negate ? maxval - sample : sample;
    return w <= 100 ? static_cast<std::int8_t>(w) : std::int8_t{-1};
  }
  // Integer difference first: for maxval 255 this is map_server's
  // (255 - v) / 255.0 to the last bit, which matters at the thresholds.
  const double p = m.negate ? static_cast<double>(sample) / maxval
                            : static_cast<double>(maxval - sample) / maxval;
  if (p > m.occupied_thresh) return 100;
  if (p < m.free_thresh) return 0;
  if (m.mode == MapMode::kTrinary) return -1;
  const double ratio = (p - m.free_thresh) / (m.occupied_thresh - m.free_thresh);
  return static_cast<std::int8_t>(1 + static_cast<int>(98.0 * ratio));
}

CellState cell_state_of(const RosMapMetadata& m, std::int8_t occupancy) {
  if (occupancy < 0) return CellState::kUnknown;
  if (m.mode == MapMode::kRaw) {
    const double q = occupancy / 100.0;
    if (q > m.occupied_thresh) return CellState::kOccupied;
    if (q < m.free_thresh) return CellState::kFree;
    return CellState::kUnknown;
  }
  if (occupancy == 100) return CellState::kOccupied;
  if (occupancy == 0) return CellState::kFree;
  return CellState::kUnknown;
}

RosMap ros_map_from_image(const RosMapMetadata& metadata, const PgmImage& image) {
  if (image.width <= 0 || image.height <= 0 || image.maxval < 1 || image.maxval > 65535 ||
      image.samples.size() !=
          static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height)) {
    throw std::invalid_argument("ros_map_from_image: image size and samples disagree");
  }
  RosMap map;
  map.metadata = metadata;
  map.image_maxval = image.maxval;
  map.image_ascii = image.ascii;
  map.grid = OccupancyGrid(image.width, image.height, metadata.resolution, metadata.origin,
                           CellState::kUnknown);
  // One table entry per possible sample keeps the per-pixel work to a lookup.
  std::vector<std::int8_t> value_of(static_cast<std::size_t>(image.maxval) + 1);
  std::vector<CellState> state_of(value_of.size());
  for (int v = 0; v <= image.maxval; ++v) {
    value_of[v] = occupancy_value(metadata, image.maxval, v);
    state_of[v] = cell_state_of(metadata, value_of[v]);
  }
  map.occupancy.resize(map.grid.size());
  const auto w = static_cast<std::size_t>(image.width);
  for (int row = 0; row < image.height; ++row) {
    const int iy = image.height - 1 - row;  // image row 0 is the top of the map
    const std::uint16_t* src = image.samples.data() + static_cast<std::size_t>(row) * w;
    for (int ix = 0; ix < image.width; ++ix) {
      const std::uint16_t v = src[ix];
      if (v > image.maxval) throw std::invalid_argument("ros_map_from_image: sample above maxval");
      map.occupancy[map.grid.linear(ix, iy)] = value_of[v];
      map.grid.set(ix, iy, state_of[v]);
    }
  }
  return map;
}

std::string_view png_color_name(int channels) {
  switch (channels) {
    case 1:
      return "grey";
    case 2:
      return "grey+alpha";
    case 3:
      return "RGB";
    case 4:
      return "RGBA";
    default:
      return "unknown";
  }
}

std::int8_t png_occupancy_value(const RosMapMetadata& m, const std::uint8_t* pixel, int channels) {
  const bool has_alpha = channels == 2 || channels == 4;
  const int alpha = has_alpha ? pixel[channels - 1] : 255;
  // map_server's mean: grey+alpha arrives from SDL_image as RGBA with three
  // equal colour channels; trinary averages alpha in, the other modes not.
  const int colour = channels <= 2 ? 3 * pixel[0] : pixel[0] + pixel[1] + pixel[2];
  const bool with_alpha = has_alpha && m.mode == MapMode::kTrinary;
  const int sum = colour + (with_alpha ? alpha : 0);
  const int n = 3 + (with_alpha ? 1 : 0);
  double mean = channels == 1 ? pixel[0] : static_cast<double>(sum) / n;
  if (m.negate) mean = 255.0 - mean;
  if (m.mode == MapMode::kRaw) {
    const long w = std::lround(mean);
    return w <= 100 ? static_cast<std::int8_t>(w) : std::int8_t{-1};
  }
  // For a grey pixel v this is (255 - v) / 255.0, the PGM rule to the bit.
  const double p = (255.0 - mean) / 255.0;
  if (p > m.occupied_thresh) return 100;
  if (p < m.free_thresh) return 0;
  if (m.mode == MapMode::kTrinary || alpha == 0) return -1;
  const double ratio = (p - m.free_thresh) / (m.occupied_thresh - m.free_thresh);
  return static_cast<std::int8_t>(1 + static_cast<int>(98.0 * ratio));
}

RosMap ros_map_from_png(const RosMapMetadata& metadata, const PngImage& image) {
  if (image.width <= 0 || image.height <= 0 || image.channels < 1 || image.channels > 4 ||
      image.samples.size() != static_cast<std::size_t>(image.width) *
                                  static_cast<std::size_t>(image.height) *
                                  static_cast<std::size_t>(image.channels)) {
    throw std::invalid_argument("ros_map_from_png: image size and samples disagree");
  }
  RosMap map;
  map.metadata = metadata;
  map.image_maxval = 255;
  map.image_format = "PNG";
  map.image_channels = image.channels;
  map.grid = OccupancyGrid(image.width, image.height, metadata.resolution, metadata.origin,
                           CellState::kUnknown);
  map.occupancy.resize(map.grid.size());
  const auto c = static_cast<std::size_t>(image.channels);
  const std::size_t row_bytes = static_cast<std::size_t>(image.width) * c;
  for (int row = 0; row < image.height; ++row) {
    const int iy = image.height - 1 - row;  // image row 0 is the top of the map
    const std::uint8_t* src = image.samples.data() + static_cast<std::size_t>(row) * row_bytes;
    for (int ix = 0; ix < image.width; ++ix) {
      const std::int8_t v =
          png_occupancy_value(metadata, src + static_cast<std::size_t>(ix) * c, image.channels);
      map.occupancy[map.grid.linear(ix, iy)] = v;
      map.grid.set(ix, iy, cell_state_of(metadata, v));
    }
  }
  return map;
}

RosMap load_ros_map(const std::string& yaml_path) {
  std::error_code ec;
  if (std::filesystem::is_directory(yaml_path, ec)) {
    throw InputError({yaml_path}, "", "cannot open map file: is a directory");
  }
  std::ifstream in(yaml_path, std::ios::binary);
  if (!in) {
    throw InputError({yaml_path}, "", std::string("cannot open map file: ") + std::strerror(errno));
  }
  // A device or a pipe has no size to check and may never end (/dev/zero).
  if (!std::filesystem::is_regular_file(yaml_path, ec)) {
    throw InputError({yaml_path}, "", "cannot open map file: not a regular file");
  }
  const auto size = std::filesystem::file_size(yaml_path, ec);
  if (!ec && size > kMaxYamlBytes) {
    throw InputError({yaml_path}, "",
                     "map file is " + std::to_string(size) +
                         " bytes; a map_server YAML is a few lines (limit 1 MiB)");
  }
  std::ostringstream text;
  text << in.rdbuf();

  std::vector<std::string> warnings;
  const RosMapMetadata meta = parse_ros_map_yaml(text.str(), yaml_path, &warnings);
  if (std::filesystem::is_directory(meta.image_path, ec)) {
    throw InputError(meta.image_location, "image", "'" + meta.image_path + "' is a directory");
  }
  if (!std::ifstream(meta.image_path, std::ios::binary)) {
    throw InputError(meta.image_location, "image",
                     "cannot open '" + meta.image_path + "': " + std::strerror(errno));
  }
  RosMap map;
  if (is_png_file(meta.image_path)) {
    map = ros_map_from_png(meta, read_png(meta.image_path));
  } else {
    map = ros_map_from_image(meta, read_pgm(meta.image_path));
    map.image_format = map.image_ascii ? "P2" : "P5";
  }
  map.yaml_path = yaml_path;
  map.warnings = std::move(warnings);
  return map;
}

}  // namespace strata
