#pragma once
/// @file
/// Persistence of the knowledge base in the experience store's SQLite file
/// (table `kb_situations`, one row per situation: id and a versioned binary
/// record). Writes run in one transaction each; the store sets WAL and
/// synchronous=FULL, so a save that returned survives a crash. A second run
/// that loads the store starts with the first run's experience.

#include <cstdint>
#include <span>
#include <vector>

#include "strata/knowledge/experience_store.h"
#include "strata/knowledge/knowledge_base.h"

namespace strata {

class KnowledgeStore {
 public:
  /// Creates the table if needed. The store is borrowed and must outlive this.
  explicit KnowledgeStore(ExperienceStore& store);

  /// Replaces the stored situations by the base's, in one transaction.
  void save(const KnowledgeBase& kb);
  /// Adds (or replaces by id) situations, in one transaction.
  void append(std::span<const Situation> situations);
  /// Inserts every stored situation into `kb`, oldest id first (so the
  /// base's eviction keeps the newest); returns how many were read. Throws
  /// InputError naming the store file and the row for a corrupt record.
  std::size_t load(KnowledgeBase& kb) const;
  /// All stored situations, oldest id first (same checks as load()).
  std::vector<Situation> read_all() const;
  std::int64_t count() const;
  void clear();

 private:
  ExperienceStore* store_;
};

/// The binary record of one situation (little-endian doubles after a
/// version tag); decode returns false for a malformed record.
std::vector<std::uint8_t> encode_situation(const Situation& s);
bool decode_situation(std::span<const std::uint8_t> bytes, Situation& out);

}  // namespace strata
