#include "strata/report/map_image.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "strata/core/error.h"

namespace strata {
namespace {

std::uint32_t pack(const Rgb& c) {
  auto ch = [](double v) {
    return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  };
  return (ch(c.r) << 16) | (ch(c.g) << 8) | ch(c.b);
}

double choose_scale(const OccupancyGrid& grid, const MapImageOptions& o) {
  const int long_side = std::max(grid.width(), grid.height());
  if (o.pixels_per_cell > 0.0) return o.pixels_per_cell;
  if (long_side > o.max_long_side_px) return static_cast<double>(o.max_long_side_px) / long_side;
  return std::max(1.0, std::ceil(static_cast<double>(o.min_long_side_px) / long_side));
}

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

MapImage::MapImage(const OccupancyGrid& grid, const MapImageOptions& options)
    : origin_(grid.origin()),
      cos_yaw_(std::cos(grid.origin().yaw)),
      sin_yaw_(std::sin(grid.origin().yaw)),
      grid_height_m_(grid.height_m()),
      margin_px_(options.margin_px) {
  if (grid.size() == 0) throw std::invalid_argument("MapImage: the grid is empty");
  if (!(options.pixels_per_cell >= 0.0) || !std::isfinite(options.pixels_per_cell) ||
      options.min_long_side_px < 1 || options.max_long_side_px < 1 || options.margin_px < 0) {
    throw std::invalid_argument("MapImage: options must be positive and finite");
  }
  const double scale = choose_scale(grid, options);
  px_per_m_ = scale / grid.resolution();
  const double long_px = scale * std::max(grid.width(), grid.height());
  if (long_px > options.max_long_side_px) {
    throw std::invalid_argument("MapImage: " + std::to_string(long_px) +
                                " pixels on the longer side is above max_long_side_px " +
                                std::to_string(options.max_long_side_px));
  }
  width_px_ = static_cast<int>(std::ceil(scale * grid.width())) + 2 * margin_px_;
  height_px_ = static_cast<int>(std::ceil(scale * grid.height())) + 2 * margin_px_;
  surface_.reset(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_px_, height_px_));
  cr_.reset(cairo_create(surface_.get()));
  if (cairo_status(cr_.get()) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(std::string("MapImage: cairo: ") +
                             cairo_status_to_string(cairo_status(cr_.get())));
  }
  set_source(options.background, 1.0);
  cairo_paint(cr_.get());

  // The grid at one pixel per cell, image row 0 = the grid's top row, then
  // scaled onto the picture: nearest-neighbour keeps cell edges sharp.
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> cells(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, grid.width(), grid.height()));
  cairo_surface_flush(cells.get());
  unsigned char* data = cairo_image_surface_get_data(cells.get());
  const int stride = cairo_image_surface_get_stride(cells.get());
  const std::uint32_t colour[3] = {pack(options.free), pack(options.occupied),
                                   pack(options.unknown)};
  for (int row = 0; row < grid.height(); ++row) {
    auto* px = reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(row) * stride);
    const int iy = grid.height() - 1 - row;
    for (int ix = 0; ix < grid.width(); ++ix) {
      px[ix] = colour[static_cast<int>(grid.at(ix, iy))];
    }
  }
  cairo_surface_mark_dirty(cells.get());
  cairo_save(cr_.get());
  cairo_translate(cr_.get(), margin_px_, margin_px_);
  cairo_scale(cr_.get(), scale, scale);
  cairo_set_source_surface(cr_.get(), cells.get(), 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr_.get()),
                           scale >= 1.0 ? CAIRO_FILTER_NEAREST : CAIRO_FILTER_GOOD);
  cairo_rectangle(cr_.get(), 0, 0, grid.width(), grid.height());
  cairo_fill(cr_.get());
  cairo_restore(cr_.get());
}

MapImage::~MapImage() = default;
MapImage::MapImage(MapImage&&) noexcept = default;
MapImage& MapImage::operator=(MapImage&&) noexcept = default;

