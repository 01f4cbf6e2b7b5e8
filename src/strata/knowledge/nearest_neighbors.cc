#include "strata/knowledge/nearest_neighbors.h"

// nanoflann 1.4.3 copies a partly initialised bounding box when it builds its
// sub-trees; GCC's -Wmaybe-uninitialized flags that inside the library.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <unordered_map>

#include "strata/core/error.h"

namespace strata {
namespace {

// Keys are stored in single precision: half the memory traffic of a search
// (positions of a few metres keep micrometre resolution). Both backends
// compute the same float distance in the same order (nanoflann's
// L2_Simple_Adaptor sums dimension by dimension), so they agree exactly.
using StoredKey = std::array<float, kKeyDim>;
// Leaf size of the bulk tree; its leaves are contiguous (see rebuild_bulk).
constexpr std::size_t kBulkLeaf = 16;

StoredKey to_stored(const SituationKey& k) {
  StoredKey s{};
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = static_cast<float>(k[i]);
  return s;
}

float squared_distance(const StoredKey& a, const StoredKey& b) {
  float d = 0.0f;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const float e = a[i] - b[i];
    d += e * e;
  }
  return d;
}

// Bounded sorted insertion: keeps the best `out.size()` by (distance², id).
class BoundedResult {
 public:
  using DistanceType = float;
  using IndexType = std::uint32_t;
  BoundedResult(std::span<Neighbor> out, float max_sq) : out_(out), max_sq_(max_sq) {}

  std::size_t size() const { return count_; }
  bool full() const { return count_ == out_.size(); }
  float worstDist() const {
    // Strictly beyond the radius is rejected; a tiny widening keeps the
    // boundary point that the linear scan keeps.
    return full() ? static_cast<float>(out_[count_ - 1].distance) : std::nextafter(max_sq_, kInf);
  }
  bool addPoint(float dist_sq, std::uint32_t index) {
    if (alive_ && !(*alive_)[index]) return true;
    insert(dist_sq, (*ids_)[index]);
    return true;
  }
  void insert(float dist_sq, std::uint64_t id) {
    if (dist_sq > max_sq_ || out_.empty()) return;
    std::size_t i = count_ < out_.size() ? count_ : out_.size() - 1;
    if (count_ == out_.size()) {
      const Neighbor& w = out_[i];
      if (dist_sq > w.distance || (dist_sq == w.distance && id >= w.id)) return;
    }
    while (i > 0 && (out_[i - 1].distance > dist_sq ||
                     (out_[i - 1].distance == dist_sq && out_[i - 1].id > id))) {
      out_[i] = out_[i - 1];
      --i;
    }
    out_[i] = {id, dist_sq};
    if (count_ < out_.size()) ++count_;
  }
  void finish() {
    for (std::size_t i = 0; i < count_; ++i) out_[i].distance = std::sqrt(out_[i].distance);
  }
  const std::vector<std::uint64_t>* ids_ = nullptr;
  const std::vector<char>* alive_ = nullptr;

 private:
  static constexpr float kInf = std::numeric_limits<float>::infinity();
  std::span<Neighbor> out_;
  float max_sq_;
  std::size_t count_ = 0;
};

class LinearIndex final : public NearestNeighbors {
 public:
  LinearIndex() : NearestNeighbors("linear") {}

 private:
  void do_add(std::uint64_t id, const SituationKey& key) override {
    if (auto it = slot_.find(id); it != slot_.end()) {
      keys_[it->second] = to_stored(key);
      return;
    }
    slot_[id] = keys_.size();
    keys_.push_back(to_stored(key));
    ids_.push_back(id);
  }
  bool do_remove(std::uint64_t id) override {
    auto it = slot_.find(id);
    if (it == slot_.end()) return false;
    const std::size_t s = it->second;
    slot_.erase(it);
    if (s + 1 != keys_.size()) {
      keys_[s] = keys_.back();
      ids_[s] = ids_.back();
      slot_[ids_[s]] = s;
    }
    keys_.pop_back();
    ids_.pop_back();
    return true;
  }
  std::size_t do_nearest(const SituationKey& q, double max_sq,
                         std::span<Neighbor> out) const override {
    BoundedResult r(out, static_cast<float>(max_sq));
    const StoredKey qs = to_stored(q);
    for (std::size_t i = 0; i < keys_.size(); ++i)
      r.insert(squared_distance(qs, keys_[i]), ids_[i]);
    r.finish();
    return r.size();
  }
  std::size_t do_size() const override { return keys_.size(); }
  void do_clear() override {
    keys_.clear();
    ids_.clear();
    slot_.clear();
  }

