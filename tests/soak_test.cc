// Soak (issues 16 and 26): 1000 kitchen missions in one process, each from
// its seed alone (no experience store). The heap in use after the last
// mission must be within 5 % of that after the 100th, and resident memory
// within 10 % (no leak that grows with missions); the last mission's
// trajectory must equal a fresh process's for its seed (no state carried
// from one mission to the next). Both memory figures are taken with nothing
// of the test's own alive (the last trajectory is compared and released
// first), so they are what the library keeps. Label `soak`: not part of
// `make test`; `make soak` runs it (some minutes).

#include <gtest/gtest.h>
#include <malloc.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "strata/executive/mission.h"
#include "strata/scenario/scenario.h"

namespace strata {
namespace {

// STRATA_SOAK_MISSIONS shortens the run for a heap profile of the growth.
const std::uint64_t kMissions = [] {
  const char* n = std::getenv("STRATA_SOAK_MISSIONS");
  return n ? std::max<std::uint64_t>(std::strtoull(n, nullptr, 10), 101) : 1000;
}();
constexpr std::uint64_t kEarly = 100;

std::string trajectory_of(const Scenario& kitchen, std::uint64_t seed) {
  std::ostringstream csv;
  MissionOptions mo;
  mo.seed = seed;
  mo.record_samples = false;
  mo.trajectory_csv = &csv;
  (void)run_mission(kitchen, mo);
  return csv.str();
}

// Bytes the program holds on the heap (glibc: in-use chunks and mmapped ones).
double heap_in_use_mb() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks + m.hblkhd) / 1048576.0;
}

// Resident memory, after the heap has given freed pages back: without the
// trim it is a high-water mark of the largest mission so far, since glibc
// keeps freed pages for reuse.
double resident_mb() {
  malloc_trim(0);
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1048576.0;
}

// The fresh process: this binary again, asked for one mission's trajectory.
std::string fresh_process_trajectory(std::uint64_t seed) {
  const std::string cmd =
      "STRATA_SOAK_ONE=" + std::to_string(seed) + " /proc/" + std::to_string(getpid()) + "/exe";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return {};
  std::string out;
  char buf[65536];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  pclose(pipe);
  return out;
}

TEST(Soak, ThousandMissionsKeepMemoryAndDeterminism) {
  const Scenario kitchen = builtin_kitchen();
  double early_mb = 0.0, early_heap_mb = 0.0;
  std::string last;
  for (std::uint64_t seed = 1; seed <= kMissions; ++seed) {
    if (seed % 100 == 0) {
      std::printf("soak: before mission %llu heap in use %.3f MB\n",
                  static_cast<unsigned long long>(seed), heap_in_use_mb());
    }
    if (seed == kMissions) {
      last = trajectory_of(kitchen, seed);
    } else {
      MissionOptions mo;
      mo.seed = seed;
      mo.record_samples = false;
      (void)run_mission(kitchen, mo);
    }
    if (seed == kEarly) {
      early_mb = resident_mb();
      early_heap_mb = heap_in_use_mb();
    }
  }
  ASSERT_FALSE(last.empty());
  const bool same_as_fresh = last == fresh_process_trajectory(kMissions);
  std::string().swap(last);
  const double late_mb = resident_mb();
  const double late_heap_mb = heap_in_use_mb();
  std::printf(
      "soak: after mission %llu resident %.1f MB, heap in use %.2f MB; after mission %llu "
      "resident %.1f MB (%+.1f %%), heap in use %.2f MB (%+.1f %%)\n",
      static_cast<unsigned long long>(kEarly), early_mb, early_heap_mb,
      static_cast<unsigned long long>(kMissions), late_mb, 100.0 * (late_mb / early_mb - 1.0),
      late_heap_mb, 100.0 * (late_heap_mb / early_heap_mb - 1.0));
  EXPECT_LE(late_mb, 1.10 * early_mb);
  EXPECT_LE(late_heap_mb, 1.05 * early_heap_mb);
  EXPECT_TRUE(same_as_fresh) << "mission " << kMissions << " differs from a fresh process's";
}

}  // namespace
}  // namespace strata

int main(int argc, char** argv) {
  // Stdout carries the fresh process's trajectory: logs go to stderr, warnings only.
  spdlog::set_default_logger(spdlog::stderr_color_mt("strata"));
  spdlog::set_level(spdlog::level::warn);
  if (const char* one = std::getenv("STRATA_SOAK_ONE")) {
    const std::string csv =
        strata::trajectory_of(strata::builtin_kitchen(), std::strtoull(one, nullptr, 10));
    std::fwrite(csv.data(), 1, csv.size(), stdout);
    return 0;
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
