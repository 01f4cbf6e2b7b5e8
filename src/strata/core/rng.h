#pragma once
/// @file
/// Strata's one random generator. xoshiro256** seeded through splitmix64, with
/// distribution code of our own, so a seed gives the same numbers with every
/// compiler and standard library (std::normal_distribution does not).

#include <cstdint>

namespace strata {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0);

  /// A generator for a sub-task (a person, a campaign episode), independent of
  /// this one's future draws and reproducible from (seed, stream).
  Rng derive(std::uint64_t stream) const;

  // Inline: the learners draw about twice per Q update, and a call per draw
  // kept the generator's state in memory in their inner loops.
  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform on [0, 1), 53 random bits.
  double uniform01() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  /// Uniform on [lo, hi); returns lo when hi <= lo.
  double uniform(double lo, double hi);
  /// Uniform integer on [0, n), unbiased (rejection); n must be > 0.
  std::uint64_t uniform_index(std::uint64_t n);
  /// Standard normal by the Marsaglia polar method.
  double normal();
  double normal(double mean, double stddev) { return mean + stddev * normal(); }
  /// True with probability p.
  bool bernoulli(double p) { return uniform01() < p; }

  std::uint64_t seed() const { return seed_; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  std::uint64_t seed_;
  std::uint64_t s_[4];
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace strata
