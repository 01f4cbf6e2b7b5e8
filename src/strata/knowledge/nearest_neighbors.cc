#include "strata/knowledge/nearest_neighbors.h"

// nanoflann 1.4.3 copies a partly initialised bounding box when it builds its
// sub-trees; GCC's -Wmaybe-uninitialized flags that inside the library.
#pragma GCC diagnostic push
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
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
  float worstDist() const { return std::nextafter(bound(), kInf); }
  // The squared distance a key must not exceed to enter the result.
  float bound() const { return full() ? static_cast<float>(out_[count_ - 1].distance) : max_sq_; }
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

// Leaf size of the nanoflann trees. A search of a revisited situation in 10⁵
// kitchen keys visits about 37 nodes and 100 points at 32 (45 and 63 at 16,
// 55 and 40 at 8); the time per query was the same within noise from 8 to 64
// (memory latency and branch misses dominate, not the distance sums); 32
// keeps fewer nodes than 8 or 16 and fewer distance sums than 64.
constexpr std::size_t kLeafSize = 32;

// One static nanoflann tree with its points stored in the tree's leaf order,
// so a leaf's points are contiguous in memory (one sequential read instead of
// a cache miss per point). Deletion is lazy: a dead flag, checked only for the
// few candidates closer than the current best.
class NanoflannLevel {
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

// The static tree of the `kdtree` backend (it replaced nanoflann's, kept as
// the `nanoflann` backend; `strata bench mpc` at 10⁵ kitchen keys in a 0.5
// ball: a situation unlike the stored ones 5.8 → 2.4 µs, a revisited one
// 1.6 → 0.8 µs, its first, cold pass 2.2 → 1.3 µs). What makes it fast:
//  - leaves of kLeaf keys stored dimension by dimension (structure of
//    arrays), so a leaf's distances are computed for all its keys at once
//    (the loops vectorise) instead of key by key with a branch per key;
//  - each leaf keeps its keys' tight bounding box, tested before the scan:
//    about 2 in 3 leaves the search reaches are skipped by it;
//  - the split dimension is the one of largest variance (not of largest
//    spread, which one outlier decides) and the split value its mean, moved
//    to the quartiles if it would leave fewer than a quarter on one side:
//    about 12 % fewer nodes per search in the kitchen data than splitting at
//    the middle of the widest dimension (nanoflann's rule);
//  - a removed key's coordinates become +∞, so it is never a candidate and
//    the scan needs no per-key flag.
// Leaf size, measured on one tree (10⁵ kitchen keys, novel situations, 0.5
// ball): 16 → 2.8 µs, 32 → 2.2, 48 → 1.9, 64 → 2.3; 48 is also best for the
// revisited situations and in balls of 0.15 and 0.2. Software prefetching of
// the farther child, vector-extension code for the box test and the scan,
// AVX2 and an early exit after the first dimensions of a leaf were tried and
// gained nothing measurable: leaf memory and branches dominate, not flops. The search is
// nanoflann's: nearer child first, the farther one only if the incremental distance to its cell
// (the split planes crossed so far) does not exceed the current bound.
//
// Exactness: a key is skipped only if a lower bound of its distance exceeds
// the result's bound. The box bound sums, dimension by dimension from 0,
// terms no larger than the key's own, so in floating point too it never
// exceeds the key's distance (rounding is monotone). The incremental cell
// bound adds and subtracts, so it can round up; it is compared with a
// relative slack of 2⁻¹⁶, far above that rounding. Every key within the
// bound therefore reaches BoundedResult::insert, which decides exactly (and
// ties by id) as the linear scan does, from the same float distance.
class SoaTreeLevel {
 public:
  static constexpr std::size_t kLeaf = 48;

  std::size_t points() const { return points_; }
  std::size_t live() const { return points_ - dead_; }
  std::size_t dead() const { return dead_; }

  void collect(std::vector<StoredKey>& keys, std::vector<std::uint64_t>& ids) const {
    for (std::size_t p = 0; p < ids_.size(); ++p) {
      if (!alive_[p]) continue;
      const Leaf& leaf = leaves_[p / kLeaf];
      StoredKey k{};
      for (std::size_t d = 0; d < k.size(); ++d) k[d] = leaf.coord[d][p % kLeaf];
      keys.push_back(k);
      ids.push_back(ids_[p]);
    }
  }

