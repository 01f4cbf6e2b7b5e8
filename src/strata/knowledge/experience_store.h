#pragma once
/// @file
/// The project's SQLite experience store, shared by the planning layer
/// (learned Q-tables per map, robot and goal) and the control layer's
/// knowledge base (MPC situations). One file, WAL journal, synchronous=FULL:
/// a write that returned has reached the disk.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

struct sqlite3;

namespace strata {

/// The layout of the store's tables, kept in SQLite's `user_version`. A store
/// with a higher version was written by a newer Strata and is refused.
inline constexpr int kExperienceSchemaVersion = 1;

class ExperienceStore {
 public:
  /// How long a write waits for another process's transaction to end.
  static constexpr int kBusyTimeoutMs = 5000;

  /// Opens (creating if needed) the store at `path`; ":memory:" for a private
  /// in-memory store. Throws InputError if the file cannot be opened or is not
  /// a Strata store, or if its schema version is newer than
  /// kExperienceSchemaVersion. Two processes may share one store: their
  /// writes serialise; one that waits longer than kBusyTimeoutMs for the
  /// other's lock throws InputError ("busy").
  explicit ExperienceStore(const std::string& path);
  ~ExperienceStore();
  ExperienceStore(const ExperienceStore&) = delete;
  ExperienceStore& operator=(const ExperienceStore&) = delete;

  /// Stores `bytes` under (kind, key), replacing an older value, in one transaction.
  void put_blob(std::string_view kind, std::string_view key,
                const std::vector<std::uint8_t>& bytes);
  std::optional<std::vector<std::uint8_t>> get_blob(std::string_view kind,
                                                    std::string_view key) const;
  /// Number of blobs of a kind; all kinds for an empty kind.
  std::int64_t count_blobs(std::string_view kind = {}) const;
  /// Removes every blob of a kind (all kinds for an empty kind).
  void clear_blobs(std::string_view kind = {});

  /// Runs SQL that returns no rows (schema of a client's own table); throws
  /// std::runtime_error with SQLite's message on failure.
  void exec(const std::string& sql);

  /// RAII transaction: commits in commit(), rolls back if destroyed before.
  class Transaction {
   public:
    explicit Transaction(ExperienceStore& store);
    ~Transaction();
    Transaction(const Transaction&) = delete;
    Transaction& operator=(const Transaction&) = delete;
    void commit();

   private:
    ExperienceStore* store_;
    bool done_ = false;
  };

  /// The raw connection, for clients that keep their own tables (the
  /// knowledge base); the store keeps ownership.
  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }

 private:
  void check_schema_version();

  std::string path_;
  sqlite3* db_ = nullptr;
};

/// Where runs keep their experience: $STRATA_EXPERIENCE if set, else
/// $XDG_DATA_HOME/strata/experience.sqlite, else
/// $HOME/.local/share/strata/experience.sqlite (the XDG base directory
/// default); never the working folder. Throws InputError when neither
/// XDG_DATA_HOME nor HOME is set.
std::string default_experience_path();

}  // namespace strata
