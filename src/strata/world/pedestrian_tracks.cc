#include "strata/world/pedestrian_tracks.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string_view>
#include <unordered_map>

#include "strata/core/error.h"

namespace strata {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string fmt2(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

struct Parser {
  std::string source;
  int line = 0;

  [[noreturn]] void fail(const std::string& field, const std::string& message) const {
    throw InputError({source, line, 0}, field, message);
  }

  int integer(std::string_view text, const char* field) const {
    int v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
      fail(field, "must be an integer, found '" + std::string(text) + "'");
    }
    return v;
  }

  double number(std::string_view text, const char* field) const {
    double v = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size() ||
        !std::isfinite(v)) {
      fail(field, "must be a finite number, found '" + std::string(text) + "'");
    }
    return v;
  }
};

}  // namespace

int PedestrianTracks::index_of(int id) const {
  const auto it = std::lower_bound(tracks.begin(), tracks.end(), id,
                                   [](const PedestrianTrack& t, int v) { return t.id < v; });
  return it != tracks.end() && it->id == id ? static_cast<int>(it - tracks.begin()) : -1;
}

PedestrianTracks parse_pedestrian_tracks(std::istream& in, const std::string& source,
                                         const TrackFileOptions& options) {
  Parser p{source};
  if (!(options.frame_s > 0.0) || !std::isfinite(options.frame_s)) {
    throw InputError({}, "frame_s", "must be a positive number of seconds");
  }
  if (!(options.max_speed_mps > 0.0) || !std::isfinite(options.max_speed_mps)) {
    throw InputError({}, "max_speed_mps", "must be a positive speed");
  }
  static constexpr std::array<const char*, 4> kColumns = {"frame", "id", "x_m", "y_m"};
  std::array<std::size_t, 4> column{};
  bool have_header = false;
  std::size_t min_fields = 0;

  struct Last {
    int frame;
    Vec2 position;
    int line;
  };
  std::unordered_map<int, Last> last;  // per person id
  std::map<int, PedestrianTrack> by_id;
  PedestrianTracks out;
  out.source = source;
  out.frame_s = options.frame_s;
  int previous_frame = 0, previous_frame_line = 0;
  std::string text;
  while (std::getline(in, text)) {
    ++p.line;
    const std::string_view line = trim(text);
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string_view> fields = split(line);
    if (!have_header) {
      for (std::size_t c = 0; c < kColumns.size(); ++c) {
        const auto it = std::find(fields.begin(), fields.end(), std::string_view(kColumns[c]));
        if (it == fields.end()) {
          p.fail("header", std::string("missing column '") + kColumns[c] +
                               "' (the header must name frame, id, x_m, y_m)");
        }
        column[c] = static_cast<std::size_t>(it - fields.begin());
        min_fields = std::max(min_fields, column[c] + 1);
      }
      have_header = true;
      continue;
    }
    if (fields.size() < min_fields) {
      p.fail("row", "expected " + std::to_string(min_fields) + " fields, found " +
                        std::to_string(fields.size()));
    }
    const int frame = p.integer(fields[column[0]], "frame");
    const int id = p.integer(fields[column[1]], "id");
    const Vec2 q(p.number(fields[column[2]], "x_m"), p.number(fields[column[3]], "y_m"));
    if (frame < 0) p.fail("frame", "must not be negative, found " + std::to_string(frame));
    if (out.rows > 0 && frame < previous_frame) {
      p.fail("frame", "frame " + std::to_string(frame) + " after frame " +
                          std::to_string(previous_frame) + " on line " +
                          std::to_string(previous_frame_line) + " (rows must be in frame order)");
    }
    if (out.rows == 0 || frame != previous_frame) {
      previous_frame_line = p.line;
      ++out.frames;
    }
    previous_frame = frame;
    const auto seen = last.find(id);
    if (seen != last.end()) {
      const Last& l = seen->second;
      if (l.frame == frame) {
        p.fail("id", "person " + std::to_string(id) + " appears twice in frame " +
                         std::to_string(frame) + " (first on line " + std::to_string(l.line) + ")");
      }
      const double dt = (frame - l.frame) * options.frame_s;
      const double speed = (q - l.position).norm() / dt;
      if (speed > options.max_speed_mps) {
        p.fail("position", "person " + std::to_string(id) + " moves " +
                               fmt2((q - l.position).norm()) + " m from frame " +
                               std::to_string(l.frame) + " (line " + std::to_string(l.line) +
                               ") in " + fmt2(dt) + " s: " + fmt2(speed) +
                               " m/s, faster than max_speed_mps " + fmt2(options.max_speed_mps));
      }
    }
    last[id] = {frame, q, p.line};
    PedestrianTrack& t = by_id[id];
    t.id = id;
    t.frames.push_back(frame);
    t.positions.push_back(q);
    if (out.rows == 0) out.first_frame = frame;
    out.last_frame = frame;
    ++out.rows;
  }
  if (in.bad()) throw InputError({source, 0, 0}, "", "read error");
  if (!have_header) {
    throw InputError({source, std::max(p.line, 1), 0}, "header",
                     "missing (the file must start with a header naming frame, id, x_m, y_m)");
  }
  out.tracks.reserve(by_id.size());
  for (auto& [id, t] : by_id) out.tracks.push_back(std::move(t));
  return out;
}

PedestrianTracks load_pedestrian_tracks(const std::string& path, const TrackFileOptions& options) {
  std::ifstream in(path);
  if (!in) throw InputError({path, 0, 0}, "", "cannot open file");
  return parse_pedestrian_tracks(in, path, options);
}

bool track_position_at(const PedestrianTrack& track, double frame, Vec2& out, int max_gap) {
  if (track.frames.empty() || !std::isfinite(frame)) return false;
  if (frame < track.first_frame() || frame > track.last_frame()) return false;
  const auto it = std::lower_bound(track.frames.begin(), track.frames.end(), frame,
                                   [](int f, double v) { return f < v; });
  const std::size_t hi = static_cast<std::size_t>(it - track.frames.begin());
  if (track.frames[hi] == frame) {
    out = track.positions[hi];
    return true;
  }
  const std::size_t lo = hi - 1;  // hi > 0: frame > first_frame()
  const int gap = track.frames[hi] - track.frames[lo];
  if (gap > max_gap) return false;
  const double s = (frame - track.frames[lo]) / gap;
  out = (1.0 - s) * track.positions[lo] + s * track.positions[hi];
  return true;
}

}  // namespace strata
