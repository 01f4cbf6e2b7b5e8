// PNG maps (ros_map.h): the same map as PNG and as PGM gives the same grid,
// and colour and alpha follow map_server's averaging rules. The PNG files are
// written here with libpng's simplified API (8-bit, not premultiplied).
#include <gtest/gtest.h>
#include <png.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "strata/core/rng.h"
#include "strata/world/ros_map.h"

namespace strata {
namespace {

namespace fs = std::filesystem;

class PngMap : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("strata_png_map_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes an 8-bit PNG of `channels` (1 grey, 2 grey+alpha, 3 RGB, 4 RGBA).
  std::string write_png(const std::string& name, int w, int h, int channels,
                        const std::vector<std::uint8_t>& samples) const {
    static constexpr png_uint_32 kFormats[] = {PNG_FORMAT_GRAY, PNG_FORMAT_GA, PNG_FORMAT_RGB,
                                               PNG_FORMAT_RGBA};
    EXPECT_EQ(samples.size(), static_cast<std::size_t>(w * h * channels));
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = static_cast<png_uint_32>(w);
    image.height = static_cast<png_uint_32>(h);
    image.format = kFormats[channels - 1];
    const std::string path = (dir_ / name).string();
    EXPECT_NE(png_image_write_to_file(&image, path.c_str(), 0, samples.data(), 0, nullptr), 0)
        << image.message;
    return path;
  }
  std::string write_pgm(const std::string& name, int w, int h,
                        const std::vector<std::uint8_t>& grey) const {
    std::ofstream out(dir_ / name, std::ios::binary);
    out << "P5\n" << w << " " << h << "\n255\n";
    out.write(reinterpret_cast<const char*>(grey.data()),
              static_cast<std::streamsize>(grey.size()));
    return (dir_ / name).string();
  }
  std::string write_yaml(const std::string& name, const std::string& image,
                         const std::string& extra) const {
    std::ofstream(dir_ / name) << "image: " << image
                               << "\nresolution: 0.05\norigin: [-1.0, 2.0, 0.0]\n"
                                  "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
                               << extra;
    return (dir_ / name).string();
  }
  fs::path dir_;
};

// A map with walls, free space, unexplored space and every grey level
// (the thresholds' own values among them), 64 x 48 pixels.
std::vector<std::uint8_t> test_map(int w, int h) {
  std::vector<std::uint8_t> grey(static_cast<std::size_t>(w * h));
  Rng rng(7);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t v = 254;
      if (x == 0 || y == 0 || x == w - 1 || y == h - 1 || (x == 20 && y > 10)) v = 0;
      if (x > 40 && y > 30) v = 205;
      if (y == 5) v = static_cast<std::uint8_t>((x * 4) % 256);  // a ramp
      if (y == 6) v = static_cast<std::uint8_t>(rng.uniform_index(256));
      grey[static_cast<std::size_t>(y * w + x)] = v;
    }
  }
  return grey;
}

TEST_F(PngMap, AGreyPngAndAPgmOfTheSameMapGiveTheSameGridCellForCell) {
  const int w = 64, h = 48;
  const std::vector<std::uint8_t> grey = test_map(w, h);
  write_pgm("m.pgm", w, h, grey);
  write_png("m.png", w, h, 1, grey);
  for (const std::string extra :
       {"negate: 0\n", "negate: 1\n", "negate: 0\nmode: scale\n", "negate: 1\nmode: scale\n",
        "negate: 0\nmode: raw\n", "negate: 1\nmode: raw\n"}) {
    SCOPED_TRACE(extra);
    const RosMap pgm = load_ros_map(write_yaml("pgm.yaml", "m.pgm", extra));
    const RosMap png = load_ros_map(write_yaml("png.yaml", "m.png", extra));
    EXPECT_EQ(png.image_format, "PNG");
    EXPECT_EQ(png.image_channels, 1);
    EXPECT_EQ(pgm.image_format, "P5");
    ASSERT_EQ(png.grid.width(), w);
    ASSERT_EQ(png.grid.height(), h);
    EXPECT_EQ(png.grid.cells(), pgm.grid.cells());
    EXPECT_EQ(png.occupancy, pgm.occupancy);
    EXPECT_EQ(png.grid.resolution(), pgm.grid.resolution());
    EXPECT_EQ(png.grid.origin().x, pgm.grid.origin().x);
    EXPECT_GT(png.grid.count(CellState::kOccupied), 0u);
    EXPECT_GT(png.grid.count(CellState::kFree), 0u);
  }
  // The image's top row is the map's top row in both.
  const RosMap png = load_ros_map(write_yaml("png.yaml", "m.png", "negate: 0\n"));
  EXPECT_EQ(png.grid.at(30, h - 1), CellState::kOccupied);  // border
  EXPECT_EQ(png.grid.at(50, 5), CellState::kUnknown);       // image rows > 30, x > 40
}

