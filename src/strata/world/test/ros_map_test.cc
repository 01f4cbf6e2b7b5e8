#include "strata/world/ros_map.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "strata/core/rng.h"

namespace strata {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// ---- An independent oracle for the shared maps: a few lines that read the
// raw bytes of a P5 file and the two thresholds of its YAML, and count the
// classes with map_server's trinary rule.
struct Counts {
  std::size_t free = 0, occupied = 0, unknown = 0;
  int width = 0, height = 0;
};

double yaml_number(const std::string& yaml, const std::string& key) {
  std::istringstream in(yaml);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + ":", 0) == 0) return std::stod(line.substr(key.size() + 1));
  }
  ADD_FAILURE() << "no " << key;
  return 0.0;
}

Counts oracle_counts(const fs::path& yaml_path, const fs::path& pgm_path) {
  const std::string yaml = slurp(yaml_path), pgm = slurp(pgm_path);
  const double occ = yaml_number(yaml, "occupied_thresh");
  const double fr = yaml_number(yaml, "free_thresh");
  std::size_t pos = 2;  // after "P5"
  int fields[3] = {0, 0, 0};
  for (int& f : fields) {
    while (std::isspace(static_cast<unsigned char>(pgm[pos])) || pgm[pos] == '#') {
      if (pgm[pos] == '#') pos = pgm.find('\n', pos);
      ++pos;
    }
    while (std::isdigit(static_cast<unsigned char>(pgm[pos]))) f = f * 10 + (pgm[pos++] - '0');
  }
  ++pos;  // the single whitespace byte after maxval
  Counts c{.width = fields[0], .height = fields[1]};
  for (std::size_t i = 0; i < static_cast<std::size_t>(c.width) * c.height; ++i) {
    const double p = (255.0 - static_cast<unsigned char>(pgm[pos + i])) / 255.0;
    if (p > occ) {
      ++c.occupied;
    } else if (p < fr) {
      ++c.free;
    } else {
      ++c.unknown;
    }
  }
  return c;
}

void check_shared_map(const std::string& name, int width, int height, double ox, double oy) {
  const fs::path dir = fs::path(STRATA_SHARED_DIR) / "maps";
  if (!fs::exists(dir / (name + ".yaml"))) {
    GTEST_SKIP() << "../shared/maps not found at " << dir << "; skipping";
  }
  const RosMap map = load_ros_map((dir / (name + ".yaml")).string());
  const Counts want = oracle_counts(dir / (name + ".yaml"), dir / (name + ".pgm"));
  EXPECT_EQ(map.grid.width(), width);
  EXPECT_EQ(map.grid.height(), height);
  EXPECT_EQ(want.width, width);
  EXPECT_EQ(want.height, height);
  EXPECT_EQ(map.grid.resolution(), 0.05);
  EXPECT_EQ(map.grid.origin().x, ox);
  EXPECT_EQ(map.grid.origin().y, oy);
  EXPECT_EQ(map.grid.count(CellState::kFree), want.free);
  EXPECT_EQ(map.grid.count(CellState::kOccupied), want.occupied);
  EXPECT_EQ(map.grid.count(CellState::kUnknown), want.unknown);
  EXPECT_GT(want.free, 0u);
  EXPECT_GT(want.occupied, 0u);
  // Print the measured numbers so a reader of the test log sees them.
  std::printf("%s: %d x %d, free %zu, occupied %zu, unknown %zu\n", name.c_str(), width, height,
              want.free, want.occupied, want.unknown);
}

TEST(RosMap, SharedTb3SandboxLoadsWithMapServerCounts) {
  check_shared_map("tb3_sandbox", 384, 384, -10.0, -10.0);
}

TEST(RosMap, SharedDepotLoadsWithMapServerCounts) {
  check_shared_map("depot", 604, 307, 0.0, 0.0);
}

// ---- Synthetic maps, written to a temporary folder.
class SyntheticMap : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("strata_ros_map_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& bytes) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p.string();
  }
  // A map YAML around image `image` with the given thresholds and extras.
  std::string write_yaml(const std::string& name, const std::string& image,
                         const std::string& extra, double occ = 0.6, double fr = 0.2) {
    std::ostringstream y;
    y << "image: " << image << "\nresolution: 0.1\norigin: [1.0, -2.0, 0.0]\n"
      << "occupied_thresh: " << occ << "\nfree_thresh: " << fr << "\n"
      << extra;
    if (extra.find("negate") == std::string::npos) y << "negate: 0\n";
    return write(name, y.str());
  }
  static std::string p5(int w, int h, const std::vector<int>& px, const std::string& header = "") {
    std::string s = "P5\n" + header + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
    for (int v : px) s.push_back(static_cast<char>(v));
    return s;
  }
  fs::path dir_;
};

