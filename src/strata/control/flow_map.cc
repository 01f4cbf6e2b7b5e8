#include "strata/control/flow_map.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "strata/core/error.h"
#include "strata/core/little_endian.h"

namespace strata {
namespace {

constexpr std::uint32_t kMagic = 0x504D4C46;  // "FLMP"
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 4 * 3 + 8 * 2 + 4 * 4;
constexpr std::size_t kCellDoubles = 1 + 5 * FlowMap::kBins;
// A map of a building floor at 1 m cells: 10⁶ cells is a square kilometre.
constexpr std::uint64_t kMaxCells = 1'000'000;

int bin_of(double angle_rad) {
  const double u = angle_rad / (2.0 * std::numbers::pi) * FlowMap::kBins;
  // Bin 0 is centred on +x.
  int b = static_cast<int>(std::floor(u + 0.5));
  b %= FlowMap::kBins;
  return b < 0 ? b + FlowMap::kBins : b;
}

void add_bin(FlowMap::Bin& into, const FlowMap::Bin& b, double w) {
  into.count += w * b.count;
  into.speed_sum += w * b.speed_sum;
  into.speed_sq_sum += w * b.speed_sq_sum;
  into.cos_sum += w * b.cos_sum;
  into.sin_sum += w * b.sin_sum;
}

}  // namespace

FlowMap::FlowMap(double cell_m) : cell_m_(cell_m) {
  if (!(cell_m > 0.0) || !std::isfinite(cell_m)) {
    throw std::invalid_argument("flow map cell size must be positive");
  }
}

FlowMap::Cell& FlowMap::at(int ix, int iy) {
  if (cols_ == 0) {
    ix0_ = ix;
    iy0_ = iy;
    cols_ = rows_ = 1;
    cells_.assign(1, Cell{});
    return cells_[0];
  }
  if (ix < ix0_ || iy < iy0_ || ix >= ix0_ + cols_ || iy >= iy0_ + rows_) {
    const int nx0 = std::min(ix0_, ix), ny0 = std::min(iy0_, iy);
    const int nx1 = std::max(ix0_ + cols_, ix + 1), ny1 = std::max(iy0_ + rows_, iy + 1);
    std::vector<Cell> grown(static_cast<std::size_t>(nx1 - nx0) *
                            static_cast<std::size_t>(ny1 - ny0));
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < cols_; ++c) {
        grown[static_cast<std::size_t>(r + iy0_ - ny0) * static_cast<std::size_t>(nx1 - nx0) +
              static_cast<std::size_t>(c + ix0_ - nx0)] =
            cells_[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) +
                   static_cast<std::size_t>(c)];
      }
    }
    cells_ = std::move(grown);
    ix0_ = nx0;
    iy0_ = ny0;
    cols_ = nx1 - nx0;
    rows_ = ny1 - ny0;
  }
  return cells_[static_cast<std::size_t>(iy - iy0_) * static_cast<std::size_t>(cols_) +
                static_cast<std::size_t>(ix - ix0_)];
}

const FlowMap::Cell* FlowMap::find(int ix, int iy) const {
  if (ix < ix0_ || iy < iy0_ || ix >= ix0_ + cols_ || iy >= iy0_ + rows_) return nullptr;
  return &cells_[static_cast<std::size_t>(iy - iy0_) * static_cast<std::size_t>(cols_) +
                 static_cast<std::size_t>(ix - ix0_)];
}

const FlowMap::Cell& FlowMap::cell(int col, int row) const {
  return *find(col, row);
}

Vec2 FlowMap::cell_centre(int col, int row) const {
  return {(col + 0.5) * cell_m_, (row + 0.5) * cell_m_};
}

