#pragma once
/// @file
/// The control layer's knowledge base (SPEC §1.3): situations θ stored after
/// each optimisation, retrieved by similarity (situation.h) through a
/// nearest-neighbour index (nearest_neighbors.h). At capacity the oldest
/// situation is evicted (first in, first out). Persistence is separate
/// (knowledge_store.h). Not thread-safe.

#include <cstdint>
#include <deque>
#include <memory>
#include <span>
#include <unordered_map>

#include "strata/knowledge/knowledge_config.h"
#include "strata/knowledge/nearest_neighbors.h"
#include "strata/knowledge/situation.h"

namespace strata {

class KnowledgeBase {
 public:
  /// Throws InputError for an unknown index name.
  explicit KnowledgeBase(const KnowledgeConfig& config);

  /// Stores a copy of `s` (persons canonicalised, a fresh id unless s.id is
  /// non-zero and unused); evicts the oldest at capacity. Returns the id.
  std::uint64_t insert(Situation s);
  /// The k nearest stored situations within max_distance (ascending) into
  /// `out`; returns how many. Does not allocate.
  std::size_t lookup(const SituationKey& key, double max_distance, std::span<Neighbor> out) const;
  /// The stored situation of an id; nullptr if absent (evicted).
  const Situation* find(std::uint64_t id) const;

  SituationKey key_of(const Situation& s) const { return situation_key(s, config_.weights); }
  std::size_t size() const { return by_id_.size(); }
  std::size_t capacity() const { return static_cast<std::size_t>(config_.capacity); }
  std::uint64_t evictions() const { return evictions_; }
  const KnowledgeConfig& config() const { return config_; }
  void clear();

  /// Ids in insertion order (oldest first).
  const std::deque<std::uint64_t>& order() const { return order_; }

 private:
  KnowledgeConfig config_;
  std::unique_ptr<NearestNeighbors> index_;
  std::unordered_map<std::uint64_t, Situation> by_id_;
  std::deque<std::uint64_t> order_;
  std::uint64_t next_id_ = 1;
  std::uint64_t evictions_ = 0;
};

}  // namespace strata
