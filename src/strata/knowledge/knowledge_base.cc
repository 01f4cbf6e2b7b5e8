#include "strata/knowledge/knowledge_base.h"

#include <algorithm>

namespace strata {

KnowledgeBase::KnowledgeBase(const KnowledgeConfig& config)
    : config_(config), index_(make_nearest_neighbors(config.index)) {
  config_.capacity = std::max(config_.capacity, 1);
}

std::uint64_t KnowledgeBase::insert(Situation s) {
  canonicalize(s);
  if (s.id == 0 || by_id_.count(s.id)) s.id = next_id_;
  next_id_ = std::max(next_id_, s.id + 1);
  while (by_id_.size() >= capacity() && !order_.empty()) {
    const std::uint64_t old = order_.front();
    order_.pop_front();
    index_->remove(old);
    by_id_.erase(old);
    ++evictions_;
  }
  const std::uint64_t id = s.id;
  index_->add(id, key_of(s));
  order_.push_back(id);
  by_id_.emplace(id, std::move(s));
  return id;
}

std::size_t KnowledgeBase::lookup(const SituationKey& key, double max_distance,
                                  std::span<Neighbor> out) const {
  return index_->nearest(key, max_distance, out);
}

const Situation* KnowledgeBase::find(std::uint64_t id) const {
  auto it = by_id_.find(id);
  return it == by_id_.end() ? nullptr : &it->second;
}

void KnowledgeBase::clear() {
  index_->clear();
  by_id_.clear();
  order_.clear();
}

}  // namespace strata