  std::vector<StoredKey> keys_;
  std::vector<std::uint64_t> ids_;
  std::unordered_map<std::uint64_t, std::size_t> slot_;
};

// A point set seen by nanoflann through its dataset-adaptor interface.
struct KeySet {
  std::vector<StoredKey> points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  float kdtree_get_pt(std::uint32_t idx, std::size_t dim) const { return points[idx][dim]; }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox&) const {
    return false;
  }
};

// Two levels: the bulk of the keys in a static nanoflann tree (one compact
// tree; its search touches few cache lines) and the recent insertions in
// nanoflann's dynamic tree (a logarithmic forest). When the recent part
// outgrows a quarter of the bulk, both are merged into a new static tree.
// Deletion is lazy in both (a dead flag checked for candidates only); the
// bulk is rebuilt when half of it is dead.
class KdTreeIndex final : public NearestNeighbors {
 public:
  KdTreeIndex() : NearestNeighbors("kdtree") { reset_recent(); }

 private:
  using Bulk = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, KeySet>,
                                                   KeySet, kKeyDim, std::uint32_t>;
  using Recent =
      nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<float, KeySet>,
                                                 KeySet, kKeyDim, std::uint32_t>;
  struct Slot {
    bool recent;
    std::size_t index;
  };

  void reset_recent() {
    recent_ = KeySet{};
    recent_ids_.clear();
    recent_alive_.clear();
    recent_tree_ = std::make_unique<Recent>(
        kKeyDim, recent_, nanoflann::KDTreeSingleIndexAdaptorParams(16), std::size_t{1} << 24);
  }

  void rebuild_bulk() {
    KeySet merged;
    std::vector<std::uint64_t> ids;
    std::vector<char> alive;
    merged.points.reserve(live_);
    ids.reserve(live_);
    for (std::size_t i = 0; i < bulk_.points.size(); ++i) {
      if (bulk_alive_[i]) {
        merged.points.push_back(bulk_.points[i]);
        ids.push_back(bulk_ids_[i]);
      }
    }
    for (std::size_t i = 0; i < recent_.points.size(); ++i) {
      if (recent_alive_[i]) {
        merged.points.push_back(recent_.points[i]);
        ids.push_back(recent_ids_[i]);
      }
    }
    bulk_tree_.reset();
    bulk_ = std::move(merged);
    bulk_ids_ = std::move(ids);
    bulk_alive_.assign(bulk_ids_.size(), 1);
    bulk_dead_ = 0;
    if (!bulk_.points.empty()) {
      bulk_tree_ = std::make_unique<Bulk>(kKeyDim, bulk_,
                                          nanoflann::KDTreeSingleIndexAdaptorParams(kBulkLeaf));
      bulk_tree_->buildIndex();
      // Store the points in the tree's leaf order, so a leaf's points are
      // contiguous in memory (one sequential read instead of a cache miss per
      // point); the tree only refers to positions in vAcc, which become the
      // identity.
      std::vector<StoredKey> ordered(bulk_.points.size());
      std::vector<std::uint64_t> ordered_ids(bulk_ids_.size());
      for (std::size_t i = 0; i < ordered.size(); ++i) {
        ordered[i] = bulk_.points[bulk_tree_->vAcc[i]];
        ordered_ids[i] = bulk_ids_[bulk_tree_->vAcc[i]];
        bulk_tree_->vAcc[i] = static_cast<std::uint32_t>(i);
      }
      bulk_.points.swap(ordered);
      bulk_ids_.swap(ordered_ids);
    }
    slot_.clear();
    for (std::size_t i = 0; i < bulk_ids_.size(); ++i) slot_[bulk_ids_[i]] = {false, i};
    reset_recent();
  }

