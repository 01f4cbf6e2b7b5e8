#include "strata/cli/plan_figure.h"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "strata/core/error.h"

namespace strata::cli {
namespace {

struct Rgb {
  double r, g, b;
};
constexpr Rgb kColours[] = {{0.84, 0.15, 0.16}, {0.12, 0.47, 0.71}, {0.17, 0.63, 0.17}};

void text(cairo_t* c, double x, double y, const std::string& s, double size, bool centre) {
  cairo_select_font_face(c, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(c, size);
  cairo_text_extents_t e;
  cairo_text_extents(c, s.c_str(), &e);
  cairo_move_to(c, centre ? x - e.width / 2 - e.x_bearing : x, y);
  cairo_show_text(c, s.c_str());
}

}  // namespace

void write_fig4_png(const std::vector<SeedCurves>& curves, double optimal_return,
                    const std::string& title, const std::string& path) {
  if (curves.empty()) throw std::invalid_argument("no curves to draw");
  constexpr double kW = 960, kH = 600, kLeft = 80, kRight = 240, kTop = 40, kBottom = 60;
  // Per curve and run: mean, lowest and highest over the seeds.
  struct Band {
    std::vector<double> mean, lo, hi;
  };
  std::vector<Band> bands;
  std::size_t runs = 1;
  double y_lo = std::min(optimal_return, 0.0), y_hi = 0.0;
  for (const SeedCurves& sc : curves) {
    if (sc.returns.empty()) throw std::invalid_argument("a curve without seeds");
    std::size_t n = sc.returns.front().size();
    for (const auto& r : sc.returns) n = std::min(n, r.size());
    Band b;
    for (std::size_t e = 0; e < n; ++e) {
      double sum = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const auto& r : sc.returns) {
        sum += r[e];
        lo = std::min(lo, r[e]);
        hi = std::max(hi, r[e]);
      }
      b.mean.push_back(sum / static_cast<double>(sc.returns.size()));
      b.lo.push_back(lo);
      b.hi.push_back(hi);
      y_lo = std::min(y_lo, lo);
      y_hi = std::max(y_hi, hi);
    }
    runs = std::max(runs, n);
    bands.push_back(std::move(b));
  }
  const double span = std::max(1.0, 1.05 * (y_hi - y_lo));
  const double mag = std::pow(10.0, std::floor(std::log10(span / 8.0)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (span / step <= 8.0) break;
  }
  const double y0 = step * std::floor(y_lo / step), y1 = step * std::ceil((y_hi + 1e-9) / step);
  const double x0 = 0, x1 = 10.0 * std::ceil(static_cast<double>(runs) / 10.0);
  auto px = [&](double x) { return kLeft + (x - x0) / (x1 - x0) * (kW - kLeft - kRight); };
  auto py = [&](double y) { return kH - kBottom - (y - y0) / (y1 - y0) * (kH - kTop - kBottom); };

  std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(kW), static_cast<int>(kH)),
      cairo_surface_destroy);
  std::unique_ptr<cairo_t, void (*)(cairo_t*)> cr(cairo_create(surface.get()), cairo_destroy);
  cairo_t* c = cr.get();
  cairo_set_source_rgb(c, 1, 1, 1);
  cairo_paint(c);
  cairo_set_line_width(c, 1.0);
  const int y_ticks = std::max(1, static_cast<int>(std::lround((y1 - y0) / step)));
  for (int i = 0; i <= y_ticks; ++i) {
    const double v = y0 + (y1 - y0) * i / y_ticks;
    cairo_set_source_rgb(c, 0.88, 0.88, 0.88);
    cairo_move_to(c, kLeft, py(v));
    cairo_line_to(c, kW - kRight, py(v));
    cairo_stroke(c);
    cairo_set_source_rgb(c, 0, 0, 0);
    text(c, kLeft - 50, py(v) + 4, fmt::format("{:.4g}", v), 12, false);
  }
  for (int i = 0; i <= 10; ++i) {
    const double v = x0 + (x1 - x0) * i / 10;
    cairo_move_to(c, px(v), kH - kBottom);
    cairo_line_to(c, px(v), kH - kBottom + 5);
    cairo_stroke(c);
    text(c, px(v), kH - kBottom + 20, fmt::format("{:.4g}", v), 12, true);
  }
  cairo_rectangle(c, kLeft, kTop, kW - kLeft - kRight, kH - kTop - kBottom);
  cairo_stroke(c);
  text(c, (kW - kRight + kLeft) / 2, 24, title, 15, true);
  text(c, (kW - kRight + kLeft) / 2, kH - 18, "run (episode)", 13, true);
  cairo_save(c);
  cairo_translate(c, 16, kH / 2);
  cairo_rotate(c, -std::numbers::pi / 2);
  text(c, 0, 0, "total reward per run", 13, true);
  cairo_restore(c);