  template <class SlotFn>
  void build(std::vector<StoredKey>&& keys, std::vector<std::uint64_t>&& ids, SlotFn&& slot) {
    clear();
    points_ = keys.size();
    if (keys.empty()) return;
    std::vector<std::uint32_t> order(keys.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
    slot_of_.assign(order.size(), 0);
    nodes_.reserve(4 * keys.size() / kLeaf + 2);
    leaves_.reserve(2 * keys.size() / kLeaf + 2);
    divide(keys, order, 0, order.size());
    ids_.assign(leaves_.size() * kLeaf, 0);
    alive_.assign(ids_.size(), 0);
    // Leaves were filled in order: the j-th key of `order` sits in slot j
    // of the packed leaves, recorded by divide() in slot_of_.
    for (std::size_t j = 0; j < order.size(); ++j) {
      const std::uint32_t p = slot_of_[j];
      ids_[p] = ids[order[j]];
      alive_[p] = 1;
      slot(ids_[p], p);
    }
    slot_of_.clear();
    slot_of_.shrink_to_fit();
  }

  void kill(std::size_t p) {
    alive_[p] = 0;
    ++dead_;
    Leaf& leaf = leaves_[p / kLeaf];
    for (auto& dim : leaf.coord) dim[p % kLeaf] = kInf;
  }

  void search(BoundedResult& r, const StoredKey& q) const {
    if (nodes_.empty()) return;
    std::array<float, kKeyDim> cell{};
    search_node(0, q, 0.0f, cell, r);
  }

  void clear() {
    nodes_.clear();
    leaves_.clear();
    ids_.clear();
    alive_.clear();
    slot_of_.clear();
    points_ = 0;
    dead_ = 0;
  }

 private:
  static constexpr float kInf = std::numeric_limits<float>::infinity();
  static constexpr float kSlack = 1.0f + 1.0f / 65536.0f;

  // Inner node: children are the next node (low side) and `right`; the low
  // side's keys have coordinate `dim` ≤ low, the high side's ≥ high. Leaf:
  // dim < 0 and `right` is the leaf's index.
  struct Node {
    float low = 0.0f, high = 0.0f;
    std::int32_t dim = -1;
    std::uint32_t right = 0;
  };
  struct Leaf {
    std::array<float, kKeyDim> lo{}, hi{};
    std::array<std::array<float, kLeaf>, kKeyDim> coord{};  // +∞: empty or removed
  };

  void divide(const std::vector<StoredKey>& keys, std::vector<std::uint32_t>& order, std::size_t b,
              std::size_t e) {
    const std::size_t me = nodes_.size();
    nodes_.emplace_back();
    if (e - b <= kLeaf) {
      const std::size_t li = leaves_.size();
      Leaf& leaf = leaves_.emplace_back();
      for (auto& dim : leaf.coord) dim.fill(kInf);
      leaf.lo.fill(kInf);
      leaf.hi.fill(-kInf);
      for (std::size_t j = b; j < e; ++j) {
        const StoredKey& k = keys[order[j]];
        for (std::size_t d = 0; d < k.size(); ++d) {
          leaf.coord[d][j - b] = k[d];
          leaf.lo[d] = std::min(leaf.lo[d], k[d]);
          leaf.hi[d] = std::max(leaf.hi[d], k[d]);
        }
        slot_of_[j] = static_cast<std::uint32_t>(li * kLeaf + (j - b));
      }
      nodes_[me].right = static_cast<std::uint32_t>(li);
      return;
    }
    // Dimension of largest variance (in double: sums of 10⁵ floats).
    std::array<double, kKeyDim> sum{}, sq{};
    for (std::size_t j = b; j < e; ++j) {
      const StoredKey& k = keys[order[j]];
      for (std::size_t d = 0; d < k.size(); ++d) {
        sum[d] += k[d];
        sq[d] += static_cast<double>(k[d]) * k[d];
      }
    }
    const double n = static_cast<double>(e - b);
    std::size_t dim = 0;
    double best_var = -1.0;
    for (std::size_t d = 0; d < kKeyDim; ++d) {
      const double var = sq[d] / n - (sum[d] / n) * (sum[d] / n);
      if (var > best_var) {
        best_var = var;
        dim = d;
      }
    }
    const auto below = [&](std::uint32_t a, std::uint32_t c) {
      return keys[a][dim] < keys[c][dim];
    };
    const float mean = static_cast<float>(sum[dim] / n);
    auto mid_it = std::partition(order.begin() + static_cast<std::ptrdiff_t>(b),
                                 order.begin() + static_cast<std::ptrdiff_t>(e),
                                 [&](std::uint32_t a) { return keys[a][dim] < mean; });
    std::size_t m = static_cast<std::size_t>(mid_it - order.begin());
    const std::size_t lo = b + (e - b) / 4, hi = e - (e - b) / 4;
    if (m < lo || m > hi) {
      m = std::clamp(m, lo, hi);
      std::nth_element(order.begin() + static_cast<std::ptrdiff_t>(b),
                       order.begin() + static_cast<std::ptrdiff_t>(m),
                       order.begin() + static_cast<std::ptrdiff_t>(e), below);
    }
    float low = -kInf, high = kInf;
    for (std::size_t j = b; j < m; ++j) low = std::max(low, keys[order[j]][dim]);
    for (std::size_t j = m; j < e; ++j) high = std::min(high, keys[order[j]][dim]);
    divide(keys, order, b, m);
    const std::size_t right = nodes_.size();
    divide(keys, order, m, e);
    nodes_[me] = {low, high, static_cast<std::int32_t>(dim), static_cast<std::uint32_t>(right)};
  }

  // `cell[d]`: squared distance from q to the cell along d (split planes
  // crossed on the way down); `lower` their sum.
  void search_node(std::size_t n, const StoredKey& q, float lower, std::array<float, kKeyDim>& cell,
                   BoundedResult& r) const {
    const Node& node = nodes_[n];
    if (node.dim < 0) {
      scan_leaf(node.right, q, r);
      return;
    }
    const std::size_t d = static_cast<std::size_t>(node.dim);
    const float v = q[d];
    const float to_low = v - node.low, to_high = v - node.high;
    std::size_t near = n + 1, far = node.right;
    float cut = to_high * to_high;
    if (to_low + to_high >= 0.0f) {
      std::swap(near, far);
      cut = to_low * to_low;
    }
    search_node(near, q, lower, cell, r);
    const float before = cell[d];
    const float far_lower = lower + cut - before;
    if (far_lower <= r.bound() * kSlack) {
      cell[d] = cut;
      search_node(far, q, far_lower, cell, r);
      cell[d] = before;
    }
  }

  void scan_leaf(std::size_t li, const StoredKey& q, BoundedResult& r) const {
    const Leaf& leaf = leaves_[li];
    float box = 0.0f;
    for (std::size_t d = 0; d < kKeyDim; ++d) {
      const float e = std::max(leaf.lo[d] - q[d], 0.0f) + std::max(q[d] - leaf.hi[d], 0.0f);
      box += e * e;
    }
    float bound = r.bound();
    if (box > bound * kSlack) return;
    // The same float distance as squared_distance(): dimension by dimension
    // from 0, (key − query)² = (query − key)² exactly.
    std::array<float, kLeaf> dist{};
    for (std::size_t d = 0; d < kKeyDim; ++d) {
      const float v = q[d];
      const std::array<float, kLeaf>& c = leaf.coord[d];
      for (std::size_t i = 0; i < kLeaf; ++i) {
        const float e = c[i] - v;
        dist[i] += e * e;
      }
    }
    int any = 0;
    for (std::size_t i = 0; i < kLeaf; ++i) any |= dist[i] <= bound;
    if (!any) return;
    const std::uint64_t* ids = &ids_[li * kLeaf];
    for (std::size_t i = 0; i < kLeaf; ++i) {
      if (dist[i] <= bound) {
        r.insert(dist[i], ids[i]);
        bound = r.bound();
      }
    }
  }

  std::vector<Node> nodes_;
  std::vector<Leaf> leaves_;
  std::vector<std::uint64_t> ids_;  // per slot (leaf * kLeaf + lane)
  std::vector<char> alive_;
  std::vector<std::uint32_t> slot_of_;  // during build only
  std::size_t points_ = 0;
  std::size_t dead_ = 0;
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
// instead of 9.6 µs). `StaticLevel` is the static tree of the bulk and mid
// levels: SoaTreeLevel (`kdtree`) or NanoflannLevel (`nanoflann`).
template <class StaticLevel>
class KdTreeIndex final : public NearestNeighbors {
 public:
  explicit KdTreeIndex(std::string name) : NearestNeighbors(std::move(name)) {}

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
  if (name == "kdtree") return std::make_unique<KdTreeIndex<SoaTreeLevel>>(name);
  if (name == "nanoflann") return std::make_unique<KdTreeIndex<NanoflannLevel>>(name);
  if (name == "linear") return std::make_unique<LinearIndex>();
  throw InputError(
      {}, "knowledge_base.index",
      "unknown nearest-neighbour index '" + name + "' (known: kdtree, nanoflann, linear)");
}

std::vector<std::string> nearest_neighbors_names() {
  return {"kdtree", "nanoflann", "linear"};
}

}  // namespace strata
