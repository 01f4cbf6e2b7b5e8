#include "strata/world/pedestrian_tracks.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "strata/core/error.h"

namespace strata {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::string& text, const TrackFileOptions& o = {}) {
  std::istringstream in(text);
  try {
    parse_pedestrian_tracks(in, "t.csv", o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(PedestrianTracks, ParsesRowsIntoTracksOrderedById) {
  std::istringstream in(
      "# a comment\n"
      "frame,id,x_m,y_m\n"
      "0,7,1.0,2.0\n"
      "0,3,0.0,0.0\n"
      "\n"
      "1,7,1.4,2.0\n"
      "3,7,2.2,2.0\n");
  const PedestrianTracks t = parse_pedestrian_tracks(in, "t.csv");
  ASSERT_EQ(t.tracks.size(), 2u);
  EXPECT_EQ(t.rows, 4);
  EXPECT_EQ(t.frames, 3);
  EXPECT_EQ(t.first_frame, 0);
  EXPECT_EQ(t.last_frame, 3);
  EXPECT_EQ(t.tracks[0].id, 3);
  EXPECT_EQ(t.tracks[1].id, 7);
  EXPECT_EQ(t.tracks[1].frames, (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(t.index_of(7), 1);
  EXPECT_EQ(t.index_of(5), -1);
  Vec2 q;
  // Frame 2 is a gap of two frames: refused with max_gap 1, interpolated with 2.
  EXPECT_FALSE(track_position_at(t.tracks[1], 2.0, q));
  ASSERT_TRUE(track_position_at(t.tracks[1], 2.0, q, 2));
  EXPECT_NEAR(q.x(), 1.8, 1e-12);
  ASSERT_TRUE(track_position_at(t.tracks[1], 0.5, q));
  EXPECT_NEAR(q.x(), 1.2, 1e-12);
  EXPECT_FALSE(track_position_at(t.tracks[1], 3.5, q));
}

TEST(PedestrianTracks, ColumnsMayComeInAnyOrderWithExtraColumns) {
  std::istringstream in("y_m,note,x_m,id,frame\n2.0,a,1.0,4,10\n");
  const PedestrianTracks t = parse_pedestrian_tracks(in, "t.csv");
  ASSERT_EQ(t.tracks.size(), 1u);
  EXPECT_EQ(t.tracks[0].id, 4);
  EXPECT_EQ(t.tracks[0].frames[0], 10);
  EXPECT_EQ(t.tracks[0].positions[0], Vec2(1.0, 2.0));
}

TEST(PedestrianTracks, BadInputNamesFileLineAndWhatIsWrong) {
  EXPECT_EQ(error_of("frame,id,x\n"),
            "t.csv:1: header: missing column 'x_m' (the header must name frame, id, x_m, y_m)");
  EXPECT_EQ(error_of("frame,id,x_m,y_m\n0,1,inf,0\n"),
            "t.csv:2: x_m: must be a finite number, found 'inf'");
  EXPECT_EQ(error_of("frame,id,x_m,y_m\n0,1,1,zero\n"),
            "t.csv:2: y_m: must be a finite number, found 'zero'");
  EXPECT_EQ(error_of("frame,id,x_m,y_m\n0,1,1,1\n0,1,1,1\n"),
            "t.csv:3: id: person 1 appears twice in frame 0 (first on line 2)");
  EXPECT_EQ(error_of("frame,id,x_m,y_m\n4,1,1,1\n3,2,1,1\n"),
            "t.csv:3: frame: frame 3 after frame 4 on line 2 (rows must be in frame order)");
  EXPECT_EQ(error_of("frame,id,x_m,y_m\n-1,1,1,1\n"),
            "t.csv:2: frame: must not be negative, found -1");
  // 1.3 m in 0.4 s is 3.25 m/s; over a gap of two frames it is a walk.
  EXPECT_EQ(error_of("frame,id,x_m,y_m\n0,1,0,0\n1,1,1.3,0\n"),
            "t.csv:3: position: person 1 moves 1.30 m from frame 0 (line 2) in 0.40 s: 3.25 m/s, "
            "faster than max_speed_mps 3.00");
  EXPECT_EQ(error_of("frame,id,x_m,y_m\n0,1,0,0\n2,1,1.3,0\n"), "no error");
  EXPECT_EQ(
      error_of("frame,id,x_m,y_m\n0,1,0,0\n1,1,1.3,0\n", {.frame_s = 0.4, .max_speed_mps = 4.0}),
      "no error");
  EXPECT_EQ(error_of(""),
            "t.csv:1: header: missing (the file must start with a header naming "
            "frame, id, x_m, y_m)");
  EXPECT_EQ(error_of("frame,id,x_m,y_m\n0,1,0,0\n", {.frame_s = 0.0, .max_speed_mps = 3.0}),
            "frame_s: must be a positive number of seconds");
}

TEST(PedestrianTracks, AMissingFileIsBadInput) {
  try {
    load_pedestrian_tracks("no/such/tracks.csv");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "no/such/tracks.csv: cannot open file");
  }
}

// The repository's copies of the two recorded scenes load at the default
// limits (the README's counts: 389 and 148 persons, 1168 and 872 frames).
TEST(PedestrianTracks, TheShippedScenesLoad) {
  const fs::path dir = fs::path(STRATA_SOURCE_DIR) / "data" / "pedestrians";
  const PedestrianTracks hotel = load_pedestrian_tracks((dir / "eth_hotel.csv").string());
  EXPECT_EQ(hotel.tracks.size(), 389u);
  EXPECT_EQ(hotel.frames, 1168);
  const PedestrianTracks zara = load_pedestrian_tracks((dir / "ucy_zara01.csv").string());
  EXPECT_EQ(zara.tracks.size(), 148u);
  EXPECT_EQ(zara.frames, 872);
}

// tests/data/bad/tracks_*.csv carry their expected message on the first line.
TEST(PedestrianTracks, ShippedBadTrackFilesGiveTheirExpectedMessage) {
  struct Cwd {
    fs::path old = fs::current_path();
    ~Cwd() { fs::current_path(old); }
  } cwd;
  fs::current_path(STRATA_SOURCE_DIR);
  int checked = 0;
  for (const auto& e : fs::directory_iterator("tests/data/bad")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("tracks_", 0) != 0 || e.path().extension() != ".csv") continue;
    std::ifstream in(e.path());
    std::string first;
    std::getline(in, first);
    ASSERT_EQ(first.rfind("# expect: ", 0), 0u) << name;
    const std::string rel = "tests/data/bad/" + name;
    try {
      load_pedestrian_tracks(rel);
      ADD_FAILURE() << "no error for " << rel;
    } catch (const InputError& err) {
      EXPECT_EQ(std::string(err.what()), first.substr(10)) << rel;
    }
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

}  // namespace
}  // namespace strata
