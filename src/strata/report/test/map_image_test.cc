#include "strata/report/map_image.h"

#include <fontconfig/fontconfig.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <numbers>

#include "strata/core/error.h"

namespace strata {
namespace {

// The RGB of a pixel of a cairo image surface (RGB24 or ARGB32).
std::uint32_t pixel(cairo_surface_t* s, int x, int y) {
  cairo_surface_flush(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  return reinterpret_cast<const std::uint32_t*>(data + y * stride)[x] & 0xffffffu;
}

OccupancyGrid small_grid(GridOrigin origin = {}) {
  OccupancyGrid g(4, 3, 0.5, origin);
  g.set(0, 0, CellState::kOccupied);  // bottom-left
  g.set(3, 2, CellState::kUnknown);   // top-right
  return g;
}

TEST(MapImage, DrawsCellsWithRowZeroAtTheBottom) {
  const MapImage img(small_grid(), {.pixels_per_cell = 10, .margin_px = 5});
  EXPECT_EQ(img.width_px(), 50);
  EXPECT_EQ(img.height_px(), 40);
  cairo_surface_t* s = cairo_get_target(img.context());
  EXPECT_EQ(pixel(s, 10, 30), 0x000000u);  // cell (0, 0): occupied, black
  EXPECT_EQ(pixel(s, 40, 10), 0x999999u);  // cell (3, 2): unknown, grey 0.6
  EXPECT_EQ(pixel(s, 20, 20), 0xffffffu);  // a free cell
  EXPECT_EQ(pixel(s, 2, 2), 0xd9d9e6u);    // the margin
}

TEST(MapImage, WorldToPixelMapsCellCentresAndInverts) {
  for (const double yaw : {0.0, 0.7}) {
    const OccupancyGrid g = small_grid({1.0, -2.0, yaw});
    const MapImage img(g, {.pixels_per_cell = 10, .margin_px = 5});
    EXPECT_DOUBLE_EQ(img.pixels_per_metre(), 20.0);
    const Vec2 p = img.to_pixel(g.cell_center(0, 0));
    EXPECT_NEAR(p.x(), 10.0, 1e-9);
    EXPECT_NEAR(p.y(), 30.0, 1e-9);
    const Vec2 q = img.to_pixel(g.cell_center(3, 2));
    EXPECT_NEAR(q.x(), 40.0, 1e-9);
    EXPECT_NEAR(q.y(), 10.0, 1e-9);
    const Vec2 w(0.3, -1.1);
    EXPECT_NEAR((img.to_world(img.to_pixel(w)) - w).norm(), 0.0, 1e-12);
  }
}

TEST(MapImage, AutomaticScaleReachesTheMinimumSize) {
  const MapImage img(OccupancyGrid(160, 120, 0.05));
  EXPECT_EQ(img.width_px(), 800 + 16);
  EXPECT_EQ(img.height_px(), 600 + 16);
  const MapImage big(OccupancyGrid(8192, 10, 0.05), {.margin_px = 0});
  EXPECT_EQ(big.width_px(), 4096);
  EXPECT_THROW(MapImage(OccupancyGrid(100, 100, 0.05), {.pixels_per_cell = 100}),
               std::invalid_argument);
}

TEST(MapImage, PrimitivesDrawInWorldCoordinates) {
  MapImage img(OccupancyGrid(40, 40, 0.1), {.pixels_per_cell = 5, .margin_px = 0});
  const Rgb red{1.0, 0.0, 0.0};
  const Vec2 line[2] = {{0.5, 1.0}, {3.5, 1.0}};
  img.draw_polyline(line, {.colour = red, .width_px = 3.0});
  cairo_surface_t* s = cairo_get_target(img.context());
  const Vec2 mid = img.to_pixel({2.0, 1.0});
  EXPECT_EQ(pixel(s, static_cast<int>(mid.x()), static_cast<int>(mid.y())), 0xff0000u);
  const Vec2 off = img.to_pixel({2.0, 2.0});
  EXPECT_EQ(pixel(s, static_cast<int>(off.x()), static_cast<int>(off.y())), 0xffffffu);
  img.draw_circle({2.0, 3.0}, 0.4, {.colour = {0.0, 0.0, 1.0}}, 1.0);
  const Vec2 c = img.to_pixel({2.0, 3.0});
  EXPECT_EQ(pixel(s, static_cast<int>(c.x()), static_cast<int>(c.y())), 0x0000ffu);
  // Heading φ = π/2 points along +x: the tick ends right of the dot.
  img.draw_pose({1.0, 2.0, std::numbers::pi / 2}, 0.5, {.colour = {0.0, 1.0, 0.0}});
  const Vec2 tick = img.to_pixel({1.4, 2.0});
  EXPECT_EQ(pixel(s, static_cast<int>(tick.x()), static_cast<int>(tick.y())), 0x00ff00u);
  img.draw_label({0.2, 0.2}, "table", red);
}

TEST(MapImage, WritesAPngThatReadsBack) {
  const MapImage img(small_grid(), {.pixels_per_cell = 10, .margin_px = 5});
  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / "strata_map_image_test.png";
  img.write_png(path.string());
  cairo_surface_t* back = cairo_image_surface_create_from_png(path.string().c_str());
  ASSERT_EQ(cairo_surface_status(back), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(back), 50);
  EXPECT_EQ(cairo_image_surface_get_height(back), 40);
  EXPECT_EQ(pixel(back, 10, 30), 0x000000u);
  EXPECT_EQ(pixel(back, 20, 20), 0xffffffu);
  cairo_surface_destroy(back);
  std::filesystem::remove(path);
  const std::string bytes = img.encode_png();
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_THROW(img.write_png("/nonexistent-dir/x.png"), InputError);
}

// cairo keeps its font caches (and fontconfig patterns) until told to let
// go; releasing them at the end keeps LeakSanitizer quiet in the asan preset.
class CairoCaches : public ::testing::Environment {
 public:
  void TearDown() override {
    cairo_debug_reset_static_data();
    FcFini();
  }
};
const auto* const kCairoCaches = ::testing::AddGlobalTestEnvironment(new CairoCaches);

}  // namespace
}  // namespace strata
