#include "strata/report/flow_map_figure.h"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "strata/core/error.h"

namespace strata {

void write_flow_map_png(const FlowMap& map, const std::string& title, const std::string& path) {
  if (map.empty()) throw std::invalid_argument("no flow map to draw");
  const double cell = map.cell_m();
  // 48 px per cell keeps an arrow per direction legible; the figure is
  // capped at 1600 px so that a large map still opens in a browser.
  const double scale =
      std::clamp(1400.0 / (std::max(map.cols(), map.rows()) * cell), 8.0, 48.0 / cell);
  const double margin = 40.0, top = 50.0, legend = 60.0;
  // At least as wide as the legend's lines.
  const double w = std::max(map.cols() * cell * scale + 2 * margin, 760.0);
  const double h = map.rows() * cell * scale + top + margin + legend;
  std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(w), static_cast<int>(h)),
      cairo_surface_destroy);
  std::unique_ptr<cairo_t, void (*)(cairo_t*)> owner(cairo_create(surface.get()), cairo_destroy);
  cairo_t* c = owner.get();
  cairo_set_source_rgb(c, 1, 1, 1);
  cairo_paint(c);
  const double x0 = map.first_col() * cell, y0 = map.first_row() * cell;
  auto px = [&](double x) { return margin + (x - x0) * scale; };
  auto py = [&](double y) { return top + (map.rows() * cell - (y - y0)) * scale; };

  double most = 0.0;
  for (int r = 0; r < map.rows(); ++r) {
    for (int q = 0; q < map.cols(); ++q) {
      most =
          std::max(most, map.intensity(map.cell_centre(map.first_col() + q, map.first_row() + r)));
    }
  }
  // Intensity as shade: white (never walked) to dark blue (the busiest cell).
  for (int r = 0; r < map.rows(); ++r) {
    for (int q = 0; q < map.cols(); ++q) {
      const Vec2 centre = map.cell_centre(map.first_col() + q, map.first_row() + r);
      const double s = most > 0.0 ? std::sqrt(map.intensity(centre) / most) : 0.0;
      cairo_set_source_rgb(c, 1.0 - 0.75 * s, 1.0 - 0.6 * s, 1.0 - 0.25 * s);
      cairo_rectangle(c, px(centre.x() - 0.5 * cell), py(centre.y() + 0.5 * cell), cell * scale,
                      cell * scale);
      cairo_fill(c);
    }
  }
  // An arrow per dominant direction, from the cell's centre; 1.5 m/s reaches
  // the cell's border (a brisk walk).
  cairo_set_line_cap(c, CAIRO_LINE_CAP_ROUND);
  for (int r = 0; r < map.rows(); ++r) {
    for (int q = 0; q < map.cols(); ++q) {
      const Vec2 centre = map.cell_centre(map.first_col() + q, map.first_row() + r);
      if (map.count(centre) <= 0.0) continue;
      for (const FlowDirection& d : map.dominant(centre, 0.15)) {
        const double len = 0.5 * cell * std::min(d.speed_m_s / 1.5, 1.2);
        const Vec2 tip = centre + len * Vec2(std::cos(d.direction_rad), std::sin(d.direction_rad));
        cairo_set_source_rgb(c, 0.8, 0.2, 0.1);
        cairo_set_line_width(c, 1.0 + 3.0 * d.share);
        cairo_move_to(c, px(centre.x()), py(centre.y()));
        cairo_line_to(c, px(tip.x()), py(tip.y()));
        cairo_stroke(c);
        const double a = std::atan2(-(py(tip.y()) - py(centre.y())), px(tip.x()) - px(centre.x()));
        const double head = std::max(3.0, 0.12 * cell * scale);
        for (const double side : {2.6, -2.6}) {
          cairo_move_to(c, px(tip.x()), py(tip.y()));
          cairo_line_to(c, px(tip.x()) + head * std::cos(a + side),
                        py(tip.y()) - head * std::sin(a + side));
        }
        cairo_stroke(c);
      }
    }
  }
  cairo_set_source_rgb(c, 0, 0, 0);
  cairo_set_line_width(c, 1.0);
  cairo_rectangle(c, margin, top, map.cols() * cell * scale, map.rows() * cell * scale);
  cairo_stroke(c);
  cairo_select_font_face(c, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(c, 16);
  cairo_move_to(c, margin, 30);
  cairo_show_text(c, title.c_str());
  cairo_set_font_size(c, 11);
  const std::string note = fmt::format(
      "cells of {:.2g} m from x = {:.1f}, y = {:.1f} m; shade: mean density of persons "
      "(darkest {:.3f} persons/m^2)",
      cell, x0, y0, most);
  cairo_move_to(c, margin, h - legend + 22);
  cairo_show_text(c, note.c_str());
  cairo_move_to(c, margin, h - legend + 40);
  cairo_show_text(c,
                  "arrows: dominant directions (>= 15 % of the cell's walkers), length = mean "
                  "speed (1.5 m/s to the border), width = share");
  cairo_surface_flush(surface.get());
  if (cairo_surface_write_to_png(surface.get(), path.c_str()) != CAIRO_STATUS_SUCCESS) {
    throw InputError({path, 0, 0}, "png", "cannot write the figure");
  }
}

}  // namespace strata
