// Crash safety of the experience store (issue 16): a writer process that
// stores MPC situations and Q-tables is killed with SIGKILL at random moments;
// every record whose commit it acknowledged must be there afterwards, intact.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "strata/core/error.h"
#include "strata/core/rng.h"
#include "strata/knowledge/experience_store.h"
#include "strata/knowledge/knowledge_store.h"
#include "strata/planning/q_experience.h"

namespace strata {
namespace {

constexpr int kStates = 40;
constexpr int kActions = 5;

std::filesystem::path fresh_store(const char* name) {
  const auto dir = std::filesystem::temp_directory_path() / "strata-crash-test";
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
    std::filesystem::remove(p.string() + suffix);
  }
  return p;
}

// Record i's content is a function of i alone, so the reader can check it.
Situation situation_of(std::uint64_t i) {
  Situation s;
  s.id = i + 1;
  s.robot = Eigen::Vector3d(0.01 * static_cast<double>(i), 1.0, 0.5);
  s.persons.push_back(PersonSnapshot{Eigen::Vector2d(2.0, static_cast<double>(i % 7)),
                                     Eigen::Vector2d(0.1, 0.0), 0.25});
  for (int p = 0; p < 10; ++p) s.reference.emplace_back(0.1 * p, 0.0, 0.0);
  for (int p = 0; p < 10; ++p) s.inputs.emplace_back(0.5, 0.01 * static_cast<double>(i % 13));
  s.cost = static_cast<double>(i);
  return s;
}

std::vector<double> q_table_of(std::uint64_t i) {
  std::vector<double> q(kStates * kActions);
  for (std::size_t k = 0; k < q.size(); ++k) q[k] = -static_cast<double>(i) - 0.001 * k;
  return q;
}

std::string q_key_of(std::uint64_t i) {
  return "crash-" + std::to_string(i);
}

// The writer: records first, first + 1, ...; after each commit returns it
// writes the record's number to the pipe. It never returns.
[[noreturn]] void run_writer(const std::string& path, std::uint64_t first, int ack_fd) {
  try {
    ExperienceStore store(path);
    KnowledgeStore situations(store);
    for (std::uint64_t i = first;; ++i) {
      const Situation s = situation_of(i);
      situations.append(std::span<const Situation>(&s, 1));
      store_q_table(store, q_key_of(i), kStates, kActions, q_table_of(i));
      if (write(ack_fd, &i, sizeof i) != static_cast<ssize_t>(sizeof i)) _exit(3);
    }
  } catch (...) {
    _exit(2);
  }
}

// Reads every acknowledgement the writer sent before it died.
void drain_acks(int fd, std::set<std::uint64_t>& acked) {
  std::uint64_t i = 0;
  for (;;) {
    const ssize_t n = read(fd, &i, sizeof i);
    if (n == static_cast<ssize_t>(sizeof i)) {
      acked.insert(i);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      return;  // EOF: the writer is gone and the pipe is empty
    }
  }
}

std::string integrity_of(const std::string& path) {
  sqlite3* db = nullptr;
  std::string result = "cannot open";
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW) {
      result = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return result;
}

TEST(ExperienceStoreCrash, EveryAcknowledgedRecordSurvivesSigkill) {
  const auto path = fresh_store("kill.sqlite").string();
  Rng rng(16);
  std::set<std::uint64_t> acked;
  std::uint64_t next = 0;
  int kills_mid_run = 0;
  constexpr int kKills = 1000;
  for (int kill = 0; kill < kKills; ++kill) {
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      close(fds[0]);
      run_writer(path, next, fds[1]);
    }
    close(fds[1]);
    // A random moment: after 0 to 5 acknowledged commits (0: while the store
    // opens), then up to 3 ms into the next commit.
    const std::size_t before = acked.size();
    const std::uint64_t wait_for = rng.uniform_index(6);
    for (std::uint64_t k = 0; k < wait_for; ++k) {
      std::uint64_t i = 0;
      if (read(fds[0], &i, sizeof i) != static_cast<ssize_t>(sizeof i)) break;
      acked.insert(i);
    }
    timespec ts{0, static_cast<long>(rng.uniform(0.0, 3000.0)) * 1000};
    nanosleep(&ts, nullptr);
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the writer ended by itself, status " << status;
    drain_acks(fds[0], acked);
    close(fds[0]);
    if (acked.size() > before) ++kills_mid_run;
    if (!acked.empty()) next = *acked.rbegin() + 1;
    if (kill % 100 == 99 || kill == kKills - 1) {
      ASSERT_EQ(integrity_of(path), "ok") << "after kill " << kill;
    }
  }
  ASSERT_GT(acked.size(), 0u);
  // Most kills must land while commits are under way, or the test proves little.
  EXPECT_GT(kills_mid_run, kKills / 2);

