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

class KdTreeIndex final : public NearestNeighbors {
 public:
  KdTreeIndex() : NearestNeighbors("kdtree") { rebuild(); }

  // nanoflann dataset adaptor interface.
  std::size_t kdtree_get_point_count() const { return points_.size(); }
  double kdtree_get_pt(std::uint32_t idx, std::size_t dim) const { return points_[idx][dim]; }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox&) const {
    return false;
  }

 private:
  using Tree =
      nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<double, KdTreeIndex>,
                                                 KdTreeIndex, kKeyDim, std::uint32_t>;

  void rebuild() {
    // Keep only live points, then index them afresh.
    std::vector<SituationKey> pts;
    std::vector<std::uint64_t> ids;
    pts.reserve(live_);
    ids.reserve(live_);
    for (std::size_t i = 0; i < points_.size(); ++i) {
      if (alive_[i]) {
        pts.push_back(points_[i]);
        ids.push_back(ids_[i]);
      }
    }
    points_ = std::move(pts);
    ids_ = std::move(ids);
    alive_.assign(points_.size(), 1);
    slot_.clear();
    for (std::size_t i = 0; i < ids_.size(); ++i) slot_[ids_[i]] = i;
    live_ = points_.size();
    tree_ = std::make_unique<Tree>(kKeyDim, *this, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  }

  void do_add(std::uint64_t id, const SituationKey& key) override {
    do_remove(id);
    const std::size_t idx = points_.size();
    points_.push_back(key);
    ids_.push_back(id);
    alive_.push_back(1);
    slot_[id] = idx;
    ++live_;
    tree_->addPoints(static_cast<std::uint32_t>(idx), static_cast<std::uint32_t>(idx));
  }
  bool do_remove(std::uint64_t id) override {
    auto it = slot_.find(id);
    if (it == slot_.end()) return false;
    tree_->removePoint(it->second);
    alive_[it->second] = 0;
    slot_.erase(it);
    --live_;
    if (points_.size() > 1024 && live_ < points_.size() / 2) rebuild();
    return true;
  }
  std::size_t do_nearest(const SituationKey& q, double max_sq,
                         std::span<Neighbor> out) const override {
    BoundedResult r(out, max_sq);
    r.ids_ = &ids_;
    if (live_ > 0) tree_->findNeighbors(r, q.data(), nanoflann::SearchParams(32, 0.0f, true));
    r.finish();
    return r.size();
  }
  std::size_t do_size() const override { return live_; }
  void do_clear() override {
    points_.clear();
    ids_.clear();
    alive_.clear();
    live_ = 0;
    rebuild();
  }

  std::vector<SituationKey> points_;
  std::vector<std::uint64_t> ids_;
  std::vector<char> alive_;
  std::unordered_map<std::uint64_t, std::size_t> slot_;
  std::size_t live_ = 0;
  std::unique_ptr<Tree> tree_;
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
