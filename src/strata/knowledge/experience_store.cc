#include "strata/knowledge/experience_store.h"

#include <sqlite3.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "strata/core/error.h"

namespace strata {
namespace {

class Statement {
 public:
  Statement(sqlite3* db, const char* sql) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) {
      throw std::runtime_error(std::string("experience store: ") + sqlite3_errmsg(db));
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return stmt_; }
  void bind_text(int i, std::string_view s) {
    sqlite3_bind_text(stmt_, i, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
  }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace

ExperienceStore::ExperienceStore(const std::string& path) : path_(path) {
  if (path != ":memory:") {
    const auto parent = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  }
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError({path, 0, 0}, "", "cannot open experience store: " + why);
  }
  sqlite3_busy_timeout(db_, kBusyTimeoutMs);
  try {
    exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=FULL");
    exec(
        "CREATE TABLE IF NOT EXISTS blobs (kind TEXT NOT NULL, key TEXT NOT NULL, "
        "value BLOB NOT NULL, PRIMARY KEY (kind, key))");
    // A table of that name from another program: its columns are not ours.
    exec("SELECT kind, key, value FROM blobs LIMIT 0");
    check_schema_version();
  } catch (const InputError&) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  } catch (const std::runtime_error& e) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError({path, 0, 0}, "", std::string("not a usable experience store: ") + e.what());
  }
}

ExperienceStore::~ExperienceStore() {
  sqlite3_close(db_);
}

void ExperienceStore::check_schema_version() {
  Statement st(db_, "PRAGMA user_version");
  const int version = sqlite3_step(st.get()) == SQLITE_ROW ? sqlite3_column_int(st.get(), 0) : 0;
  if (version > kExperienceSchemaVersion) {
    throw InputError({path_, 0, 0}, "",
                     "experience store has schema version " + std::to_string(version) +
                         ", newer than this strata's (" + std::to_string(kExperienceSchemaVersion) +
                         "): use the strata that wrote it, or another store");
  }
  // Stores from before versioning (0) hold the same tables: mark them current.
  if (version < kExperienceSchemaVersion) {
    exec("PRAGMA user_version = " + std::to_string(kExperienceSchemaVersion));
  }
}

void ExperienceStore::exec(const std::string& sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    // The busy timeout has run out: another process holds the write lock.
    if ((rc & 0xff) == SQLITE_BUSY) {
      throw InputError({path_, 0, 0}, "",
                       "experience store is busy: another strata process has held its write "
                       "lock for more than " +
                           std::to_string(kBusyTimeoutMs / 1000) + " s");
    }
    throw std::runtime_error("experience store: " + msg);
  }
}

void ExperienceStore::put_blob(std::string_view kind, std::string_view key,
                               const std::vector<std::uint8_t>& bytes) {
  Transaction tx(*this);
  Statement st(db_, "INSERT OR REPLACE INTO blobs (kind, key, value) VALUES (?, ?, ?)");
  st.bind_text(1, kind);
  st.bind_text(2, key);
  // An empty vector's data() may be null, which SQLite binds as NULL, not as
  // an empty blob.
  if (bytes.empty()) {
    sqlite3_bind_zeroblob(st.get(), 3, 0);
  } else {
    sqlite3_bind_blob64(st.get(), 3, bytes.data(), bytes.size(), SQLITE_TRANSIENT);
  }
  if (sqlite3_step(st.get()) != SQLITE_DONE) {
    throw std::runtime_error(std::string("experience store: ") + sqlite3_errmsg(db_));
  }
  tx.commit();
}

std::optional<std::vector<std::uint8_t>> ExperienceStore::get_blob(std::string_view kind,
                                                                   std::string_view key) const {
  Statement st(db_, "SELECT value FROM blobs WHERE kind = ? AND key = ?");
  st.bind_text(1, kind);
  st.bind_text(2, key);
  if (sqlite3_step(st.get()) != SQLITE_ROW) return std::nullopt;
  const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(st.get(), 0));
  const int n = sqlite3_column_bytes(st.get(), 0);
  return std::vector<std::uint8_t>(p, p + n);
}

std::int64_t ExperienceStore::count_blobs(std::string_view kind) const {
  Statement st(db_, kind.empty() ? "SELECT COUNT(*) FROM blobs"
                                 : "SELECT COUNT(*) FROM blobs WHERE kind = ?");
  if (!kind.empty()) st.bind_text(1, kind);
  if (sqlite3_step(st.get()) != SQLITE_ROW) return 0;
  return sqlite3_column_int64(st.get(), 0);
}

void ExperienceStore::clear_blobs(std::string_view kind) {
  Statement st(db_, kind.empty() ? "DELETE FROM blobs" : "DELETE FROM blobs WHERE kind = ?");
  if (!kind.empty()) st.bind_text(1, kind);
  if (sqlite3_step(st.get()) != SQLITE_DONE) {
    throw std::runtime_error(std::string("experience store: ") + sqlite3_errmsg(db_));
  }
}

ExperienceStore::Transaction::Transaction(ExperienceStore& store) : store_(&store) {
  store_->exec("BEGIN IMMEDIATE");
}

ExperienceStore::Transaction::~Transaction() {
  if (!done_) {
    char* err = nullptr;
    sqlite3_exec(store_->db_, "ROLLBACK", nullptr, nullptr, &err);
    sqlite3_free(err);
  }
}

void ExperienceStore::Transaction::commit() {
  store_->exec("COMMIT");
  done_ = true;
}

std::string default_experience_path() {
  if (const char* env = std::getenv("STRATA_EXPERIENCE"); env && *env) return env;
  std::string base;
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg) {
    base = xdg;
  } else if (const char* home = std::getenv("HOME"); home && *home) {
    base = std::string(home) + "/.local/share";
  } else {
    throw InputError({}, "--experience",
                     "neither XDG_DATA_HOME nor HOME is set; give --experience PATH or "
                     "--no-experience");
  }
  return base + "/strata/experience.sqlite";
}

}  // namespace strata