// With occupied 0.6 and free 0.2: v = 102 gives p = 153/255 = 0.6 exactly and
// v = 204 gives p = 0.2 exactly (both exact in double after rounding).
TEST_F(SyntheticMap, ThresholdsAreExclusiveAtTheirBoundary) {
  write("t.pgm", p5(4, 1, {101, 102, 204, 205}));
  const RosMap m = load_ros_map(write_yaml("t.yaml", "t.pgm", ""));
  EXPECT_EQ(m.grid.at(0, 0), CellState::kOccupied);  // p = 154/255 > 0.6
  EXPECT_EQ(m.grid.at(1, 0), CellState::kUnknown);   // p == occupied_thresh: NOT occupied
  EXPECT_EQ(m.grid.at(2, 0), CellState::kUnknown);   // p == free_thresh: NOT free
  EXPECT_EQ(m.grid.at(3, 0), CellState::kFree);      // p = 50/255 < 0.2
  EXPECT_EQ(m.occupancy, (std::vector<std::int8_t>{100, -1, -1, 0}));
}

TEST_F(SyntheticMap, NegateFlipsTheMeaningOfBrightness) {
  write("t.pgm", p5(5, 1, {0, 153, 154, 51, 50}));
  const RosMap m = load_ros_map(write_yaml("t.yaml", "t.pgm", "negate: 1\n"));
  EXPECT_TRUE(m.metadata.negate);
  // p = v / 255.
  EXPECT_EQ(m.occupancy, (std::vector<std::int8_t>{0, -1, 100, -1, 0}));
  const RosMap b = load_ros_map(write_yaml("b.yaml", "t.pgm", "negate: true\n"));
  EXPECT_EQ(b.occupancy, m.occupancy);
}

TEST_F(SyntheticMap, AsciiAndBinaryWithCommentsGiveTheSameGrid) {
  const std::vector<int> px = {0, 255, 205, 17, 100, 254};
  write("b.pgm", p5(3, 2, px, "# made by hand\n"));
  write("a.pgm",
        "P2\n# comment after the magic\n3 # width, then a comment\n# a full comment line\n2\n"
        "255\n0 255   205\n17\n100 254\n");
  write("c.pgm", "P5 #c\n3#c\n2 255\n" + std::string({0, '\xff', '\xcd', 17, 100, '\xfe'}));
  const RosMap b = load_ros_map(write_yaml("b.yaml", "b.pgm", ""));
  const RosMap a = load_ros_map(write_yaml("a.yaml", "a.pgm", ""));
  const RosMap c = load_ros_map(write_yaml("c.yaml", "c.pgm", ""));
  EXPECT_TRUE(a.image_ascii);
  EXPECT_FALSE(b.image_ascii);
  EXPECT_EQ(a.grid.cells(), b.grid.cells());
  EXPECT_EQ(a.occupancy, b.occupancy);
  EXPECT_EQ(c.grid.cells(), b.grid.cells());
}

TEST_F(SyntheticMap, ImageRowZeroIsTheTopAndOriginIsTheLowerLeftPixel) {
  // 3 x 2 image: only the top-left pixel is black.
  write("t.pgm", p5(3, 2, {0, 255, 255, 255, 255, 255}));
  const RosMap m = load_ros_map(write_yaml("t.yaml", "t.pgm", ""));
  EXPECT_EQ(m.grid.at(0, 1), CellState::kOccupied);  // grid row 1 = image row 0
  EXPECT_EQ(m.grid.at(0, 0), CellState::kFree);
  EXPECT_EQ(m.grid.count(CellState::kOccupied), 1u);
  // origin [1.0, -2.0, 0] is the lower-left corner of cell (0, 0).
  const Vec2 c = m.grid.cell_center(0, 1);
  EXPECT_DOUBLE_EQ(c.x(), 1.05);
  EXPECT_DOUBLE_EQ(c.y(), -1.85);
  EXPECT_EQ(m.grid.state_at({1.01, -1.81}), CellState::kOccupied);
  EXPECT_EQ(m.grid.state_at({1.01, -1.99}), CellState::kFree);
}

