#include "strata/knowledge/experience_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <functional>
#include <string>

#include "strata/core/error.h"
#include "strata/knowledge/knowledge_store.h"

namespace strata {
namespace {

std::filesystem::path temp_store(const char* name) {
  auto p = std::filesystem::temp_directory_path() / "strata-test" / name;
  std::filesystem::remove_all(p.parent_path() / name);
  std::filesystem::remove(p.string() + "-wal");
  std::filesystem::remove(p.string() + "-shm");
  return p;
}

TEST(ExperienceStore, BlobsSurviveReopening) {
  const auto path = temp_store("blobs.sqlite");
  {
    ExperienceStore store(path.string());
    store.put_blob("q_table", "kitchen/table", {1, 2, 3});
    store.put_blob("q_table", "kitchen/table", {4, 5});
    store.put_blob("other", "x", {9});
  }
  ExperienceStore store(path.string());
  ASSERT_TRUE(store.get_blob("q_table", "kitchen/table").has_value());
  EXPECT_EQ(*store.get_blob("q_table", "kitchen/table"), (std::vector<std::uint8_t>{4, 5}));
  EXPECT_FALSE(store.get_blob("q_table", "missing").has_value());
  EXPECT_EQ(store.count_blobs("q_table"), 1);
  EXPECT_EQ(store.count_blobs(), 2);
  store.clear_blobs("q_table");
  EXPECT_EQ(store.count_blobs(), 1);
}

TEST(ExperienceStore, UncommittedTransactionRollsBack) {
  ExperienceStore store(":memory:");
  store.exec("CREATE TABLE t (x INTEGER)");
  {
    ExperienceStore::Transaction tx(store);
    store.exec("INSERT INTO t VALUES (1)");
  }
  {
    ExperienceStore::Transaction tx(store);
    store.exec("INSERT INTO t VALUES (2)");
    tx.commit();
  }
  store.put_blob("k", "n", {static_cast<std::uint8_t>(0)});
  EXPECT_EQ(store.count_blobs("k"), 1);
}

TEST(ExperienceStore, RejectsAFileThatIsNotAStore) {
  const auto path = temp_store("garbage.sqlite");
  std::filesystem::create_directories(path.parent_path());
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fputs("this is not an SQLite database, just some text that is long enough......", f);
    std::fclose(f);
  }
  EXPECT_THROW(ExperienceStore{path.string()}, InputError);
}

// A valid SQLite file with the store's table names but another program's
// columns is bad input, not an internal error.
void make_foreign_database(const std::filesystem::path& path, const char* sql) {
  std::filesystem::create_directories(path.parent_path());
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
}

std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

TEST(ExperienceStore, RejectsForeignTablesOfTheSameNames) {
  const auto blobs = temp_store("foreign_blobs.sqlite");
  make_foreign_database(blobs, "CREATE TABLE blobs (x INTEGER)");
  EXPECT_EQ(input_error_of([&] {
              ExperienceStore s(blobs.string());
            }).rfind(blobs.string() + ": not a usable experience store: ", 0),
            0u);

  const auto kb = temp_store("foreign_kb.sqlite");
  make_foreign_database(kb, "CREATE TABLE kb_situations (id INTEGER PRIMARY KEY, foo TEXT)");
  ExperienceStore store(kb.string());
  EXPECT_EQ(input_error_of([&] {
              KnowledgeStore k(store);
            }).rfind(kb.string() + ": kb_situations: not a Strata knowledge table", 0),
            0u);
}

}  // namespace
}  // namespace strata
