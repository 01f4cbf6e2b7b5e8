#include "strata/report/figures.h"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "strata/core/error.h"
#include "strata/report/map_image.h"

namespace strata {
namespace {

// A qualitative palette (distinct on white).
constexpr Rgb kPalette[] = {{0.12, 0.47, 0.71}, {1.00, 0.50, 0.05}, {0.17, 0.63, 0.17},
                            {0.84, 0.15, 0.16}, {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29},
                            {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50}, {0.74, 0.74, 0.13},
                            {0.09, 0.75, 0.81}};
constexpr std::size_t kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);
Rgb palette(std::size_t i) {
  return kPalette[i % kPaletteSize];
}

struct Chart {
  std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)> surface{nullptr,
                                                                       cairo_surface_destroy};
  std::unique_ptr<cairo_t, void (*)(cairo_t*)> cr{nullptr, cairo_destroy};
  double left = 80, right = 20, top = 40, bottom = 60;
  double width = 900, height = 560;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;

  Chart(double w, double h) : width(w), height(h) {
    surface.reset(
        cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(w), static_cast<int>(h)));
    cr.reset(cairo_create(surface.get()));
    cairo_set_source_rgb(cr.get(), 1, 1, 1);
    cairo_paint(cr.get());
  }
  double px(double x) const { return left + (x - x0) / (x1 - x0) * (width - left - right); }
  double py(double y) const {
    return height - bottom - (y - y0) / (y1 - y0) * (height - top - bottom);
  }
  void colour(const Rgb& c, double a = 1.0) const {
    cairo_set_source_rgba(cr.get(), c.r, c.g, c.b, a);
  }
  void text(double x, double y, const std::string& s, double size, bool centre = false) const {
    cairo_select_font_face(cr.get(), "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                           CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr.get(), size);
    cairo_text_extents_t e;
    cairo_text_extents(cr.get(), s.c_str(), &e);
    cairo_move_to(cr.get(), centre ? x - e.width / 2 - e.x_bearing : x, y);
    cairo_show_text(cr.get(), s.c_str());
  }
  void axes(const std::string& title, const std::string& xlabel, const std::string& ylabel,
            int xticks, int yticks) const {
    cairo_t* c = cr.get();
    colour({0, 0, 0});
    cairo_set_line_width(c, 1.0);
    cairo_rectangle(c, left, top, width - left - right, height - top - bottom);
    cairo_stroke(c);
    for (int i = 0; i <= xticks; ++i) {
      const double v = x0 + (x1 - x0) * i / xticks;
      cairo_move_to(c, px(v), height - bottom);
      cairo_line_to(c, px(v), height - bottom + 5);
      cairo_stroke(c);
      text(px(v), height - bottom + 20, fmt::format("{:.4g}", v), 12, true);
    }
    for (int i = 0; i <= yticks; ++i) {
      const double v = y0 + (y1 - y0) * i / yticks;
      colour({0.88, 0.88, 0.88});
      cairo_move_to(c, left, py(v));
      cairo_line_to(c, width - right, py(v));
      cairo_stroke(c);
      colour({0, 0, 0});
      const std::string label = fmt::format("{:.4g}", v);
      cairo_text_extents_t e;
      cairo_set_font_size(c, 12);
      cairo_text_extents(c, label.c_str(), &e);
      text(left - 8 - e.x_advance, py(v) + 4, label, 12);
    }
    text(width / 2, 24, title, 16, true);
    text(width / 2, height - 18, xlabel, 13, true);
    cairo_save(c);
    cairo_translate(c, 6, height / 2);
    cairo_rotate(c, -M_PI / 2);
    text(0, 8, ylabel, 13, true);
    cairo_restore(c);
  }
  void write(const std::string& path) const {
    cairo_surface_flush(surface.get());
    if (cairo_surface_write_to_png(surface.get(), path.c_str()) != CAIRO_STATUS_SUCCESS) {
      throw InputError({path, 0, 0}, "png", "cannot write the figure");
    }
  }
};

