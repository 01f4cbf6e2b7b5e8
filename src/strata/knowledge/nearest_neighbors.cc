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
// (positions of a few metres keep micrometre resolution). Every backend and
// level computes the same float distance in the same order (dimension by
// dimension from 0, as nanoflann's L2_Simple_Adaptor does), so they agree
// exactly with the linear oracle.
using StoredKey = std::array<float, kKeyDim>;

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
// Also nanoflann's result set (addPoint/worstDist) for one tree at a time:
// `ids_` and `alive_` map that tree's point positions to ids and live flags.
class BoundedResult {
 public:
  using DistanceType = float;
  using IndexType = std::uint32_t;
  BoundedResult(std::span<Neighbor> out, float max_sq) : out_(out), max_sq_(max_sq) {}

  std::size_t size() const { return count_; }
  bool full() const { return count_ == out_.size(); }
  // nanoflann passes a point on only if its distance is strictly below this,
  // so it is widened by one ulp: a point at exactly the radius, or tied with
  // the current worst, still reaches insert(), which decides the tie by id as
  // the linear scan does.
  float worstDist() const {
    return std::nextafter(full() ? static_cast<float>(out_[count_ - 1].distance) : max_sq_, kInf);
  }
  bool addPoint(float dist_sq, std::uint32_t index) {
    if (!(*alive_)[index]) return true;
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

// Leaf size of the static trees. A search of a revisited situation in 10⁵
// kitchen keys visits about 37 nodes and 100 points at 32 (45 and 63 at 16,
// 55 and 40 at 8); the time per query was the same within noise from 8 to 64
// (memory latency and branch misses dominate, not the distance sums); 32
// keeps fewer nodes than 8 or 16 and fewer distance sums than 64.
constexpr std::size_t kLeafSize = 32;

// One static nanoflann tree with its points stored in the tree's leaf order,
// so a leaf's points are contiguous in memory (one sequential read instead of
// a cache miss per point). Deletion is lazy: a dead flag, checked only for the
// few candidates closer than the current best.
class StaticLevel {
 public:
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, KeySet>,
                                                   KeySet, kKeyDim, std::uint32_t>;

  std::size_t points() const { return keys_.points.size(); }
  std::size_t live() const { return keys_.points.size() - dead_; }
  std::size_t dead() const { return dead_; }

  // Appends the live points of this level to `keys`/`ids` (for a merge).
  void collect(std::vector<StoredKey>& keys, std::vector<std::uint64_t>& ids) const {
    for (std::size_t i = 0; i < keys_.points.size(); ++i) {
      if (alive_[i]) {
        keys.push_back(keys_.points[i]);
        ids.push_back(ids_[i]);
      }
    }
  }

  // Rebuilds the tree over `keys`/`ids` (consumed); calls slot(id, position)
  // for every point in its new position.
  template <class SlotFn>
  void build(std::vector<StoredKey>&& keys, std::vector<std::uint64_t>&& ids, SlotFn&& slot) {
    tree_.reset();
    keys_.points = std::move(keys);
    ids_ = std::move(ids);
    alive_.assign(ids_.size(), 1);
    dead_ = 0;
    if (!keys_.points.empty()) {
      tree_ = std::make_unique<Tree>(kKeyDim, keys_,
                                     nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
      tree_->buildIndex();
      // The tree refers to points only through vAcc; storing them in vAcc's
      // order makes vAcc the identity.
      std::vector<StoredKey> ordered(keys_.points.size());
      std::vector<std::uint64_t> ordered_ids(ids_.size());
      for (std::size_t i = 0; i < ordered.size(); ++i) {
        ordered[i] = keys_.points[tree_->vAcc[i]];
        ordered_ids[i] = ids_[tree_->vAcc[i]];
        tree_->vAcc[i] = static_cast<std::uint32_t>(i);
      }
      keys_.points.swap(ordered);
      ids_.swap(ordered_ids);
    }
    for (std::size_t i = 0; i < ids_.size(); ++i) slot(ids_[i], i);
  }

  void kill(std::size_t index) {
    alive_[index] = 0;
    ++dead_;
  }

  void search(BoundedResult& r, const StoredKey& q) const {
    if (!tree_) return;
    r.ids_ = &ids_;
    r.alive_ = &alive_;
    tree_->findNeighbors(r, q.data(), nanoflann::SearchParams(32, 0.0f, false));
  }

  void clear() {
    tree_.reset();
    keys_.points.clear();
    ids_.clear();
    alive_.clear();
    dead_ = 0;
  }

 private:
  KeySet keys_;
  std::vector<std::uint64_t> ids_;
  std::vector<char> alive_;
  std::size_t dead_ = 0;
  std::unique_ptr<Tree> tree_;
};

// The newest insertions: a small buffer scanned linearly, stored dimension by
// dimension so the scan vectorises (64 keys cost about 0.1 µs).
class BufferLevel {
 public:
  static constexpr std::size_t kCapacity = 64;

  std::size_t size() const { return count_; }
  bool full() const { return count_ == kCapacity; }
  std::uint64_t id(std::size_t i) const { return ids_[i]; }
  StoredKey key(std::size_t i) const {
    StoredKey k{};
    for (std::size_t d = 0; d < k.size(); ++d) k[d] = dims_[d][i];
    return k;
  }
  std::size_t push(std::uint64_t id, const StoredKey& k) {
    for (std::size_t d = 0; d < k.size(); ++d) dims_[d][count_] = k[d];
    ids_[count_] = id;
    return count_++;
  }
  // Removes slot i by moving the last key into it; true if one was moved.
  bool erase(std::size_t i) {
    const std::size_t last = --count_;
    if (i == last) return false;
    for (std::size_t d = 0; d < dims_.size(); ++d) dims_[d][i] = dims_[d][last];
    ids_[i] = ids_[last];
    return true;
  }
  void clear() { count_ = 0; }

  void search(BoundedResult& r, const StoredKey& q) const {
    std::array<float, kCapacity> dist{};
    for (std::size_t d = 0; d < q.size(); ++d) {
      const float v = q[d];
      const std::array<float, kCapacity>& c = dims_[d];
      for (std::size_t i = 0; i < count_; ++i) {
        const float e = c[i] - v;
        dist[i] += e * e;
      }
    }
    for (std::size_t i = 0; i < count_; ++i) r.insert(dist[i], ids_[i]);
  }

 private:
  std::array<std::array<float, kCapacity>, kKeyDim> dims_{};
  std::array<std::uint64_t, kCapacity> ids_{};
  std::size_t count_ = 0;
};

// Three levels, searched in turn with one shared result (the first, largest
// level usually holds the answer, and its distance prunes the others):
//   bulk   — a static tree with most keys;
//   mid    — a static tree with the recent keys, rebuilt from itself and the
//            buffer whenever the buffer is full (its size is at most
//            1/kMidShare of the bulk, so a rebuild costs O((n/32) log n) per
//            64 insertions);
//   buffer — the last ≤ 64 insertions, scanned.
// When mid outgrows 1/kMidShare of the bulk, everything is merged into a new
// bulk tree (O(n log n) per n/32 insertions: O(32 log n) amortised). A level
// with half of its points deleted is rebuilt. This replaced nanoflann's
// dynamic forest for the recent keys: at 10⁵ keys its ~24 sub-trees and its
// per-point removal check added about 0.5 µs to a query, the recent tree and
// the buffer add about 0.35 µs, and insertion got cheaper (7 µs amortised
// instead of 9.6 µs).
class KdTreeIndex final : public NearestNeighbors {
 public:
  KdTreeIndex() : NearestNeighbors("kdtree") {}

 private:
  static constexpr std::size_t kMidShare = 32;
  static constexpr std::size_t kMinMid = 1024;
  enum class Level : std::uint8_t { kBulk, kMid, kBuffer };
  struct Slot {
    Level level;
    std::uint32_t index;
  };

  auto slot_setter(Level level) {
    return [this, level](std::uint64_t id, std::size_t i) {
      slot_.find(id)->second = {level, static_cast<std::uint32_t>(i)};
    };
  }

  void flush_buffer_into(std::vector<StoredKey>& keys, std::vector<std::uint64_t>& ids) {
    for (std::size_t i = 0; i < buffer_.size(); ++i) {
      keys.push_back(buffer_.key(i));
      ids.push_back(buffer_.id(i));
    }
    buffer_.clear();
  }

  void rebuild_mid() {
    std::vector<StoredKey> keys;
    std::vector<std::uint64_t> ids;
    keys.reserve(mid_.live() + buffer_.size());
    ids.reserve(keys.capacity());
    mid_.collect(keys, ids);
    flush_buffer_into(keys, ids);
    mid_.build(std::move(keys), std::move(ids), slot_setter(Level::kMid));
  }

  void rebuild_bulk() {
    std::vector<StoredKey> keys;
    std::vector<std::uint64_t> ids;
    keys.reserve(live_);
    ids.reserve(live_);
    bulk_.collect(keys, ids);
    mid_.collect(keys, ids);
    flush_buffer_into(keys, ids);
    mid_.clear();
    // Every live id is in slot_ already: the rebuild only overwrites values
    // (no allocation), which keeps a rebuild at 10⁵ keys in a few ms.
    bulk_.build(std::move(keys), std::move(ids), slot_setter(Level::kBulk));
  }

  void do_add(std::uint64_t id, const SituationKey& key) override {
    do_remove(id);
    slot_[id] = {Level::kBuffer, static_cast<std::uint32_t>(buffer_.push(id, to_stored(key)))};
    ++live_;
    if (!buffer_.full()) return;
    if (mid_.live() + buffer_.size() > std::max(kMinMid, bulk_.live() / kMidShare)) {
      rebuild_bulk();
    } else {
      rebuild_mid();
    }
  }

  bool do_remove(std::uint64_t id) override {
    auto it = slot_.find(id);
    if (it == slot_.end()) return false;
    const Slot s = it->second;
    slot_.erase(it);
    --live_;
    switch (s.level) {
      case Level::kBuffer:
        if (buffer_.erase(s.index)) slot_[buffer_.id(s.index)].index = s.index;
        break;
      case Level::kMid:
        mid_.kill(s.index);
        if (mid_.dead() > mid_.points() / 2) rebuild_mid();
        break;
      case Level::kBulk:
        bulk_.kill(s.index);
        if (bulk_.dead() > bulk_.points() / 2 && bulk_.points() > 64) rebuild_bulk();
        break;
    }
    return true;
  }

  std::size_t do_nearest(const SituationKey& q, double max_sq,
                         std::span<Neighbor> out) const override {
    BoundedResult r(out, static_cast<float>(max_sq));
    const StoredKey qs = to_stored(q);
    bulk_.search(r, qs);
    mid_.search(r, qs);
    buffer_.search(r, qs);
    r.finish();
    return r.size();
  }
  std::size_t do_size() const override { return live_; }
  void do_clear() override {
    bulk_.clear();
    mid_.clear();
    buffer_.clear();
    slot_.clear();
    live_ = 0;
  }

  StaticLevel bulk_, mid_;
  BufferLevel buffer_;
  std::unordered_map<std::uint64_t, Slot> slot_;
  std::size_t live_ = 0;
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