  cairo_rectangle(c, kLeft, kTop, kW - kLeft - kRight, kH - kTop - kBottom);
  cairo_clip(c);
  for (std::size_t i = 0; i < bands.size(); ++i) {
    const Rgb col = kColours[i % 3];
    const Band& b = bands[i];
    // The spread: lowest to highest seed, translucent.
    cairo_set_source_rgba(c, col.r, col.g, col.b, 0.18);
    for (std::size_t e = 0; e < b.hi.size(); ++e) {
      const double x = px(static_cast<double>(e + 1));
      if (e == 0)
        cairo_move_to(c, x, py(b.hi[e]));
      else
        cairo_line_to(c, x, py(b.hi[e]));
    }
    for (std::size_t e = b.lo.size(); e-- > 0;) cairo_line_to(c, px(double(e + 1)), py(b.lo[e]));
    cairo_close_path(c);
    cairo_fill(c);
    cairo_set_source_rgb(c, col.r, col.g, col.b);
    cairo_set_line_width(c, 2.0);
    for (std::size_t e = 0; e < b.mean.size(); ++e) {
      const double x = px(static_cast<double>(e + 1));
      if (e == 0)
        cairo_move_to(c, x, py(b.mean[e]));
      else
        cairo_line_to(c, x, py(b.mean[e]));
    }
    cairo_stroke(c);
  }
  const double dash[] = {6.0, 4.0};
  cairo_set_dash(c, dash, 2, 0);
  cairo_set_source_rgb(c, 0.2, 0.2, 0.2);
  cairo_set_line_width(c, 1.2);
  cairo_move_to(c, kLeft, py(optimal_return));
  cairo_line_to(c, kW - kRight, py(optimal_return));
  cairo_stroke(c);
  cairo_set_dash(c, nullptr, 0, 0);
  cairo_reset_clip(c);

  for (std::size_t i = 0; i <= curves.size(); ++i) {
    const double ly = kTop + 22.0 * static_cast<double>(i) + 10;
    if (i < curves.size()) {
      const Rgb col = kColours[i % 3];
      cairo_set_source_rgb(c, col.r, col.g, col.b);
      cairo_set_line_width(c, 3.0);
    } else {
      cairo_set_source_rgb(c, 0.2, 0.2, 0.2);
      cairo_set_line_width(c, 1.2);
      cairo_set_dash(c, dash, 2, 0);
    }
    cairo_move_to(c, kW - kRight + 10, ly - 5);
    cairo_line_to(c, kW - kRight + 32, ly - 5);
    cairo_stroke(c);
    cairo_set_dash(c, nullptr, 0, 0);
    cairo_set_source_rgb(c, 0, 0, 0);
    text(c, kW - kRight + 38, ly,
         i < curves.size() ? curves[i].label : fmt::format("optimum ({:.4g})", optimal_return), 12,
         false);
  }
  text(c, kW - kRight + 10, kTop + 22.0 * static_cast<double>(curves.size() + 1) + 14,
       "mean over seeds; band: lowest", 11, false);
  text(c, kW - kRight + 10, kTop + 22.0 * static_cast<double>(curves.size() + 1) + 28,
       "to highest seed", 11, false);
  cairo_surface_flush(surface.get());
  if (cairo_surface_write_to_png(surface.get(), path.c_str()) != CAIRO_STATUS_SUCCESS) {
    throw InputError({path, 0, 0}, "--figure", "cannot write the figure");
  }
}

}  // namespace strata::cli