Vec2 MapImage::to_pixel(const Vec2& world) const {
  const double dx = world.x() - origin_.x, dy = world.y() - origin_.y;
  const double lx = cos_yaw_ * dx + sin_yaw_ * dy;
  const double ly = -sin_yaw_ * dx + cos_yaw_ * dy;
  return {margin_px_ + lx * px_per_m_, margin_px_ + (grid_height_m_ - ly) * px_per_m_};
}

Vec2 MapImage::to_world(const Vec2& pixel) const {
  const double lx = (pixel.x() - margin_px_) / px_per_m_;
  const double ly = grid_height_m_ - (pixel.y() - margin_px_) / px_per_m_;
  return {origin_.x + cos_yaw_ * lx - sin_yaw_ * ly, origin_.y + sin_yaw_ * lx + cos_yaw_ * ly};
}

void MapImage::set_source(const Rgb& c, double alpha) const {
  cairo_set_source_rgba(cr_.get(), c.r, c.g, c.b, alpha);
}

void MapImage::draw_polyline(std::span<const Vec2> world, const Stroke& stroke) {
  if (world.size() < 2) return;
  cairo_t* cr = cr_.get();
  cairo_new_path(cr);
  // A non-finite point (a person away from the scene) breaks the line.
  bool pen_down = false;
  for (const Vec2& p : world) {
    if (!p.allFinite()) {
      pen_down = false;
      continue;
    }
    const Vec2 q = to_pixel(p);
    if (pen_down) {
      cairo_line_to(cr, q.x(), q.y());
    } else {
      cairo_move_to(cr, q.x(), q.y());
      pen_down = true;
    }
  }
  set_source(stroke.colour, stroke.alpha);
  cairo_set_line_width(cr, stroke.width_px);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_stroke(cr);
}

void MapImage::draw_circle(const Vec2& center, double radius_m, const Stroke& stroke,
                           double fill_alpha) {
  cairo_t* cr = cr_.get();
  const Vec2 c = to_pixel(center);
  cairo_new_path(cr);
  cairo_arc(cr, c.x(), c.y(), std::max(0.0, radius_m) * px_per_m_, 0.0, 2.0 * std::numbers::pi);
  if (fill_alpha > 0.0) {
    set_source(stroke.colour, fill_alpha);
    cairo_fill_preserve(cr);
  }
  set_source(stroke.colour, stroke.alpha);
  cairo_set_line_width(cr, stroke.width_px);
  cairo_stroke(cr);
}

void MapImage::draw_pose(const Pose2& pose, double length_m, const Stroke& stroke) {
  const Vec2 p = pose.position();
  const Vec2 tip = p + length_m * Vec2(std::sin(pose.phi), std::cos(pose.phi));
  const Vec2 seg[2] = {p, tip};
  draw_polyline(seg, stroke);
  cairo_t* cr = cr_.get();
  const Vec2 c = to_pixel(p);
  cairo_new_path(cr);
  cairo_arc(cr, c.x(), c.y(), 1.5 * stroke.width_px, 0.0, 2.0 * std::numbers::pi);
  set_source(stroke.colour, stroke.alpha);
  cairo_fill(cr);
}

void MapImage::draw_label(const Vec2& world, std::string_view text, const Rgb& colour,
                          double size_px) {
  cairo_t* cr = cr_.get();
  const Vec2 p = to_pixel(world);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size_px);
  set_source(colour, 1.0);
  cairo_move_to(cr, p.x(), p.y());
  cairo_show_text(cr, std::string(text).c_str());
  cairo_new_path(cr);
}

void MapImage::write_png(const std::string& path) const {
  cairo_surface_flush(surface_.get());
  const cairo_status_t st = cairo_surface_write_to_png(surface_.get(), path.c_str());
  if (st != CAIRO_STATUS_SUCCESS) {
    throw InputError({path}, "png", std::string("cannot write: ") + cairo_status_to_string(st));
  }
}

std::string MapImage::encode_png() const {
  cairo_surface_flush(surface_.get());
  std::string out;
  const cairo_status_t st =
      cairo_surface_write_to_png_stream(surface_.get(), append_to_string, &out);
  if (st != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(std::string("MapImage: PNG encoding failed: ") +
                             cairo_status_to_string(st));
  }
  return out;
}

}  // namespace strata