bool FlowMap::observe(const Vec2& position, const Vec2& velocity, double dt_s) {
  if (!position.allFinite() || !velocity.allFinite() || !(dt_s > 0.0) || !std::isfinite(dt_s)) {
    return false;
  }
  const double fx = std::floor(position.x() / cell_m_), fy = std::floor(position.y() / cell_m_);
  // Beyond ±2³⁰ cells no map is meant (and the index would overflow).
  if (std::abs(fx) > 1e9 || std::abs(fy) > 1e9) return false;
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  if (cols_ > 0) {
    // A map grows to the bounding box of what it saw; an outlier kilometres
    // away must not make it gigabytes.
    const std::int64_t w = std::max(ix0_ + cols_, ix + 1) - std::min(ix0_, ix);
    const std::int64_t h = std::max(iy0_ + rows_, iy + 1) - std::min(iy0_, iy);
    if (static_cast<std::uint64_t>(w * h) > kMaxCells) return false;
  }
  Cell& c = at(ix, iy);
  c.person_s += dt_s;
  const double speed = velocity.norm();
  if (speed < kWalkingSpeedM_s) return true;
  Bin& b = c.bins[static_cast<std::size_t>(bin_of(std::atan2(velocity.y(), velocity.x())))];
  b.count += 1.0;
  b.speed_sum += speed;
  b.speed_sq_sum += speed * speed;
  b.cos_sum += velocity.x() / speed;
  b.sin_sum += velocity.y() / speed;
  return true;
}

void FlowMap::add_observed_time(double seconds) {
  if (seconds > 0.0 && std::isfinite(seconds)) observed_s_ += seconds;
}

void FlowMap::merge(const FlowMap& other) {
  if (other.cell_m_ != cell_m_) {
    throw std::invalid_argument("flow maps of different cell sizes do not merge");
  }
  observed_s_ += other.observed_s_;
  if (other.cols_ == 0) return;
  // Grow once to the union of both ranges, then add cell by cell.
  at(other.ix0_, other.iy0_);
  at(other.ix0_ + other.cols_ - 1, other.iy0_ + other.rows_ - 1);
  for (int r = 0; r < other.rows_; ++r) {
    for (int c = 0; c < other.cols_; ++c) {
      const Cell& from = other.cell(other.ix0_ + c, other.iy0_ + r);
      Cell& into = at(other.ix0_ + c, other.iy0_ + r);
      into.person_s += from.person_s;
      for (int b = 0; b < kBins; ++b) {
        add_bin(into.bins[static_cast<std::size_t>(b)], from.bins[static_cast<std::size_t>(b)],
                1.0);
      }
    }
  }
}

std::array<FlowMap::Bin, FlowMap::kBins> FlowMap::pooled(const Vec2& p) const {
  std::array<Bin, kBins> out{};
  if (cols_ == 0) return out;
  const double u = p.x() / cell_m_ - 0.5, v = p.y() / cell_m_ - 0.5;
  const double fu = std::floor(u), fv = std::floor(v);
  if (!(std::abs(fu) < 1e9) || !(std::abs(fv) < 1e9)) return out;
  const int i0 = static_cast<int>(fu), j0 = static_cast<int>(fv);
  const double ax = u - fu, ay = v - fv;
  const double w[4] = {(1 - ax) * (1 - ay), ax * (1 - ay), (1 - ax) * ay, ax * ay};
  for (int k = 0; k < 4; ++k) {
    if (w[k] <= 0.0) continue;
    const Cell* c = find(i0 + (k & 1), j0 + (k >> 1));
    if (c == nullptr) continue;
    for (std::size_t b = 0; b < kBins; ++b) add_bin(out[b], c->bins[b], w[k]);
  }
  return out;
}