  void do_add(std::uint64_t id, const SituationKey& key) override {
    do_remove(id);
    const std::size_t idx = recent_.points.size();
    recent_.points.push_back(to_stored(key));
    recent_ids_.push_back(id);
    recent_alive_.push_back(1);
    slot_[id] = {true, idx};
    ++live_;
    recent_tree_->addPoints(static_cast<std::uint32_t>(idx), static_cast<std::uint32_t>(idx));
    if (recent_.points.size() > std::max<std::size_t>(256, bulk_.points.size() / 32))
      rebuild_bulk();
  }

  bool do_remove(std::uint64_t id) override {
    auto it = slot_.find(id);
    if (it == slot_.end()) return false;
    const Slot s = it->second;
    slot_.erase(it);
    --live_;
    if (s.recent) {
      recent_alive_[s.index] = 0;
      recent_tree_->removePoint(s.index);
    } else {
      bulk_alive_[s.index] = 0;
      if (++bulk_dead_ > bulk_.points.size() / 2 && bulk_.points.size() > 64) rebuild_bulk();
    }
    return true;
  }

  std::size_t do_nearest(const SituationKey& q, double max_sq,
                         std::span<Neighbor> out) const override {
    BoundedResult r(out, static_cast<float>(max_sq));
    const StoredKey qs = to_stored(q);
    const nanoflann::SearchParams params(32, 0.0f, false);
    if (bulk_tree_) {
      r.ids_ = &bulk_ids_;
      r.alive_ = &bulk_alive_;
      bulk_tree_->findNeighbors(r, qs.data(), params);
    }
    if (!recent_.points.empty()) {
      r.ids_ = &recent_ids_;
      r.alive_ = &recent_alive_;
      recent_tree_->findNeighbors(r, qs.data(), params);
    }
    r.finish();
    return r.size();
  }
  std::size_t do_size() const override { return live_; }
  void do_clear() override {
    bulk_tree_.reset();
    bulk_ = KeySet{};
    bulk_ids_.clear();
    bulk_alive_.clear();
    bulk_dead_ = 0;
    slot_.clear();
    live_ = 0;
    reset_recent();
  }

  KeySet bulk_, recent_;
  std::vector<std::uint64_t> bulk_ids_, recent_ids_;
  std::vector<char> bulk_alive_, recent_alive_;
  std::size_t bulk_dead_ = 0;
  std::unordered_map<std::uint64_t, Slot> slot_;
  std::size_t live_ = 0;
  std::unique_ptr<Bulk> bulk_tree_;
  std::unique_ptr<Recent> recent_tree_;
};

}  // namespace
#pragma GCC diagnostic pop

void NearestNeighbors::add(std::uint64_t id, const SituationKey& key) {
  do_add(id, key);
}

std::size_t NearestNeighbors::nearest(const SituationKey& query, double max_distance,
                                      std::span<Neighbor> out) const {
  if (out.empty() || !(max_distance >= 0.0)) return 0;
  for (double v : query) {
    if (!std::isfinite(v)) return 0;
  }
  const double max_sq = std::isfinite(max_distance) && max_distance < 1e18
                            ? max_distance * max_distance
                            : static_cast<double>(std::numeric_limits<float>::max());
  return do_nearest(query, max_sq, out);
}

std::unique_ptr<NearestNeighbors> make_nearest_neighbors(const std::string& name) {
  if (name == "kdtree") return std::make_unique<KdTreeIndex>();
  if (name == "linear") return std::make_unique<LinearIndex>();
  throw InputError({}, "knowledge_base.index",
                   "unknown nearest-neighbour index '" + name + "' (known: kdtree, linear)");
}

std::vector<std::string> nearest_neighbors_names() {
  return {"kdtree", "linear"};
}

}  // namespace strata