// Colour and grey+alpha images of grey pixels: RGB (r = g = b) is the grey
// map in every mode, and so are opaque grey+alpha and RGBA in scale and raw,
// which average the colour channels only. trinary averages alpha in, as
// map_server does: an opaque pixel v counts as (3·v + 255) / 4, so the
// unknown grey 205 reads as free (p = 0.147) and black stays occupied.
TEST_F(PngMap, ColourAndAlphaImagesOfGreyPixelsFollowMapServersMeans) {
  const int w = 64, h = 48;
  const std::vector<std::uint8_t> grey = test_map(w, h);
  write_png("grey.png", w, h, 1, grey);
  std::vector<std::uint8_t> ga, rgb, rgba;
  for (std::uint8_t v : grey) {
    ga.insert(ga.end(), {v, 255});
    rgb.insert(rgb.end(), {v, v, v});
    rgba.insert(rgba.end(), {v, v, v, 255});
  }
  write_png("ga.png", w, h, 2, ga);
  write_png("rgb.png", w, h, 3, rgb);
  write_png("rgba.png", w, h, 4, rgba);
  for (const std::string mode : {"trinary", "scale", "raw"}) {
    SCOPED_TRACE(mode);
    const std::string extra = "negate: 0\nmode: " + mode + "\n";
    const RosMap want = load_ros_map(write_yaml("grey.yaml", "grey.png", extra));
    const RosMap c3 = load_ros_map(write_yaml("c.yaml", "rgb.png", extra));
    EXPECT_EQ(c3.image_channels, 3);
    EXPECT_EQ(c3.occupancy, want.occupancy);
    const RosMap c2 = load_ros_map(write_yaml("c.yaml", "ga.png", extra));
    const RosMap c4 = load_ros_map(write_yaml("c.yaml", "rgba.png", extra));
    EXPECT_EQ(c2.image_channels, 2);
    EXPECT_EQ(c4.image_channels, 4);
    EXPECT_EQ(c2.occupancy, c4.occupancy);
    EXPECT_EQ(c2.grid.cells(), c4.grid.cells());
    if (mode != "trinary") {
      EXPECT_EQ(c4.occupancy, want.occupancy);
      continue;
    }
    // An oracle of map_server's trinary rule with alpha averaged in.
    std::vector<std::int8_t> oracle(grey.size());
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const double mean = (3.0 * grey[static_cast<std::size_t>(y * w + x)] + 255.0) / 4.0;
        const double p = (255.0 - mean) / 255.0;
        oracle[static_cast<std::size_t>((h - 1 - y) * w + x)] = p > 0.65 ? 100 : p < 0.196 ? 0 : -1;
      }
    }
    EXPECT_EQ(c4.occupancy, oracle);
    EXPECT_NE(c4.occupancy, want.occupancy);
    EXPECT_EQ(c4.grid.at(50, 5), CellState::kFree);  // 205 in the image
    EXPECT_EQ(c4.grid.at(0, 0), CellState::kOccupied);
  }
}

TEST(PngMapFiles, TheShippedGreyPngLoadsAsMapServerReadsIt) {
  const RosMap m = load_ros_map(std::string(STRATA_SOURCE_DIR) + "/tests/data/maps/tiny_grey.yaml");
  EXPECT_EQ(m.image_format, "PNG");
  ASSERT_EQ(m.grid.width(), 2);
  ASSERT_EQ(m.grid.height(), 2);
  // Image row 0 (254, 254) is the top of the map; row 1 (0, 0) the bottom.
  EXPECT_EQ(m.occupancy, (std::vector<std::int8_t>{100, 100, 0, 0}));
  EXPECT_EQ(m.grid.origin().x, -1.0);
}

RosMapMetadata metadata(MapMode mode, bool negate = false) {
  RosMapMetadata m;
  m.resolution = 0.05;
  m.mode = mode;
  m.negate = negate;
  m.occupied_thresh = 0.65;
  m.free_thresh = 0.196;
  return m;
}

std::int8_t value(MapMode mode, std::vector<std::uint8_t> pixel, bool negate = false) {
  return png_occupancy_value(metadata(mode, negate), pixel.data(), static_cast<int>(pixel.size()));
}

TEST(PngOccupancy, ColourIsAveragedToGrey) {
  // Pure red: mean 85, p = 170/255 = 0.667 > 0.65.
  EXPECT_EQ(value(MapMode::kTrinary, {255, 0, 0}), 100);
  // (255, 255, 0): mean 170, p = 0.333: between the thresholds.
  EXPECT_EQ(value(MapMode::kTrinary, {255, 255, 0}), -1);
  EXPECT_EQ(value(MapMode::kTrinary, {255, 255, 250}), 0);
  // Negated: p = mean / 255.
  EXPECT_EQ(value(MapMode::kTrinary, {255, 0, 0}, true), -1);
  EXPECT_EQ(value(MapMode::kTrinary, {10, 20, 30}, true), 0);
  // scale: (255, 255, 0) → 1 + floor(98 · (0.3333 - 0.196) / 0.454) = 30.
  EXPECT_EQ(value(MapMode::kScale, {255, 255, 0}), 30);
  // raw: the rounded mean, (1 + 2 + 2) / 3 = 1.67 → 2; above 100 unknown.
  EXPECT_EQ(value(MapMode::kRaw, {1, 2, 2}), 2);
  EXPECT_EQ(value(MapMode::kRaw, {100, 100, 103}), -1);
  EXPECT_EQ(value(MapMode::kRaw, {255, 255, 255}, true), 0);
}

