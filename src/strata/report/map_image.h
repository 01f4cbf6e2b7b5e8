#pragma once
/// @file
/// A picture of an occupancy grid drawn with cairo (free white, occupied
/// black, unknown grey), the base every Strata figure draws on: it owns the
/// image surface, exposes the world → pixel transform and a few primitives in
/// world coordinates (paths, discs, poses, labels), and writes PNG.
///
/// Pixel frame: x to the right, y DOWN, origin at the image's top-left
/// corner; the grid's row 0 (bottom) is drawn at the bottom. A grid whose
/// origin has a yaw is drawn in its own frame (rows horizontal), and world
/// points are transformed accordingly.

#include <cairo.h>

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "strata/core/geometry.h"
#include "strata/world/occupancy_grid.h"

namespace strata {

/// A colour, components in [0, 1].
struct Rgb {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
};

struct MapImageOptions {
  /// Pixels per grid cell; 0 picks the smallest whole number that makes the
  /// longer side at least `min_long_side_px`, shrinking (fractional) when one
  /// pixel per cell would exceed `max_long_side_px`.
  double pixels_per_cell = 0.0;
  int min_long_side_px = 800;
  int max_long_side_px = 4096;
  int margin_px = 8;  ///< border around the grid
  Rgb free{1.0, 1.0, 1.0};
  Rgb occupied{0.0, 0.0, 0.0};
  Rgb unknown{0.6, 0.6, 0.6};
  Rgb background{0.85, 0.85, 0.9};  ///< the margin
};

/// Line style for the primitives; widths are in pixels, so figures look the
/// same whatever the map's scale.
struct Stroke {
  Rgb colour;
  double width_px = 2.0;
  double alpha = 1.0;
};

class MapImage {
 public:
  /// Draws `grid` onto a new surface. Throws std::invalid_argument for an
  /// empty grid or options that are not positive/finite, or a picture larger
  /// than max_long_side_px on its longer side.
  explicit MapImage(const OccupancyGrid& grid, const MapImageOptions& options = {});
  ~MapImage();
  MapImage(MapImage&&) noexcept;
  MapImage& operator=(MapImage&&) noexcept;
  MapImage(const MapImage&) = delete;
  MapImage& operator=(const MapImage&) = delete;

  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }
  double pixels_per_metre() const { return px_per_m_; }

  /// World point (metres) → pixel coordinates (continuous; pixel centres at
  /// .5). to_world is its inverse.
  Vec2 to_pixel(const Vec2& world) const;
  Vec2 to_world(const Vec2& pixel) const;

  /// The cairo context, in pixel coordinates, for figures that need more
  /// than the primitives below. Borrowed; valid while this image lives.
  cairo_t* context() const { return cr_.get(); }

  void draw_polyline(std::span<const Vec2> world, const Stroke& stroke);
  /// A circle of `radius_m`; `fill_alpha` > 0 also fills it with the stroke colour.
  void draw_circle(const Vec2& center, double radius_m, const Stroke& stroke,
                   double fill_alpha = 0.0);
  /// A pose as a dot with a heading tick of `length_m` (paper heading φ,
  /// from +y towards +x).
  void draw_pose(const Pose2& pose, double length_m, const Stroke& stroke);
  /// Text whose lower-left corner is at the world point, size in pixels.
  /// Text goes through fontconfig, whose caches live until exit: a test run
  /// under LeakSanitizer calls cairo_debug_reset_static_data() and FcFini()
  /// at the end (see report/test/map_image_test.cc).
  void draw_label(const Vec2& world, std::string_view text, const Rgb& colour,
                  double size_px = 14.0);

  /// Writes the image as PNG. Throws InputError (field `png`) when the file
  /// cannot be written.
  void write_png(const std::string& path) const;
  /// The PNG file's bytes (for embedding, e.g. in an HTML report).
  std::string encode_png() const;

 private:
  struct SurfaceDeleter {
    void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
  };
  struct ContextDeleter {
    void operator()(cairo_t* c) const { cairo_destroy(c); }
  };

  void set_source(const Rgb& c, double alpha) const;

  GridOrigin origin_;
  double cos_yaw_ = 1.0;
  double sin_yaw_ = 0.0;
  double grid_height_m_ = 0.0;
  double px_per_m_ = 1.0;
  int margin_px_ = 0;
  int width_px_ = 0;
  int height_px_ = 0;
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface_;
  std::unique_ptr<cairo_t, ContextDeleter> cr_;
};

}  // namespace strata