  ASSERT_EQ(integrity_of(path), "ok");
  ExperienceStore store(path);
  KnowledgeStore situations(store);
  const std::vector<Situation> stored = situations.read_all();  // throws on a corrupt record
  std::set<std::uint64_t> stored_ids;
  for (const Situation& s : stored) {
    stored_ids.insert(s.id);
    const Situation want = situation_of(s.id - 1);
    EXPECT_EQ(s.robot, want.robot);
    EXPECT_EQ(s.inputs.size(), want.inputs.size());
    EXPECT_EQ(s.cost, want.cost);
  }
  std::size_t lost = 0;
  for (const std::uint64_t i : acked) {
    if (!stored_ids.count(i + 1)) ++lost;
    const auto q = load_q_table(store, q_key_of(i), kStates, kActions);
    if (!q.has_value() || *q != q_table_of(i)) ++lost;
  }
  EXPECT_EQ(lost, 0u) << "of " << acked.size() << " acknowledged records";
  std::printf("crash test: %d kills (%d mid-run), %zu acknowledged records, %zu lost\n", kKills,
              kills_mid_run, acked.size(), lost);
}

TEST(ExperienceStoreCrash, TwoWritersSerialise) {
  const auto path = fresh_store("two.sqlite").string();
  { ExperienceStore init(path); }
  constexpr int kEach = 200;
  pid_t pids[2];
  for (int w = 0; w < 2; ++w) {
    pids[w] = fork();
    ASSERT_GE(pids[w], 0);
    if (pids[w] == 0) {
      try {
        ExperienceStore store(path);
        KnowledgeStore situations(store);
        for (int i = 0; i < kEach; ++i) {
          const Situation s = situation_of(static_cast<std::uint64_t>(w * kEach + i));
          situations.append(std::span<const Situation>(&s, 1));
        }
        _exit(0);
      } catch (const InputError& e) {
        // The only acceptable failure: a clear "busy" message.
        _exit(std::string(e.what()).find("busy") != std::string::npos ? 4 : 5);
      } catch (...) {
        _exit(6);
      }
    }
  }
  int ok = 0;
  for (const pid_t pid : pids) {
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status));
    ASSERT_TRUE(WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 4)
        << "writer status " << WEXITSTATUS(status);
    if (WEXITSTATUS(status) == 0) ++ok;
  }
  EXPECT_EQ(integrity_of(path), "ok");
  ExperienceStore store(path);
  EXPECT_EQ(KnowledgeStore(store).count(), ok * kEach);
}

TEST(ExperienceStoreCrash, NewerSchemaIsRefusedWithItsVersion) {
  const auto path = fresh_store("newer.sqlite").string();
  {
    ExperienceStore store(path);
    store.exec("PRAGMA user_version = " + std::to_string(kExperienceSchemaVersion + 1));
  }
  try {
    ExperienceStore store(path);
    FAIL() << "a store of a newer schema was opened";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("schema version " + std::to_string(kExperienceSchemaVersion + 1)),
              std::string::npos)
        << what;
  }
}

}  // namespace
}  // namespace strata