TEST(PngOccupancy, TrinaryAveragesAlphaInScaleTakesTransparentAsUnknown) {
  // trinary: the mean of all four channels, as map_server: a white pixel
  // with alpha 0 has mean 191.25, p = 0.25: unknown, not free.
  EXPECT_EQ(value(MapMode::kTrinary, {255, 255, 255, 0}), -1);
  EXPECT_EQ(value(MapMode::kTrinary, {255, 255, 255, 255}), 0);
  // Grey+alpha is RGBA with three equal channels: (3 · 255 + 0) / 4 again.
  EXPECT_EQ(value(MapMode::kTrinary, {255, 0}), -1);
  // Black with alpha 0: mean 0 → p = 1 → occupied.
  EXPECT_EQ(value(MapMode::kTrinary, {0, 0}), 100);
  // scale: the colour channels only; a transparent pixel between the
  // thresholds is unknown, an opaque one graded, and the thresholds still hold.
  EXPECT_EQ(value(MapMode::kScale, {255, 255, 255, 0}), 0);
  EXPECT_EQ(value(MapMode::kScale, {128, 128, 128, 0}), -1);
  EXPECT_EQ(value(MapMode::kScale, {128, 0}), -1);
  EXPECT_EQ(value(MapMode::kScale, {128, 128, 128, 1}), value(MapMode::kScale, {128}));
  EXPECT_EQ(value(MapMode::kScale, {128, 255}), value(MapMode::kScale, {128}));
  EXPECT_GT(value(MapMode::kScale, {128}), 0);
  EXPECT_EQ(value(MapMode::kScale, {0, 0, 0, 0}), 100);
  // raw: the colour channels' mean, alpha ignored.
  EXPECT_EQ(value(MapMode::kRaw, {50, 50, 50, 0}), 50);
  EXPECT_EQ(value(MapMode::kRaw, {50, 0}), 50);
}

TEST_F(PngMap, APngIsToldByItsSignatureNotItsName) {
  write_png("looks_like.pgm", 2, 1, 1, {0, 255});
  const RosMap m = load_ros_map(write_yaml("m.yaml", "looks_like.pgm", "negate: 0\n"));
  EXPECT_EQ(m.image_format, "PNG");
  EXPECT_EQ(m.occupancy, (std::vector<std::int8_t>{100, 0}));
}

TEST_F(PngMap, BadPngFilesGiveOneLineNamingTheImage) {
  const std::vector<std::uint8_t> grey = test_map(64, 48);
  const std::string good = write_png("good.png", 64, 48, 1, grey);
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string y = write_yaml("m.yaml", "bad.png", "negate: 0\n");
  const std::string img = (dir_ / "bad.png").string();
  auto message_of = [&](const std::string& content) -> std::string {
    std::ofstream(dir_ / "bad.png", std::ios::binary) << content;
    try {
      load_ros_map(y);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  // Cut inside the image data.
  EXPECT_EQ(message_of(bytes.substr(0, bytes.size() / 2))
                .rfind(img + ": image: unreadable PNG image: ", 0),
            0u);
  // A flipped byte in the header chunk fails its CRC.
  std::string crc = bytes;
  crc[20] = static_cast<char>(crc[20] ^ 0x01);
  const std::string crc_message = message_of(crc);
  EXPECT_EQ(crc_message.rfind(img + ": image: unreadable PNG image: ", 0), 0u) << crc_message;
  EXPECT_NE(crc_message.find("CRC"), std::string::npos) << crc_message;
  // Only the signature.
  EXPECT_EQ(message_of(bytes.substr(0, 8)).rfind(img + ": image: unreadable PNG image: ", 0), 0u);
}

TEST_F(PngMap, SizeCapsAreCheckedBeforeThePixelsAreRead) {
  write_png("wide.png", 30000, 1, 1, std::vector<std::uint8_t>(30000, 255));
  try {
    load_ros_map(write_yaml("m.yaml", "wide.png", "negate: 0\n"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir_ / "wide.png").string() +
                  ": image: 30000 x 1 pixels is above the cap of 20000 per side");
  }
}

TEST(RosMapFromPng, RejectsAnInconsistentImage) {
  PngImage img{.width = 2, .height = 1, .channels = 3, .samples = {0, 0, 0}};
  EXPECT_THROW(ros_map_from_png(metadata(MapMode::kTrinary), img), std::invalid_argument);
}

}  // namespace
}  // namespace strata
