#include "strata/planning/q_experience.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "strata/core/error.h"
#include "strata/core/little_endian.h"

namespace strata {
namespace {

constexpr std::uint32_t kMagic = 0x31515453;  // "STQ1"

struct Fnv {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= p[i];
      h *= 0x100000001b3ULL;
    }
  }
  void f64(double v) {
    // -0.0 and 0.0 hash alike so equal parameters give equal keys.
    if (v == 0.0) v = 0.0;
    bytes(&v, sizeof v);
  }
  void i64(std::int64_t v) { bytes(&v, sizeof v); }
};

}  // namespace

std::string q_table_key(const OccupancyGrid& map, const RobotParams& robot,
                        const AbstractionParams& params, std::span<const StateId> goals,
                        std::span<const Pose2> seeds) {
  Fnv f;
  f.i64(map.width());
  f.i64(map.height());
  f.f64(map.resolution());
  f.f64(map.origin().x);
  f.f64(map.origin().y);
  f.f64(map.origin().yaw);
  f.bytes(map.cells().data(), map.cells().size());
  for (double v : {robot.radius_m, robot.speed_min_m_s, robot.speed_max_m_s,
                   robot.turn_rate_min_rad_s, robot.turn_rate_max_rad_s, robot.slow_radius_m}) {
    f.f64(v);
  }
  for (double v : {params.cell_size_m, params.primitive_time_s, params.speed_factor_m_s,
                   params.turn_rate_factor_rad_s, params.integration_dt_s, params.step_reward,
                   params.obstacle_reward}) {
    f.f64(v);
  }
  f.i64(params.heading_bins);
  f.i64(params.position_samples);
  f.i64(params.heading_samples);
  if (params.kind == "lattice") {
    // A lattice's state ids follow from its seeds and merge tolerances.
    f.i64(1);
    f.f64(params.merge_distance_m);
    f.f64(params.merge_heading_rad);
    for (const Pose2& p : seeds) {
      f.f64(p.x);
      f.f64(p.y);
      f.f64(p.phi);
    }
  }
  std::vector<StateId> sorted(goals.begin(), goals.end());
  std::sort(sorted.begin(), sorted.end());
  for (StateId g : sorted) f.i64(g);
  char buf[32];
  std::snprintf(buf, sizeof buf, "q1-%016llx", static_cast<unsigned long long>(f.h));
  return buf;
}

void store_q_table(ExperienceStore& store, const std::string& key, int num_states, int num_actions,
                   std::span<const double> q) {
  std::vector<std::uint8_t> blob;
  blob.reserve(12 + q.size() * 8);
  put_u32_le(blob, kMagic);
  put_u32_le(blob, static_cast<std::uint32_t>(num_states));
  put_u32_le(blob, static_cast<std::uint32_t>(num_actions));
  for (double v : q) put_f64_le(blob, v);
  store.put_blob(kQTableKind, key, blob);
}

std::optional<std::vector<double>> load_q_table(const ExperienceStore& store,
                                                const std::string& key, int num_states,
                                                int num_actions) {
  const auto blob = store.get_blob(kQTableKind, key);
  if (!blob) return std::nullopt;
  const std::size_t n = static_cast<std::size_t>(num_states) * num_actions;
  if (blob->size() != 12 + n * 8) return std::nullopt;
  const std::uint8_t* p = blob->data();
  if (get_u32_le(p) != kMagic || get_u32_le(p + 4) != static_cast<std::uint32_t>(num_states) ||
      get_u32_le(p + 8) != static_cast<std::uint32_t>(num_actions)) {
    return std::nullopt;
  }
  std::vector<double> q(n);
  for (std::size_t i = 0; i < n; ++i) {
    q[i] = get_f64_le(p + 12 + i * 8);
    // −∞ marks an action that is refused; NaN or +∞ would poison every
    // update that reads it.
    if (std::isnan(q[i]) || q[i] == std::numeric_limits<double>::infinity()) return std::nullopt;
  }
  return q;
}

}  // namespace strata
