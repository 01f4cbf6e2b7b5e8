#pragma once
// What the whole-program tests share: running the built `strata` binary
// (STRATA_BINARY, set by tests/CMakeLists.txt) with its output captured, and a
// scratch folder per test.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace strata::test {

struct Outcome {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh folder named after the running test (and the process, so parallel
// CTest runs never share one), removed at the end.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& prefix) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name) {
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    }
    path_ =
        std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()) + "_" + name);
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& leaf) const { return path_ / leaf; }

 private:
  std::filesystem::path path_;
};

// Runs `env strata ARGS` in `cwd`; stdout and stderr go through files in
// `scratch`. `env` is prepended as shell assignments ("STRATA_EXPERIENCE=...").
// Unless the caller's environment or `env` names one, the experience store
// is a private in-memory one: a test never reads or writes the user's store,
// and runs that use the default store start empty every time.
inline Outcome run_strata(const std::string& args, const std::filesystem::path& scratch,
                          const std::filesystem::path& cwd, const std::string& env = "") {
  const std::filesystem::path out = scratch / "stdout.txt";
  const std::filesystem::path err = scratch / "stderr.txt";
  const std::string cmd =
      "cd '" + cwd.string() + "' && STRATA_EXPERIENCE=\"${STRATA_EXPERIENCE:-:memory:}\" " + env +
      " '" STRATA_BINARY "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  Outcome o;
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = read_file(out);
  o.err = read_file(err);
  return o;
}

}  // namespace strata::test