std::vector<FlowDirection> FlowMap::dominant(const Vec2& p, double min_share) const {
  const std::array<Bin, kBins> h = pooled(p);
  double total = 0.0;
  for (const Bin& b : h) total += b.count;
  std::vector<FlowDirection> out;
  if (total <= 0.0) return out;
  for (const Bin& b : h) {
    if (b.count <= 0.0 || b.count < min_share * total) continue;
    FlowDirection d;
    d.count = b.count;
    d.share = b.count / total;
    d.direction_rad = std::atan2(b.sin_sum, b.cos_sum);
    d.speed_m_s = b.speed_sum / b.count;
    d.speed_sd_m_s = std::sqrt(std::max(0.0, b.speed_sq_sum / b.count - d.speed_m_s * d.speed_m_s));
    d.concentration = std::min(1.0, std::hypot(b.cos_sum, b.sin_sum) / b.count);
    out.push_back(d);
  }
  std::stable_sort(out.begin(), out.end(), [](const FlowDirection& a, const FlowDirection& b) {
    return a.count > b.count;
  });
  return out;
}

FlowGuide FlowMap::guide(const Vec2& p, const Vec2& heading) const {
  FlowGuide g;
  const std::array<Bin, kBins> h = pooled(p);
  Vec2 m = Vec2::Zero();
  double speed = 0.0;
  for (const Bin& b : h) {
    if (b.count <= 0.0) continue;
    // Sum over the bin's observations of cos(direction − heading), per observation.
    const double mean_cos = (b.cos_sum * heading.x() + b.sin_sum * heading.y()) / b.count;
    if (mean_cos <= 0.0) continue;
    const double k = mean_cos * mean_cos;
    m += k * Vec2(b.cos_sum, b.sin_sum);
    g.evidence += k * b.count;
    speed += k * b.speed_sum;
  }
  const double len = m.norm();
  if (g.evidence <= 0.0 || len <= 1e-12) return FlowGuide{};
  g.direction = m / len;
  g.speed_m_s = speed / g.evidence;
  return g;
}

double FlowMap::intensity(const Vec2& p) const {
  if (!(observed_s_ > 0.0)) return 0.0;
  const Cell* c = find(static_cast<int>(std::floor(p.x() / cell_m_)),
                       static_cast<int>(std::floor(p.y() / cell_m_)));
  return c == nullptr ? 0.0 : c->person_s / (cell_m_ * cell_m_ * observed_s_);
}

double FlowMap::count(const Vec2& p) const {
  const Cell* c = find(static_cast<int>(std::floor(p.x() / cell_m_)),
                       static_cast<int>(std::floor(p.y() / cell_m_)));
  double n = 0.0;
  if (c != nullptr) {
    for (const Bin& b : c->bins) n += b.count;
  }
  return n;
}

std::vector<std::uint8_t> FlowMap::serialise() const {
  std::vector<std::uint8_t> out;
  out.reserve(kHeaderBytes + cells_.size() * kCellDoubles * 8);
  put_u32_le(out, kMagic);
  put_u32_le(out, kVersion);
  put_u32_le(out, kBins);
  put_f64_le(out, cell_m_);
  put_f64_le(out, observed_s_);
  put_u32_le(out, static_cast<std::uint32_t>(ix0_));
  put_u32_le(out, static_cast<std::uint32_t>(iy0_));
  put_u32_le(out, static_cast<std::uint32_t>(cols_));
  put_u32_le(out, static_cast<std::uint32_t>(rows_));
  for (const Cell& c : cells_) {
    put_f64_le(out, c.person_s);
    for (const Bin& b : c.bins) {
      for (const double v : {b.count, b.speed_sum, b.speed_sq_sum, b.cos_sum, b.sin_sum}) {
        put_f64_le(out, v);
      }
    }
  }
  return out;
}

