#pragma once
/// @file
/// A map of dynamics learned from observed persons (SPEC §6: "people walk in
/// lanes, and the robot learns them"), after CLiFF-map (Kucner et al. 2017).
///
/// What is built: per square cell a direction histogram with per-bin speeds,
/// not CLiFF's semi-wrapped Gaussian mixture. Every cell keeps, per direction
/// bin, sufficient statistics that add: the number of walking observations,
/// the sums of their speeds and squared speeds and the sums of the cosines
/// and sines of their directions; per cell also the person-seconds observed
/// there. A bin's mean direction (the direction of its resultant), mean speed,
/// speed spread and concentration (mean resultant length) follow from them,
/// as a mixture's components would; two maps merge by adding their sums, so
/// stores written concurrently combine exactly.
///
/// Queries pool the four cells around a point bilinearly (the sums are
/// interpolated, so a query is again a histogram), which keeps the
/// flow-guided forecast from jumping at cell borders.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "strata/core/geometry.h"

namespace strata {

/// One direction of motion at a point: a bin's statistics.
struct FlowDirection {
  double direction_rad = 0.0;  ///< mean direction (atan2 of the sine and cosine sums)
  double speed_m_s = 0.0;      ///< mean speed
  double speed_sd_m_s = 0.0;   ///< speed standard deviation
  double concentration = 0.0;  ///< mean resultant length in [0, 1]
  double share = 0.0;          ///< of the walking observations at the point
  double count = 0.0;          ///< (bilinearly pooled) observations
};

/// What the flow-guided forecast reads: the map's direction that agrees with
/// a heading, and how much evidence there is for it.
struct FlowGuide {
  Vec2 direction = Vec2::Zero();  ///< unit vector; zero when there is no evidence
  double evidence = 0.0;          ///< observations behind it, weighted by agreement
  double speed_m_s = 0.0;         ///< their mean speed
};

class FlowMap {
 public:
  /// Direction bins: 8 of 45°. A person's heading wanders by some ±20° over
  /// a few strides, so 45° bins hold one lane's direction in one or two bins
  /// and keep opposite and crossing lanes apart.
  static constexpr int kBins = 8;
  /// Cell size, m. A walking lane is about one person wide (shoulder width
  /// 0.5 m plus the gait's sway and clearance, ~0.75 m: Fruin 1971) and a
  /// person at 1.3 m/s crosses a 1 m cell in under a second (two 0.4 s
  /// frames), so each pass leaves a couple of observations in the cells it
  /// crosses while two lanes side by side still fall into different cells.
  static constexpr double kDefaultCellM = 1.0;
  /// Slower than this a step is counted in the cell's person-seconds but has
  /// no direction (at 0.2 m/s a 0.4 s frame moves 8 cm, above the few
  /// centimetres of annotation or tracking noise).
  static constexpr double kWalkingSpeedM_s = 0.2;

  struct Bin {
    double count = 0.0;
    double speed_sum = 0.0;
    double speed_sq_sum = 0.0;
    double cos_sum = 0.0;
    double sin_sum = 0.0;
  };
  struct Cell {
    double person_s = 0.0;  ///< person-seconds observed in the cell (walking or not)
    std::array<Bin, kBins> bins{};
  };

  /// Throws std::invalid_argument unless cell_m is positive and finite.
  explicit FlowMap(double cell_m = kDefaultCellM);

  /// One step of a track: the person at `position` moving at `velocity`,
  /// standing for dt_s of observation. Non-finite input, dt_s ≤ 0 or a
  /// position that would grow the map beyond 10⁶ cells is ignored (returns
  /// false).
  bool observe(const Vec2& position, const Vec2& velocity, double dt_s);
  /// Adds to the time the map has been observing (the denominator of
  /// intensity()); the caller knows when its sensors looked.
  void add_observed_time(double seconds);

  /// Adds `other`'s sums to this map's. Throws std::invalid_argument when the
  /// cell sizes differ.
  void merge(const FlowMap& other);

  /// The directions at `p` with at least `min_share` of the walking
  /// observations there, most observed first.
  std::vector<FlowDirection> dominant(const Vec2& p, double min_share = 0.1) const;
  /// The map's direction at `p` that agrees with `heading` (unit vector):
  /// bins weighted by their observations times the squared mean cosine of
  /// their directions to the heading (bins 90° or more away count nothing).
  FlowGuide guide(const Vec2& p, const Vec2& heading) const;

  /// Mean density of persons in the cell containing `p`, persons/m²:
  /// person-seconds observed there per m² per second of observation
  /// (0 before any observed time). How often persons walk there.
  double intensity(const Vec2& p) const;
  /// Walking observations in the cell containing `p` (its bins' counts).
  double count(const Vec2& p) const;

  double cell_m() const { return cell_m_; }
  double observed_s() const { return observed_s_; }
  bool empty() const { return cells_.empty(); }
  /// The cells' index range (cell (i, j) covers [i·cell_m, (i+1)·cell_m) in x).
  int first_col() const { return ix0_; }
  int first_row() const { return iy0_; }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  const Cell& cell(int col, int row) const;  ///< precondition: inside the range
  Vec2 cell_centre(int col, int row) const;

  /// Little-endian bytes: magic, version, bins, cell size, observed time,
  /// index range, then every cell's sums.
  std::vector<std::uint8_t> serialise() const;
  /// Throws InputError (`source: flow map: what is wrong`) on bytes that are
  /// truncated, of another version or bin count, or hold sums that no
  /// observations can give (negative counts, non-finite values, a resultant
  /// longer than its count).
  static FlowMap deserialise(const std::vector<std::uint8_t>& bytes, const std::string& source);

  friend bool operator==(const FlowMap& a, const FlowMap& b);

 private:
  // Grows the index range so that (ix, iy) is inside; returns its cell.
  Cell& at(int ix, int iy);
  const Cell* find(int ix, int iy) const;
  // The bilinear pooled histogram at p.
  std::array<Bin, kBins> pooled(const Vec2& p) const;

  double cell_m_;
  double observed_s_ = 0.0;
  int ix0_ = 0, iy0_ = 0, cols_ = 0, rows_ = 0;
  std::vector<Cell> cells_;  ///< row-major, cols_ × rows_
};

}  // namespace strata