double percentile_of(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

void write_learning_curves_png(const std::vector<LearningCurve>& curves, const std::string& title,
                               const std::string& path) {
  if (curves.empty()) throw std::invalid_argument("no learning curves to draw");
  Chart ch(960, 600);
  ch.right = 230;
  std::size_t runs = 1;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const LearningCurve& c : curves) {
    runs = std::max(runs, c.returns.size());
    for (double r : c.returns) {
      if (!std::isfinite(r)) continue;
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
  }
  if (!std::isfinite(lo)) lo = -1, hi = 0;
  if (hi - lo < 1) hi = lo + 1;
  // Round ticks: runs in tenths of a multiple of 10, rewards in steps of
  // 1, 2 or 5 times a power of ten.
  ch.x0 = 0;
  ch.x1 = 10.0 * std::ceil(static_cast<double>(std::max<std::size_t>(runs, 2)) / 10.0);
  const double span = 1.1 * (hi - lo);
  const double magnitude = std::pow(10.0, std::floor(std::log10(span / 8.0)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (span / step <= 8.0) break;
  }
  ch.y0 = step * std::floor((lo - 0.05 * (hi - lo)) / step);
  ch.y1 = step * std::ceil((hi + 0.05 * (hi - lo)) / step);
  const int y_ticks = std::max(1, static_cast<int>(std::lround((ch.y1 - ch.y0) / step)));
  ch.axes(title, "run (episode)", "total reward per run", 10, y_ticks);
  cairo_t* c = ch.cr.get();
  cairo_set_line_width(c, 1.5);
  for (std::size_t i = 0; i < curves.size(); ++i) {
    ch.colour(palette(i));
    // The palette's colours come round again after kPaletteSize legs: the
    // second round is dashed, so that no two legs look the same.
    const double dash[] = {6.0, 4.0};
    cairo_set_dash(c, dash, (i / kPaletteSize) % 2 == 1 ? 2 : 0, 0.0);
    bool started = false;
    for (std::size_t e = 0; e < curves[i].returns.size(); ++e) {
      const double r = curves[i].returns[e];
      if (!std::isfinite(r)) continue;
      const double x = ch.px(static_cast<double>(e + 1)), y = ch.py(r);
      if (!started)
        cairo_move_to(c, x, y);
      else
        cairo_line_to(c, x, y);
      started = true;
    }
    cairo_stroke(c);
    const double ly = ch.top + 18.0 * static_cast<double>(i) + 10;
    // The legend's swatch is a stroke of the curve's own colour and dash.
    cairo_set_line_width(c, 3.0);
    cairo_move_to(c, ch.width - ch.right + 8, ly - 6);
    cairo_line_to(c, ch.width - ch.right + 28, ly - 6);
    cairo_stroke(c);
    cairo_set_line_width(c, 1.5);
    cairo_set_dash(c, nullptr, 0, 0.0);
    ch.colour({0, 0, 0});
    ch.text(ch.width - ch.right + 32, ly, curves[i].label, 12);
  }
  ch.write(path);
}

void write_trajectory_png(const OccupancyGrid& grid, const TrajectoryFigure& f,
                          const std::string& path) {
  MapImage img(grid);
  cairo_t* c = img.context();
  const Rgb plan_colour{0.85, 0.1, 0.1}, robot_colour{0.1, 0.2, 0.85};
  // RL plans, dashed.
  const double dash[] = {10.0, 6.0};
  cairo_set_dash(c, dash, 2, 0);
  for (const auto& p : f.plans) img.draw_polyline(p, {plan_colour, 2.0, 0.8});
  // Persons' paths, thin solid.
  cairo_set_dash(c, nullptr, 0, 0);
  for (std::size_t i = 0; i < f.persons.size(); ++i) {
    img.draw_polyline(f.persons[i], {palette(i + 1), 1.2, 0.45});
  }
  // Executed trajectory, dotted.
  const double dots[] = {1.0, 5.0};
  cairo_set_dash(c, dots, 2, 0);
  cairo_set_line_cap(c, CAIRO_LINE_CAP_ROUND);
  img.draw_polyline(f.executed, {robot_colour, 3.0, 1.0});
  cairo_set_dash(c, nullptr, 0, 0);
  cairo_set_line_cap(c, CAIRO_LINE_CAP_BUTT);
  for (const auto& [name, p] : f.places) {
    img.draw_circle(p, 0.06, {{0.2, 0.2, 0.2}, 1.0, 1.0}, 1.0);
    img.draw_label(p + Vec2(0.08, 0.08), name, {0.2, 0.2, 0.2}, 13);
  }
  // Robot and persons at the marked time stamps, labelled with the time.
  for (std::size_t m = 0; m < f.marks.size(); ++m) {
    const MarkedPose& mk = f.marks[m];
    const std::string label = fmt::format("t={:.0f}s", mk.time_s);
    img.draw_circle(mk.robot.position(), f.robot_radius_m, {robot_colour, 2.0, 1.0}, 0.25);
    img.draw_pose(mk.robot, f.robot_radius_m, {robot_colour, 2.0, 1.0});
    img.draw_label(mk.robot.position() + Vec2(f.robot_radius_m, -f.robot_radius_m), label,
                   robot_colour, 13);
    for (std::size_t i = 0; i < mk.persons.size(); ++i) {
      if (!mk.persons[i].allFinite()) continue;  // not in the scene then
      const double r = i < f.person_radii.size() ? f.person_radii[i] : 0.25;
      img.draw_circle(mk.persons[i], r, {palette(i + 1), 2.0, 1.0}, 0.3);
      const std::string name = i < f.person_names.size() ? f.person_names[i] : "person";
      img.draw_label(mk.persons[i] + Vec2(r, r), name + " " + label, palette(i + 1), 12);
    }
  }
  if (!f.title.empty()) {
    cairo_select_font_face(c, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    cairo_set_font_size(c, 15);
    cairo_text_extents_t e;
    cairo_text_extents(c, f.title.c_str(), &e);
    cairo_set_source_rgba(c, 1, 1, 1, 0.85);
    cairo_rectangle(c, 10, 10, e.x_advance + 8, 22);
    cairo_fill(c);
    cairo_set_source_rgb(c, 0, 0, 0);
    cairo_move_to(c, 14, 26);
    cairo_show_text(c, f.title.c_str());
  }
  img.write_png(path);
}

void write_histogram_png(const std::vector<double>& values_us, const std::string& title, int bins,
                         const std::string& path) {
  if (values_us.empty() || bins < 1) throw std::invalid_argument("no values to draw");
  const double median = percentile_of(values_us, 0.5);
  const double p99 = percentile_of(values_us, 0.99);
  // Logarithmic bins: solve times span orders of magnitude (knowledge-base
  // hits take microseconds, infeasible solves milliseconds).
  const double lo =
      std::log10(std::max(*std::min_element(values_us.begin(), values_us.end()), 0.1));
  double hi = std::log10(std::max(*std::max_element(values_us.begin(), values_us.end()), 0.1));
  if (hi - lo < 1e-6) hi = lo + 1.0;
  std::vector<int> counts(static_cast<std::size_t>(bins), 0);
  for (double v : values_us) {
    const double x = std::log10(std::max(v, 0.1));
    const int b = std::clamp(static_cast<int>((x - lo) / (hi - lo) * bins), 0, bins - 1);
    ++counts[static_cast<std::size_t>(b)];
  }
  Chart ch(900, 560);
  ch.x0 = lo;
  ch.x1 = hi;
  ch.y0 = 0;
  // Whole counts per tick: the axis ends at 8 equal integer steps.
  const int y_ticks = 8;
  const int top_count = *std::max_element(counts.begin(), counts.end());
  const int step = std::max(1, static_cast<int>(std::ceil(top_count * 1.08 / y_ticks)));
  ch.y1 = static_cast<double>(step * y_ticks);
  ch.axes(title, "log10(solve time / us)", "solves", 10, y_ticks);
  cairo_t* c = ch.cr.get();
  ch.colour({0.25, 0.45, 0.75});
  for (int b = 0; b < bins; ++b) {
    const double xa = ch.px(lo + (hi - lo) * b / bins), xb = ch.px(lo + (hi - lo) * (b + 1) / bins);
    const double y = ch.py(counts[static_cast<std::size_t>(b)]);
    cairo_rectangle(c, xa + 0.5, y, std::max(xb - xa - 1.0, 0.5), ch.py(0) - y);
  }
  cairo_fill(c);
  cairo_set_line_width(c, 2.0);
  auto marker = [&](double v, const Rgb& col, const std::string& name, double dy) {
    const double x = ch.px(std::log10(std::max(v, 0.1)));
    ch.colour(col);
    cairo_move_to(c, x, ch.top);
    cairo_line_to(c, x, ch.py(0));
    cairo_stroke(c);
    // Right of the line, or left of it where the label would leave the plot.
    cairo_set_font_size(c, 12);
    cairo_text_extents_t e;
    cairo_text_extents(c, name.c_str(), &e);
    const double tx = x + 4 + e.x_advance <= ch.width - ch.right ? x + 4 : x - 4 - e.x_advance;
    ch.text(tx, ch.top + dy, name, 12);
  };
  marker(median, {0.85, 0.1, 0.1}, fmt::format("median {:.1f} us", median), 16);
  marker(p99, {0.1, 0.6, 0.1}, fmt::format("p99 {:.1f} us", p99), 32);
  ch.colour({0, 0, 0});
  ch.text(ch.width - ch.right - 200, ch.top + 50, fmt::format("{} solves", values_us.size()), 12);
  ch.write(path);
}

}  // namespace strata
