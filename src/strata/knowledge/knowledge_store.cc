#include "strata/knowledge/knowledge_store.h"

#include <sqlite3.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "strata/core/error.h"

namespace strata {
namespace {

constexpr double kRecordVersion = 1.0;
constexpr std::size_t kMaxItems = 100000;  // persons / horizon entries in one record

class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &st_, nullptr) != SQLITE_OK) fail();
  }
  ~Stmt() { sqlite3_finalize(st_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  sqlite3_stmt* get() const { return st_; }
  [[noreturn]] void fail() const {
    throw std::runtime_error(std::string("knowledge store: ") + sqlite3_errmsg(db_));
  }
  void done() {
    if (sqlite3_step(st_) != SQLITE_DONE) fail();
    sqlite3_reset(st_);
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* st_ = nullptr;
};

void put(std::vector<double>& v, const Eigen::Ref<const Eigen::VectorXd>& x) {
  for (Eigen::Index i = 0; i < x.size(); ++i) v.push_back(x[i]);
}

}  // namespace

std::vector<std::uint8_t> encode_situation(const Situation& s) {
  std::vector<double> v;
  v.push_back(kRecordVersion);
  put(v, s.robot);
  v.push_back(static_cast<double>(s.persons.size()));
  for (const auto& p : s.persons) {
    put(v, p.position);
    put(v, p.velocity);
    v.push_back(p.radius_m);
  }
  v.push_back(static_cast<double>(s.reference.size()));
  for (const auto& r : s.reference) put(v, r);
  v.push_back(s.has_goal ? 1.0 : 0.0);
  put(v, s.goal);
  v.push_back(static_cast<double>(s.inputs.size()));
  for (const auto& u : s.inputs) put(v, u);
  v.push_back(s.cost);
  std::vector<std::uint8_t> bytes(v.size() * sizeof(double));
  static_assert(std::endian::native == std::endian::little, "records are little-endian");
  std::memcpy(bytes.data(), v.data(), bytes.size());
  return bytes;
}

bool decode_situation(std::span<const std::uint8_t> bytes, Situation& out) {
  if (bytes.size() % sizeof(double) != 0) return false;
  const std::size_t n = bytes.size() / sizeof(double);
  std::size_t i = 0;
  bool ok = true;
  auto next = [&]() -> double {
    if (i >= n) {
      ok = false;
      return 0.0;
    }
    double d;
    std::memcpy(&d, bytes.data() + i * sizeof(double), sizeof(double));
    ++i;
    if (!std::isfinite(d)) ok = false;
    return d;
  };
  auto count = [&]() -> std::size_t {
    const double c = next();
    if (!(c >= 0.0) || c > static_cast<double>(kMaxItems) || c != std::floor(c)) {
      ok = false;
      return 0;
    }
    return static_cast<std::size_t>(c);
  };
  Situation s;
  if (next() != kRecordVersion) return false;
  s.robot = Eigen::Vector3d{next(), next(), next()};
  const std::size_t np = count();
  for (std::size_t p = 0; p < np && ok; ++p) {
    PersonSnapshot ps;
    ps.position = Eigen::Vector2d{next(), next()};
    ps.velocity = Eigen::Vector2d{next(), next()};
    ps.radius_m = next();
    s.persons.push_back(ps);
  }
  const std::size_t nr = count();
  for (std::size_t r = 0; r < nr && ok; ++r)
    s.reference.push_back(Eigen::Vector3d{next(), next(), next()});  // braces: left to right
  const double has_goal = next();
  if (has_goal != 0.0 && has_goal != 1.0) ok = false;  // a flag, written as 0 or 1
  s.has_goal = has_goal == 1.0;
  s.goal = Eigen::Vector2d{next(), next()};
  const std::size_t nu = count();
  for (std::size_t u = 0; u < nu && ok; ++u) s.inputs.push_back(Eigen::Vector2d{next(), next()});
  s.cost = next();
  if (!ok || i != n) return false;
  s.id = out.id;
  out = std::move(s);
  return true;
}

KnowledgeStore::KnowledgeStore(ExperienceStore& store) : store_(&store) {
  store_->exec(
      "CREATE TABLE IF NOT EXISTS kb_situations (id INTEGER PRIMARY KEY, cost REAL NOT NULL, "
      "record BLOB NOT NULL)");
  try {
    store_->exec("SELECT id, cost, record FROM kb_situations LIMIT 0");
  } catch (const std::runtime_error& e) {
    throw InputError({store_->path(), 0, 0}, "kb_situations",
                     std::string("not a Strata knowledge table (") + e.what() + ")");
  }
}

void KnowledgeStore::append(std::span<const Situation> situations) {
  ExperienceStore::Transaction tx(*store_);
  Stmt st(store_->handle(),
          "INSERT OR REPLACE INTO kb_situations (id, cost, record) VALUES (?, ?, ?)");
  for (const Situation& s : situations) {
    const auto bytes = encode_situation(s);
    sqlite3_bind_int64(st.get(), 1, static_cast<sqlite3_int64>(s.id));
    sqlite3_bind_double(st.get(), 2, s.cost);
    sqlite3_bind_blob64(st.get(), 3, bytes.data(), bytes.size(), SQLITE_TRANSIENT);
    st.done();
  }
  tx.commit();
}

void KnowledgeStore::save(const KnowledgeBase& kb) {
  ExperienceStore::Transaction tx(*store_);
  store_->exec("DELETE FROM kb_situations");
  Stmt st(store_->handle(), "INSERT INTO kb_situations (id, cost, record) VALUES (?, ?, ?)");
  for (std::uint64_t id : kb.order()) {
    const Situation* s = kb.find(id);
    if (!s) continue;
    const auto bytes = encode_situation(*s);
    sqlite3_bind_int64(st.get(), 1, static_cast<sqlite3_int64>(id));
    sqlite3_bind_double(st.get(), 2, s->cost);
    sqlite3_bind_blob64(st.get(), 3, bytes.data(), bytes.size(), SQLITE_TRANSIENT);
    st.done();
  }
  tx.commit();
}

std::vector<Situation> KnowledgeStore::read_all() const {
  std::vector<Situation> out;
  Stmt st(store_->handle(), "SELECT id, record FROM kb_situations ORDER BY id");
  int rc;
  while ((rc = sqlite3_step(st.get())) == SQLITE_ROW) {
    Situation s;
    s.id = static_cast<std::uint64_t>(sqlite3_column_int64(st.get(), 0));
    const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(st.get(), 1));
    const std::size_t size = static_cast<std::size_t>(sqlite3_column_bytes(st.get(), 1));
    if (!decode_situation({data, size}, s) || s.id == 0) {
      throw InputError({store_->path(), 0, 0}, "kb_situations",
                       "corrupt situation record (id " + std::to_string(s.id) + ")");
    }
    out.push_back(std::move(s));
  }
  if (rc != SQLITE_DONE) st.fail();
  return out;
}

std::size_t KnowledgeStore::load(KnowledgeBase& kb) const {
  std::vector<Situation> all = read_all();
  for (Situation& s : all) kb.insert(std::move(s));
  return all.size();
}

std::int64_t KnowledgeStore::count() const {
  Stmt st(store_->handle(), "SELECT COUNT(*) FROM kb_situations");
  if (sqlite3_step(st.get()) != SQLITE_ROW) st.fail();
  return sqlite3_column_int64(st.get(), 0);
}

void KnowledgeStore::clear() {
  ExperienceStore::Transaction tx(*store_);
  store_->exec("DELETE FROM kb_situations");
  tx.commit();
}

}  // namespace strata