FlowMap FlowMap::deserialise(const std::vector<std::uint8_t>& bytes, const std::string& source) {
  auto fail = [&](const std::string& what) { throw InputError({source, 0, 0}, "flow map", what); };
  if (bytes.size() < kHeaderBytes)
    fail("truncated header (" + std::to_string(bytes.size()) + " bytes)");
  const std::uint8_t* p = bytes.data();
  if (get_u32_le(p) != kMagic) fail("not a flow map (bad magic)");
  if (get_u32_le(p + 4) != kVersion) {
    fail("version " + std::to_string(get_u32_le(p + 4)) + ", this build reads " +
         std::to_string(kVersion));
  }
  if (get_u32_le(p + 8) != static_cast<std::uint32_t>(kBins)) {
    fail(std::to_string(get_u32_le(p + 8)) + " direction bins, expected " + std::to_string(kBins));
  }
  const double cell_m = get_f64_le(p + 12);
  const double observed_s = get_f64_le(p + 20);
  if (!(cell_m > 0.0) || !std::isfinite(cell_m)) fail("cell size is not a positive number");
  if (!(observed_s >= 0.0) || !std::isfinite(observed_s))
    fail("observed time is not a number >= 0");
  const auto ix0 = static_cast<std::int32_t>(get_u32_le(p + 28));
  const auto iy0 = static_cast<std::int32_t>(get_u32_le(p + 32));
  const std::uint64_t cols = get_u32_le(p + 36), rows = get_u32_le(p + 40);
  if (cols * rows > kMaxCells || (cols == 0) != (rows == 0)) {
    fail("implausible size " + std::to_string(cols) + " x " + std::to_string(rows) + " cells");
  }
  if (std::abs(static_cast<double>(ix0)) > 1e9 || std::abs(static_cast<double>(iy0)) > 1e9) {
    fail("cell index out of range");
  }
  const std::size_t expected = kHeaderBytes + cols * rows * kCellDoubles * 8;
  if (bytes.size() != expected) {
    fail(std::to_string(bytes.size()) + " bytes, a map of " + std::to_string(cols) + " x " +
         std::to_string(rows) + " cells has " + std::to_string(expected));
  }
  FlowMap m(cell_m);
  m.observed_s_ = observed_s;
  m.ix0_ = ix0;
  m.iy0_ = iy0;
  m.cols_ = static_cast<int>(cols);
  m.rows_ = static_cast<int>(rows);
  m.cells_.resize(cols * rows);
  const std::uint8_t* q = p + kHeaderBytes;
  for (std::size_t i = 0; i < m.cells_.size(); ++i) {
    Cell& c = m.cells_[i];
    auto next = [&] {
      const double v = get_f64_le(q);
      q += 8;
      return v;
    };
    c.person_s = next();
    bool ok = c.person_s >= 0.0 && std::isfinite(c.person_s);
    for (Bin& b : c.bins) {
      b.count = next();
      b.speed_sum = next();
      b.speed_sq_sum = next();
      b.cos_sum = next();
      b.sin_sum = next();
      ok = ok && std::isfinite(b.count) && std::isfinite(b.speed_sum) &&
           std::isfinite(b.speed_sq_sum) && std::isfinite(b.cos_sum) && std::isfinite(b.sin_sum) &&
           b.count >= 0.0 && b.speed_sum >= 0.0 && b.speed_sq_sum >= 0.0 &&
           std::hypot(b.cos_sum, b.sin_sum) <= b.count * (1.0 + 1e-9) + 1e-9;
    }
    if (!ok) fail("cell " + std::to_string(i) + " holds sums no observations give");
  }
  return m;
}

bool operator==(const FlowMap& a, const FlowMap& b) {
  if (a.cell_m_ != b.cell_m_ || a.observed_s_ != b.observed_s_ || a.ix0_ != b.ix0_ ||
      a.iy0_ != b.iy0_ || a.cols_ != b.cols_ || a.rows_ != b.rows_) {
    return false;
  }
  for (std::size_t i = 0; i < a.cells_.size(); ++i) {
    const FlowMap::Cell &x = a.cells_[i], &y = b.cells_[i];
    if (x.person_s != y.person_s) return false;
    for (std::size_t k = 0; k < FlowMap::kBins; ++k) {
      const FlowMap::Bin &u = x.bins[k], &v = y.bins[k];
      if (u.count != v.count || u.speed_sum != v.speed_sum || u.speed_sq_sum != v.speed_sq_sum ||
          u.cos_sum != v.cos_sum || u.sin_sum != v.sin_sum) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace strata