TEST_F(SyntheticMap, ImagePathIsRelativeToTheYamlFolder) {
  fs::create_directories(dir_ / "sub" / "img");
  write("sub/img/t.pgm", p5(1, 1, {0}));
  const RosMap m = load_ros_map(write_yaml("sub/t.yaml", "img/t.pgm", ""));
  EXPECT_EQ(m.metadata.image_path, (dir_ / "sub" / "img" / "t.pgm").string());
  EXPECT_EQ(m.grid.at(0, 0), CellState::kOccupied);
  // An absolute path is taken as is.
  const RosMap abs = load_ros_map(write_yaml("abs.yaml", (dir_ / "sub/img/t.pgm").string(), ""));
  EXPECT_EQ(abs.grid.at(0, 0), CellState::kOccupied);
}

TEST_F(SyntheticMap, ScaleModeKeepsGradedValuesBetweenTheThresholds) {
  // p: 1, 0.6 (= occupied), 77/255, 0.2 (= free), 0.
  write("t.pgm", p5(5, 1, {0, 102, 178, 204, 255}));
  const RosMap m = load_ros_map(write_yaml("t.yaml", "t.pgm", "mode: scale\n"));
  EXPECT_EQ(m.metadata.mode, MapMode::kScale);
  // 1 + floor(98 * ratio): ratio 1 → 99; (77/255 - 0.2) / 0.4 = 0.2549 → 25; ratio 0 → 1.
  EXPECT_EQ(m.occupancy, (std::vector<std::int8_t>{100, 99, 25, 1, 0}));
  const std::array<CellState, 5> want = {CellState::kOccupied, CellState::kUnknown,
                                         CellState::kUnknown, CellState::kUnknown,
                                         CellState::kFree};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(m.grid.at(i, 0), want[i]) << i;
}

TEST_F(SyntheticMap, RawModeStoresTheSampleAndClassifiesItAgainstTheThresholds) {
  write("t.pgm", p5(6, 1, {0, 19, 20, 61, 100, 101}));
  const RosMap m = load_ros_map(write_yaml("t.yaml", "t.pgm", "mode: raw\n", 0.6, 0.2));
  EXPECT_EQ(m.occupancy, (std::vector<std::int8_t>{0, 19, 20, 61, 100, -1}));
  // q = value / 100: 0.19 < 0.2 free; 0.2 is not free; 0.61 > 0.6 occupied.
  const std::array<CellState, 6> want = {CellState::kFree,     CellState::kFree,
                                         CellState::kUnknown,  CellState::kOccupied,
                                         CellState::kOccupied, CellState::kUnknown};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(m.grid.at(i, 0), want[i]) << i;
  // With negate the stored value is 255 - v.
  write("n.pgm", p5(4, 1, {255, 200, 155, 154}));
  const RosMap n = load_ros_map(write_yaml("n.yaml", "n.pgm", "mode: raw\nnegate: 1\n"));
  EXPECT_EQ(n.occupancy, (std::vector<std::int8_t>{0, 55, 100, -1}));
}

TEST_F(SyntheticMap, SixteenBitSamplesUseTheirMaxval) {
  std::string s = "P5\n3 1\n65535\n";
  for (int v : {0, 32768, 65535}) {
    s.push_back(static_cast<char>(v >> 8));
    s.push_back(static_cast<char>(v & 0xff));
  }
  write("t.pgm", s);
  const RosMap m = load_ros_map(write_yaml("t.yaml", "t.pgm", "", 0.65, 0.196));
  EXPECT_EQ(m.image_maxval, 65535);
  EXPECT_EQ(m.occupancy, (std::vector<std::int8_t>{100, -1, 0}));
}

TEST_F(SyntheticMap, UnknownKeysAreIgnoredWithAWarning) {
  write("t.pgm", p5(1, 1, {255}));
  const RosMap m = load_ros_map(write_yaml("t.yaml", "t.pgm", "occupied_threshold: 0.3\n"));
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("occupied_threshold: not a map_server key, ignored (did you mean "
                               "'occupied_thresh'?)"),
            std::string::npos)
      << m.warnings[0];
}

// Each case: the YAML text, and the exact error, with `@` standing for the
// YAML path.
struct BadYaml {
  const char* yaml;
  const char* message;
};

