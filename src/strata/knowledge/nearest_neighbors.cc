#include "strata/knowledge/nearest_neighbors.h"

// nanoflann 1.4.3 copies a partly initialised bounding box when it builds its
// sub-trees; GCC's -Wmaybe-uninitialized flags that inside the library.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <unordered_map>

#include "strata/core/error.h"

namespace strata {
namespace {

double squared_distance(const SituationKey& a, const double* b) {
  double d = 0.0;
  for (int i = 0; i < kKeyDim; ++i) {
    const double e = a[static_cast<std::size_t>(i)] - b[i];
    d += e * e;
  }
  return d;
}

// Bounded sorted insertion: keeps the best `out.size()` by (distance², id).
class BoundedResult {
 public:
  using DistanceType = double;
  using IndexType = std::uint32_t;
  BoundedResult(std::span<Neighbor> out, double max_sq) : out_(out), max_sq_(max_sq) {}

  std::size_t size() const { return count_; }
  bool full() const { return count_ == out_.size(); }
  double worstDist() const {
    // Strictly beyond the radius is rejected; a tiny widening keeps the
    // boundary point that the linear scan keeps.
    return full() ? out_[count_ - 1].distance : std::nextafter(max_sq_, kInf);
  }
  bool addPoint(double dist_sq, std::uint32_t index) {
    if (alive_ && !(*alive_)[index]) return true;
    insert(dist_sq, (*ids_)[index]);
    return true;
  }
  void insert(double dist_sq, std::uint64_t id) {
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
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  std::span<Neighbor> out_;
  double max_sq_;
  std::size_t count_ = 0;
};

class LinearIndex final : public NearestNeighbors {
 public:
  LinearIndex() : NearestNeighbors("linear") {}

 private:
  void do_add(std::uint64_t id, const SituationKey& key) override {
    if (auto it = slot_.find(id); it != slot_.end()) {
      keys_[it->second] = key;
      return;
    }
    slot_[id] = keys_.size();
    keys_.push_back(key);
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
    BoundedResult r(out, max_sq);
    for (std::size_t i = 0; i < keys_.size(); ++i) {
      r.insert(squared_distance(q, keys_[i].data()), ids_[i]);
    }
    r.finish();
    return r.size();
  }
  std::size_t do_size() const override { return keys_.size(); }
  void do_clear() override {
    keys_.clear();
    ids_.clear();
    slot_.clear();
  }

  std::vector<SituationKey> keys_;
  std::vector<std::uint64_t> ids_;
  std::unordered_map<std::uint64_t, std::size_t> slot_;
};

// A point set seen by nanoflann through its dataset-adaptor interface.
struct KeySet {
  std::vector<SituationKey> points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::uint32_t idx, std::size_t dim) const { return points[idx][dim]; }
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
  using Bulk = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, KeySet>,
                                                   KeySet, kKeyDim, std::uint32_t>;
  using Recent =
      nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<double, KeySet>,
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
    slot_.clear();
    for (std::size_t i = 0; i < bulk_ids_.size(); ++i) slot_[bulk_ids_[i]] = {false, i};
    if (!bulk_.points.empty()) {
      bulk_tree_ =
          std::make_unique<Bulk>(kKeyDim, bulk_, nanoflann::KDTreeSingleIndexAdaptorParams(16));
      bulk_tree_->buildIndex();
    }
    reset_recent();
  }

  void do_add(std::uint64_t id, const SituationKey& key) override {
    do_remove(id);
    const std::size_t idx = recent_.points.size();
    recent_.points.push_back(key);
    recent_ids_.push_back(id);
    recent_alive_.push_back(1);
    slot_[id] = {true, idx};
    ++live_;
    recent_tree_->addPoints(static_cast<std::uint32_t>(idx), static_cast<std::uint32_t>(idx));
    if (recent_.points.size() > std::max<std::size_t>(512, bulk_.points.size() / 16))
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
    BoundedResult r(out, max_sq);
    const nanoflann::SearchParams params(32, 0.0f, false);
    if (bulk_tree_) {
      r.ids_ = &bulk_ids_;
      r.alive_ = &bulk_alive_;
      bulk_tree_->findNeighbors(r, q.data(), params);
    }
    if (!recent_.points.empty()) {
      r.ids_ = &recent_ids_;
      r.alive_ = &recent_alive_;
      recent_tree_->findNeighbors(r, q.data(), params);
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
  const double max_sq = std::isfinite(max_distance) ? max_distance * max_distance
                                                    : std::numeric_limits<double>::max();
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
