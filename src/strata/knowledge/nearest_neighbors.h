#pragma once
/// @file
/// A small nearest-neighbour interface over situation keys (situation.h),
/// with interchangeable backends (after OMPL Lightning's experience database),
/// all exact:
/// `kdtree` — static k-d trees on two levels plus a scanned buffer: the bulk
/// of the keys in one tree, the recent ones in a second tree rebuilt every 64
/// insertions, the last ≤ 64 insertions scanned; the recent tree is merged
/// into a new bulk tree when it exceeds 1/32 of the bulk (O(32 log n) per
/// insertion, amortised). Deletion is lazy, a level half deleted is rebuilt.
/// The trees are the project's own (leaves stored dimension by dimension and
/// scanned all at once, a bounding box per leaf, variance splits; see the
/// .cc): 2.5 times faster than nanoflann's for a situation unlike the stored
/// ones. `nanoflann` — the same levels with nanoflann's static trees (the
/// previous `kdtree`; nanoflann's dynamic forest alone checks a deletion flag
/// per visited point and searches ~24 sub-trees: slower still at 10⁵ keys).
/// `linear` — a scan, the test oracle. Keys are kept in single precision by
/// all (see the .cc). All return the same answer: the k nearest keys within
/// `max_distance`, ascending by distance, ties by id.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "strata/knowledge/situation.h"

namespace strata {

struct Neighbor {
  std::uint64_t id = 0;
  double distance = 0.0;
};

class NearestNeighbors {
 public:
  virtual ~NearestNeighbors() = default;
  const std::string& name() const { return name_; }

  /// Adds a key under a new id (an id already present is replaced).
  void add(std::uint64_t id, const SituationKey& key);
  /// Removes an id; false if absent.
  bool remove(std::uint64_t id) { return do_remove(id); }
  /// Up to `out.size()` nearest keys within max_distance into `out`,
  /// ascending; returns how many. Does not allocate.
  std::size_t nearest(const SituationKey& query, double max_distance,
                      std::span<Neighbor> out) const;
  std::size_t size() const { return do_size(); }
  void clear() { do_clear(); }

 protected:
  explicit NearestNeighbors(std::string name) : name_(std::move(name)) {}

 private:
  virtual void do_add(std::uint64_t id, const SituationKey& key) = 0;
  virtual bool do_remove(std::uint64_t id) = 0;
  virtual std::size_t do_nearest(const SituationKey& query, double max_distance_sq,
                                 std::span<Neighbor> out) const = 0;
  virtual std::size_t do_size() const = 0;
  virtual void do_clear() = 0;

  std::string name_;
};

/// "kdtree", "nanoflann" or "linear"; throws InputError for another name.
std::unique_ptr<NearestNeighbors> make_nearest_neighbors(const std::string& name);
std::vector<std::string> nearest_neighbors_names();

}  // namespace strata