TEST_F(SyntheticMap, BadYamlGivesOneLineWithPosition) {
  write("t.pgm", p5(1, 1, {255}));
  const BadYaml cases[] = {
      {"image: t.pgm\nresolution: -1\n",
       "@:2:13: resolution: must be positive (metres per cell), found '-1'"},
      {"image: t.pgm\nresolution: .nan\n",
       "@:2:13: resolution: must be a finite number, found '.nan'"},
      {"image: t.pgm\nresolution: fast\n", "@:2:13: resolution: must be a number, found 'fast'"},
      {"resolution: 0.05\n", "@:1:1: image: missing required key"},
      {"image: t.pgm\nresolution: 0.05\nresolution: 0.1\n",
       "@:3:1: resolution: duplicate key (first on line 2)"},
      {"- 1\n- 2\n",
       "@:1:1: a map file must be a YAML mapping with keys image, resolution, origin, "
       "negate, occupied_thresh, free_thresh, found a list"},
      {"image: [t.pgm\n", "@:2:1: invalid YAML: end of sequence flow not found"},
  };
  for (const auto& c : cases) {
    const std::string path = write("bad.yaml", c.yaml);
    std::string want = c.message;
    want.replace(want.find('@'), 1, path);
    try {
      load_ros_map(path);
      ADD_FAILURE() << "no error for " << c.yaml;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), want);
    }
  }
  const BadYaml tail_cases[] = {
      {"image: t.pgm\nresolution: 0.05\norigin: [0, 0]\nnegate: 0\noccupied_thresh: "
       "0.65\nfree_thresh: 0.2\n",
       "@:3:9: origin: must be a list of 3 numbers [x, y, yaw], found 2 elements"},
      {"image: t.pgm\nresolution: 0.05\norigin: [0, y, 0]\nnegate: 0\noccupied_thresh: "
       "0.65\nfree_thresh: 0.2\n",
       "@:3:13: origin: y must be a number, found 'y'"},
      {"image: t.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 2\noccupied_thresh: "
       "0.65\nfree_thresh: 0.2\n",
       "@:4:9: negate: must be 0 or 1, found '2'"},
      {"image: t.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: "
       "1.5\nfree_thresh: 0.2\n",
       "@:5:18: occupied_thresh: must be in [0, 1], found '1.5'"},
      {"image: t.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: "
       "0.65\nfree_thresh: 0.65\n",
       "@:6:14: free_thresh: must be less than occupied_thresh (0.65), found '0.65'"},
      {"image: t.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: "
       "0.65\nfree_thresh: 0.2\nmode: binary\n",
       "@:7:7: mode: must be trinary, scale or raw, found 'binary'"},
      {"image: nothere.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: "
       "0.65\nfree_thresh: 0.2\n",
       "@:1:8: image: cannot open '#/nothere.pgm': No such file or directory"},
  };
  for (const auto& c : tail_cases) {
    const std::string path = write("bad.yaml", c.yaml);
    std::string want = c.message;
    want.replace(want.find('@'), 1, path);
    if (const auto h = want.find('#'); h != std::string::npos) want.replace(h, 1, dir_.string());
    try {
      load_ros_map(path);
      ADD_FAILURE() << "no error for " << c.yaml;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), want);
    }
  }
}

TEST_F(SyntheticMap, BadImagesNameTheImageAndThePosition) {
  const std::string yaml =
      "image: i.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.2\n";
  const std::string y = write("m.yaml", yaml);
  const std::string img = (dir_ / "i.pgm").string();
  const std::pair<std::string, std::string> cases[] = {
      {"P6\n1 1\n255\n\x01\x02\x03",
       ":1:1: image: not a PGM or PNG image: expected magic P5 (binary) or P2 (ASCII), or the "
       "PNG signature, found 'P6'"},
      {"\x89PNG\r\n",
       ":1:1: image: not a PGM or PNG image: expected magic P5 (binary) or P2 (ASCII), or the "
       "PNG signature, found a PNG signature cut short"},
      {"P5\n# c\n4 x\n255\n",
       ":3:3: image: expected the height (a non-negative integer), found 'x'"},
      {"P5\n0 4\n255\n", ":2:1: image: width must be positive, found 0"},
      {"P5\n30000 4\n255\n", ":2:1: image: 30000 x 4 pixels is above the cap of 20000 per side"},
      {"P5\n10000 10000\n255\n",
       ":2:1: image: 10000 x 10000 pixels is above the cap of 67108864 cells"},
      {"P5\n2 2\n70000\n", ":3:1: image: maxval must be 1..65535, found 70000"},
      {"P5\n2 2\n255\nabc",
       ": image: truncated pixel data: expected 4 bytes for 2 x 2 pixels, found 3"},
      {"P5\n2 2\n", ": image: truncated file: expected maxval, found the end"},
      {"P2\n2 2\n255\n1 2\n3\n", ": image: truncated pixel data: expected 4 values, found 3"},
      {"P2\n2 2\n255\n1 2\n3 256\n", ":5:3: image: pixel value 256 exceeds maxval 255"},
      {"P2\n2 2\n255\n1 2\n3 z\n",
       ":5:3: image: expected a pixel value (a non-negative integer), found 'z'"},
      {"P5\n1 1\n10\n\x0b", ": image: pixel (0, 0) value 11 exceeds maxval 10"},
      {"",
       ":1:1: image: not a PGM or PNG image: expected magic P5 (binary) or P2 (ASCII), or the "
       "PNG signature, found an empty file"},
  };
  for (const auto& [bytes, tail] : cases) {
    write("i.pgm", bytes);
    try {
      load_ros_map(y);
      ADD_FAILURE() << "no error for " << bytes;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), img + tail);
    }
  }
}

TEST(RosMapFromImage, RejectsAnInconsistentImage) {
  RosMapMetadata meta;
  meta.resolution = 0.05;
  PgmImage img{.width = 2, .height = 2, .maxval = 255, .ascii = false, .samples = {0, 1, 2}};
  EXPECT_THROW(ros_map_from_image(meta, img), std::invalid_argument);
  img.samples = {0, 1, 2, 256};
  EXPECT_THROW(ros_map_from_image(meta, img), std::invalid_argument);
  img.samples = {0, 1, 2, 255};
  EXPECT_EQ(ros_map_from_image(meta, img).grid.count(CellState::kOccupied), 3u);
}

// Robustness: random byte edits of a valid map (image and YAML) either load
// or throw InputError; nothing else escapes and nothing crashes.
TEST_F(SyntheticMap, MutatedFilesLoadOrThrowInputError) {
  const std::string pgm5 = p5(6, 4, {0, 10, 100, 200, 254, 255, 0, 10, 100, 200, 254, 255,
                                     1, 2,  3,   4,   5,   6,   7, 8,  9,   10,  11,  12},
                              "# c\n");
  const std::string pgm2 = "P2\n# c\n3 2\n255\n0 10 100\n200 254 255\n";
  const std::string yaml =
      "image: i.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: scale\n";
  const std::string alphabet = std::string("0123456789 \n#-.:[],Pe\xff") + '\0' + "abc";
  Rng rng(2026);
  auto mutate = [&](std::string s) {
    const int edits = 1 + static_cast<int>(rng.uniform_index(4));
    for (int e = 0; e < edits && !s.empty(); ++e) {
      const std::size_t at = rng.uniform_index(s.size());
      switch (rng.uniform_index(3)) {
        case 0:
          s[at] = alphabet[rng.uniform_index(alphabet.size())];
          break;
        case 1:
          s.erase(at, 1 + rng.uniform_index(3));
          break;
        default:
          s.insert(at, 1, alphabet[rng.uniform_index(alphabet.size())]);
      }
    }
    return s;
  };
  int loaded = 0, rejected = 0;
  for (int i = 0; i < 300; ++i) {
    const int which = static_cast<int>(rng.uniform_index(3));
    write("i.pgm", which == 0 ? mutate(pgm5) : which == 1 ? mutate(pgm2) : pgm5);
    const std::string y = write("m.yaml", which == 2 ? mutate(yaml) : yaml);
    try {
      const RosMap m = load_ros_map(y);
      EXPECT_EQ(m.occupancy.size(), m.grid.size());
      ++loaded;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
      ++rejected;
    }
  }
  EXPECT_GT(loaded, 0);
  EXPECT_GT(rejected, 0);
}

// The shipped malformed files (tests/data/bad/map_*.yaml) carry their
// expected message on the first line; the library gives exactly that message.
TEST(RosMapBadFiles, ShippedBadMapsGiveTheirExpectedMessage) {
  const fs::path src(STRATA_SOURCE_DIR);
  // The messages use paths relative to the source dir; the guard restores
  // the working directory even when an assertion returns early.
  struct Cwd {
    fs::path old = fs::current_path();
    ~Cwd() { fs::current_path(old); }
  } cwd;
  fs::current_path(src);
  int checked = 0;
  for (const auto& e : fs::directory_iterator("tests/data/bad")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("map_", 0) != 0 || e.path().extension() != ".yaml") continue;
    std::ifstream in(e.path());
    std::string first;
    std::getline(in, first);
    ASSERT_EQ(first.rfind("# expect: ", 0), 0u) << name;
    const std::string want = first.substr(10);
    const std::string rel = "tests/data/bad/" + name;
    try {
      load_ros_map(rel);
      ADD_FAILURE() << "no error for " << rel;
    } catch (const InputError& err) {
      EXPECT_EQ(std::string(err.what()), want) << rel;
    }
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

// A device has no size to check and may never end: it is refused at once.
TEST(RosMapBadFiles, ADeviceIsNotReadAsAMapFile) {
  try {
    load_ros_map("/dev/zero");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/dev/zero: cannot open map file: not a regular file");
  }
}

}  // namespace
}  // namespace strata
