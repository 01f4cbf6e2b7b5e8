#include "strata/scenario/scenario.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "strata/core/number_text.h"
#include "strata/scenario/yaml_field.h"
#include "strata/world/connectivity.h"
#include "strata/world/ros_map.h"

namespace strata {
namespace {

namespace fs = std::filesystem;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxLengthM = 1000.0;  // any map side, shape or route coordinate span

// Two decimals for lengths of a room; magnitudes no map has (a resolution of
// 1e300) in short scientific form rather than hundreds of digits.
std::string metres(double v) {
  return std::abs(v) < 1e9 ? fmt::format("{:.2f}", v) : fmt::format("{:.3g}", v);
}

std::string point_text(const Vec2& p) {
  return fmt::format("({}, {})", metres(p.x()), metres(p.y()));
}

// A positive number no larger than `max` (zero and negative sizes are rejected).
double positive(const YamlField& f, double max) {
  const double v = f.as_double();
  if (!(v > 0.0)) f.fail("must be positive, got " + format_number(v));
  if (v > max) f.fail("must be at most " + format_number(max) + ", got " + format_number(v));
  return v;
}

double positive_or_default(const YamlField& f, double max, double fallback) {
  return f.present() ? positive(f, max) : fallback;
}

// An acceleration limit: positive, or `.inf` (YAML's infinity) for the
// paper's robot that changes its input at once. No finite upper bound: a
// large limit is a stiff base, not an error.
double rate_limit_or_default(const YamlField& f, double fallback) {
  if (!f.present()) return fallback;
  if (f.is_scalar() && f.node().Tag() != "!") {  // "!": a quoted string
    const std::string& text = f.node().Scalar();
    std::string word;
    for (char c : text) word += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const bool negative = !word.empty() && word[0] == '-';
    if (!word.empty() && (word[0] == '+' || word[0] == '-')) word.erase(0, 1);
    const bool dotted = !word.empty() && word[0] == '.';
    if (dotted) word.erase(0, 1);
    if (word == "inf" || word == "infinity" || word == "nan") {
      if (dotted && word == "inf" && !negative) return std::numeric_limits<double>::infinity();
      f.fail("must be positive or .inf, got '" + one_line(text) + "'");
    }
  }
  const double v = f.as_double();
  if (!(v > 0.0)) f.fail("must be positive or .inf, got " + format_number(v));
  return v;
}

// A pose {x, y, phi} or {x, y, yaw}; φ is the paper's heading, yaw REP-103's.
Pose2 read_pose(const YamlField& f) {
  f.require_map();
  f.check_keys({"x", "y", "phi", "yaw"});
  Pose2 pose;
  pose.x = f.required("x").as_double();
  pose.y = f.required("y").as_double();
  const YamlField phi = f["phi"];
  const YamlField yaw = f["yaw"];
  if (phi.present() && yaw.present()) f.fail_at_key("yaw", "give either phi or yaw, not both");
  if (phi.present()) {
    pose.phi = wrap_angle(phi.as_double());
  } else if (yaw.present()) {
    pose.phi = phi_from_yaw(yaw.as_double());
  } else {
    f.fail("missing heading: give phi (the paper's, from +y) or yaw (REP-103, from +x)");
  }
  return pose;
}

// Bounding box of a shape, for the "entirely outside the map" check.
void bounds_of(const Shape& shape, Vec2* lo, Vec2* hi) {
  std::vector<Vec2> points;
  if (const auto* r = std::get_if<Rectangle>(&shape)) {
    points = rectangle_corners(*r);
  } else if (const auto* c = std::get_if<Circle>(&shape)) {
    points = {c->center - Vec2(c->radius, c->radius), c->center + Vec2(c->radius, c->radius)};
  } else {
    points = std::get<Polygon>(shape).vertices;
  }
  *lo = Vec2(kInf, kInf);
  *hi = Vec2(-kInf, -kInf);
  for (const Vec2& p : points) {
    *lo = lo->cwiseMin(p);
    *hi = hi->cwiseMax(p);
  }
}

double polygon_area(const std::vector<Vec2>& v) {
  double twice = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec2& a = v[i];
    const Vec2& b = v[(i + 1) % v.size()];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * std::abs(twice);
}

std::size_t cells_along(double length_m, double resolution_m) {
  return static_cast<std::size_t>(std::ceil(length_m / resolution_m * (1.0 - 1e-9)));
}

// Names that end up in folder names and CSV headers.
bool is_plain_name(const std::string& name) {
  const bool safe = std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
  return safe && !name.empty() && name.front() != '.' && name.size() <= 100;
}

class Loader {
 public:
  Loader(std::string file, fs::path base_dir)
      : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

  Scenario load(const std::string& text) {
    const YamlField root(parse_yaml_document(text, file_), file_);
    root.require_map();
    root.check_keys({"name", "duration_s", "seed", "map", "places", "robot", "persons", "crowd",
                     "sensing", "tasks", "planning", "control", "knowledge_base", "executive",
                     "adaptation"});
    sc_.source = file_;
    read_name(root.required("name"));
    if (root["duration_s"].present()) sc_.duration_s = positive(root["duration_s"], 86400.0);
    if (root["seed"].present()) sc_.seed = root["seed"].as_uint64();
    read_params(root["planning"], sc_.planning);
    if (sc_.planning.integration_steps() > kMaxIntegrationStepsPerPrimitive) {
      const YamlField planning = root["planning"];
      const YamlField dt = planning["integration_dt_s"];
      (dt.present() ? dt : planning["primitive_time_s"])
          .fail(fmt::format("{:.0f} integration steps per primitive (primitive_time_s / "
                            "integration_dt_s), more than {:.0f}",
                            sc_.planning.integration_steps(), kMaxIntegrationStepsPerPrimitive));
    }
    read_params(root["control"], sc_.control);
    read_params(root["knowledge_base"], sc_.knowledge_base);
    if (sc_.duration_s / sc_.control.dt_s > kMaxSimulationSteps) {
      root["duration_s"].fail(fmt::format("{} s at control.dt_s = {} s is more than {:.0f} steps",
                                          format_number(sc_.duration_s),
                                          format_number(sc_.control.dt_s), kMaxSimulationSteps));
    }
    read_robot(root.required("robot"));
    const YamlField map = root.required("map");
    read_map(map);
    read_places(root.required("places"));
    read_persons(root["persons"]);
    read_crowd(root["crowd"]);
    read_sensing(root["sensing"]);
    read_tasks(root["tasks"]);
    const YamlField adaptation = root["adaptation"];
    if (adaptation.present()) {
      adaptation.require_map();
      sc_.adaptation = adaptation.node();
    }
    const YamlField executive = root["executive"];
    if (executive.present()) {
      executive.require_map();
      sc_.executive = executive.node();
    }
    note_unused(root);
    build_world(map);
    check_geometry();
    return std::move(sc_);
  }

 private:
  // Keys that `run` would silently ignore, so that `validate` can say so.
  void note_unused(const YamlField& root) {
    auto note = [&](const YamlField& f, const std::string& why) {
      sc_.unused.push_back(format_input_error(f.location(), f.path(), why));
    };
    const YamlField duration = root["duration_s"];
    if (!sc_.tasks.empty() && duration.present()) {
      note(duration,
           "unused by a mission (run, campaign): a scenario with tasks runs until they are done "
           "or executive.max_mission_s has passed; duration_s limits a scenario without tasks");
    }
    const YamlField executive = root["executive"];
    if (sc_.tasks.empty() && executive.present() && executive["max_mission_s"].present()) {
      note(executive["max_mission_s"],
           "unused: a scenario without tasks runs for duration_s; max_mission_s limits a "
           "mission");
    }
  }

  void read_name(const YamlField& f) {
    const std::string name = f.as_string();
    if (!is_plain_name(name)) {
      f.fail("must be 1 to 100 letters, digits, '_', '-' or '.' (not first), got '" + name + "'");
    }
    sc_.name = name;
  }

  void read_robot(const YamlField& f) {
    f.require_map();
    f.check_keys({"radius", "speed", "turn_rate", "slow_radius", "accel_limit", "turn_accel_limit",
                  "start"});
    RobotParams& r = sc_.robot;
    r.radius_m = positive_or_default(f["radius"], 5.0, r.radius_m);
    if (const YamlField s = f["speed"]; s.present()) {
      const auto [lo, hi] = s.as_interval({-10.0, 10.0});
      if (lo > 0.0)
        s.at(0).fail("must be <= 0 so that the robot can stop, got " + format_number(lo));
      if (!(hi > 0.0)) s.at(1).fail("must be positive, got " + format_number(hi));
      r.speed_min_m_s = lo;
      r.speed_max_m_s = hi;
    }
    if (const YamlField t = f["turn_rate"]; t.present()) {
      const auto [lo, hi] = t.as_interval({-20.0, 20.0});
      if (!(lo < 0.0)) t.at(0).fail("must be negative, got " + format_number(lo));
      if (!(hi > 0.0)) t.at(1).fail("must be positive, got " + format_number(hi));
      r.turn_rate_min_rad_s = lo;
      r.turn_rate_max_rad_s = hi;
    }
    if (const YamlField s = f["slow_radius"]; s.present()) {
      r.slow_radius_m = s.as_double({0.0, 100.0});
    }
    r.accel_limit_m_s2 = rate_limit_or_default(f["accel_limit"], r.accel_limit_m_s2);
    r.turn_accel_limit_rad_s2 =
        rate_limit_or_default(f["turn_accel_limit"], r.turn_accel_limit_rad_s2);
    start_field_ = f.required("start");
    sc_.robot_start = read_pose(*start_field_);
  }

  void read_map(const YamlField& f) {
    f.require_map();
    f.check_keys({"size", "resolution", "origin", "border_walls", "shapes", "map_yaml"});
    const YamlField map_yaml = f["map_yaml"];
    if (map_yaml.present()) {
      for (const char* other : {"size", "resolution", "origin", "border_walls", "shapes"}) {
        if (f[other].node().IsDefined()) f.fail_at_key(other, "not allowed together with map_yaml");
      }
      const std::string rel = map_yaml.as_string();
      const fs::path path = fs::path(rel).is_absolute() ? fs::path(rel) : base_dir_ / rel;
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) {
        map_yaml.fail("map file not found: '" + path.lexically_normal().string() + "'");
      }
      sc_.map_yaml_path = path.lexically_normal().string();
      return;
    }
    const YamlField size = f.required("size");
    if (!size.is_sequence() || size.size() != 2) size.fail("expected [width, height]");
    const Vec2 size_m(positive(size.at(0), kMaxLengthM), positive(size.at(1), kMaxLengthM));
    const YamlField res = f.required("resolution");
    const double resolution = res.as_double({0.005, 1.0});
    extent_.size_m = size_m;
    extent_.resolution_m = resolution;
    if (f["origin"].present()) {
      const Vec2 o = f["origin"].as_vec2();
      extent_.origin = GridOrigin{o.x(), o.y(), 0.0};
    }
    // Caps before anything is allocated.
    const std::size_t nx = cells_along(size_m.x(), resolution);
    const std::size_t ny = cells_along(size_m.y(), resolution);
    if (nx > static_cast<std::size_t>(kMaxGridSide) ||
        ny > static_cast<std::size_t>(kMaxGridSide) || nx * ny > kMaxGridCells) {
      size.fail(
          fmt::format("{} x {} cells at resolution {} m exceed the cap ({} per side, {} in all)",
                      nx, ny, format_number(resolution), kMaxGridSide, kMaxGridCells));
    }
    const Vec2 lo(extent_.origin.x, extent_.origin.y);
    const Vec2 hi = lo + size_m;
    if (const YamlField walls = f["border_walls"]; walls.present()) {
      border_m_ = walls.as_double({0.0, 0.5 * std::min(size_m.x(), size_m.y())});
      if (border_m_ > 0.0 && border_m_ < resolution) {
        walls.fail("thinner than one cell (" + format_number(resolution) +
                   " m) would mark no cell");
      }
    }
    if (border_m_ > 0.0) {
      const double t = border_m_;
      const Vec2 c = 0.5 * (lo + hi);
      sc_.shapes.push_back(
          {"border_south", Rectangle{{c.x(), lo.y() + t / 2}, {size_m.x(), t}, 0.0}});
      sc_.shapes.push_back(
          {"border_north", Rectangle{{c.x(), hi.y() - t / 2}, {size_m.x(), t}, 0.0}});
      sc_.shapes.push_back(
          {"border_west", Rectangle{{lo.x() + t / 2, c.y()}, {t, size_m.y()}, 0.0}});
      sc_.shapes.push_back(
          {"border_east", Rectangle{{hi.x() - t / 2, c.y()}, {t, size_m.y()}, 0.0}});
    }
    const YamlField shapes = f["shapes"];
    if (!shapes.present()) return;
    shapes.require_sequence(kMaxShapes);
    for (std::size_t i = 0; i < shapes.size(); ++i) {
      ShapeSpec spec = read_shape(shapes.at(i));
      Vec2 slo, shi;
      bounds_of(spec.shape, &slo, &shi);
      if (shi.x() <= lo.x() || shi.y() <= lo.y() || slo.x() >= hi.x() || slo.y() >= hi.y()) {
        shapes.at(i).fail("lies entirely outside the map " + point_text(lo) + " .. " +
                          point_text(hi));
      }
      sc_.shapes.push_back(std::move(spec));
    }
  }

  static ShapeSpec read_shape(const YamlField& f) {
    f.require_map();
    const YamlField type = f.required("type");
    const std::string kind = type.as_string();
    ShapeSpec spec;
    if (kind == "rectangle") {
      f.check_keys({"name", "type", "center", "size", "yaw"});
      Rectangle r;
      r.center = f.required("center").as_vec2();
      const YamlField size = f.required("size");
      if (!size.is_sequence() || size.size() != 2) size.fail("expected [length, width]");
      r.size = Vec2(positive(size.at(0), kMaxLengthM), positive(size.at(1), kMaxLengthM));
      if (f["yaw"].present()) r.yaw = f["yaw"].as_double({-100.0, 100.0});
      spec.shape = r;
    } else if (kind == "circle") {
      f.check_keys({"name", "type", "center", "radius"});
      Circle c;
      c.center = f.required("center").as_vec2();
      c.radius = positive(f.required("radius"), kMaxLengthM);
      spec.shape = c;
    } else if (kind == "polygon") {
      f.check_keys({"name", "type", "points"});
      const YamlField points = f.required("points");
      points.require_sequence(kMaxPolygonPoints);
      if (points.size() < 3) {
        points.fail("a polygon needs at least 3 points, got " + std::to_string(points.size()));
      }
      Polygon p;
      for (std::size_t i = 0; i < points.size(); ++i) p.vertices.push_back(points.at(i).as_vec2());
      if (!(polygon_area(p.vertices) > 1e-12)) points.fail("the polygon has zero area");
      spec.shape = std::move(p);
    } else {
      const std::vector<std::string> kinds = {"rectangle", "circle", "polygon"};
      const std::string hint = did_you_mean(kind, kinds);
      type.fail("unknown shape type '" + kind + "'" +
                (hint.empty() ? " (rectangle, circle or polygon)" : hint));
    }
    if (f["name"].present()) spec.name = f["name"].as_string();
    return spec;
  }

  void read_places(const YamlField& f) {
    f.require_map();
    if (f.size() == 0) f.fail("at least one place is needed");
    if (f.size() > kMaxPlaces)
      f.fail("too many places (at most " + std::to_string(kMaxPlaces) + ")");
    std::vector<std::string> seen;
    for (auto it = f.node().begin(); it != f.node().end(); ++it) {
      if (!it->first.IsScalar() || it->first.Scalar().empty())
        f.fail("place names must be plain names");
      const std::string name = it->first.Scalar();
      if (std::find(seen.begin(), seen.end(), name) != seen.end()) {
        // fail_at_key finds the first occurrence; point at this one.
        throw InputError({file_, it->first.Mark().line + 1, it->first.Mark().column + 1},
                         one_line(f.path() + "." + name, 200), "duplicate place name");
      }
      seen.push_back(name);
      place_fields_.push_back(f[name]);
      sc_.places.push_back({name, read_pose(f[name])});
    }
  }

  void read_persons(const YamlField& f) {
    if (!f.present()) return;
    f.require_sequence(kMaxPersons);
    for (std::size_t i = 0; i < f.size(); ++i) {
      const YamlField p = f.at(i);
      p.require_map();
      p.check_keys({"name", "radius", "route", "loop", "speed", "dwell", "skip_probability",
                    "turn_back_probability", "pace_change_mean_s", "model", "sees_robot",
                    "alert_distance_m"});
      PersonSpec spec;
      const YamlField name = p.required("name");
      spec.name = name.as_string();
      if (!is_plain_name(spec.name)) {
        name.fail("must be 1 to 100 letters, digits, '_', '-' or '.' (not first), got '" +
                  spec.name + "'");
      }
      for (const PersonSpec& other : sc_.persons) {
        if (other.name == spec.name) name.fail("duplicate person name '" + spec.name + "'");
      }
      spec.radius_m = positive_or_default(p["radius"], 2.0, spec.radius_m);
      const YamlField route = p.required("route");
      route.require_sequence(kMaxRouteWaypoints);
      if (route.size() < 2) {
        route.fail("a route needs at least 2 waypoints, got " + std::to_string(route.size()));
      }
      for (std::size_t k = 0; k < route.size(); ++k) spec.route.push_back(route.at(k).as_vec2());
      if (p["loop"].present()) spec.loop = p["loop"].as_bool();
      if (const YamlField s = p["speed"]; s.present()) {
        const auto [lo, hi] = s.as_interval({0.0, 3.0});
        if (!(lo > 0.0)) s.at(0).fail("must be positive, got " + format_number(lo));
        spec.speed_min_m_s = lo;
        spec.speed_max_m_s = hi;
      }
      if (const YamlField d = p["dwell"]; d.present()) {
        const auto [lo, hi] = d.as_interval({0.0, 3600.0});
        spec.dwell_min_s = lo;
        spec.dwell_max_s = hi;
      }
      if (p["skip_probability"].present()) {
        spec.skip_probability = p["skip_probability"].as_double({0.0, 1.0});
      }
      if (const YamlField t = p["turn_back_probability"]; t.present()) {
        spec.turn_back_probability = t.as_double({0.0, 1.0});
      }
      if (spec.skip_probability + spec.turn_back_probability > 1.0) {
        p["turn_back_probability"].fail("skip_probability + turn_back_probability exceeds 1");
      }
      if (p["pace_change_mean_s"].present()) {
        spec.pace_change_mean_s = p["pace_change_mean_s"].as_double({0.0, 3600.0});
      }
      if (const YamlField m = p["model"]; m.present()) {
        spec.model = m.as_string();
        const std::vector<std::string> names = route_person_model_names();
        if (spec.model == kRecordedPersonModel) {
          m.fail(fmt::format(
              "'{}' replays the tracks of a crowd: block; a persons: entry walks its route "
              "(one of: {})",
              spec.model, fmt::join(names, ", ")));
        }
        if (std::find(names.begin(), names.end(), spec.model) == names.end()) {
          m.fail(fmt::format("unknown person model '{}' (one of: {})", spec.model,
                             fmt::join(names, ", ")));
        }
      }
      if (p["sees_robot"].present()) spec.sees_robot = p["sees_robot"].as_double({0.0, 1.0});
      if (p["alert_distance_m"].present()) {
        spec.alert_distance_m = p["alert_distance_m"].as_double({0.0, 100.0});
      }
      person_fields_.push_back(p);
      sc_.persons.push_back(std::move(spec));
    }
  }

  void read_crowd(const YamlField& f) {
    if (!f.present()) return;
    f.require_map();
    f.check_keys({"tracks", "frame_s", "max_speed_mps", "transform", "start_s", "ids", "radius"});
    TrackFileOptions options;
    if (f["frame_s"].present()) options.frame_s = positive(f["frame_s"], 60.0);
    if (f["max_speed_mps"].present()) options.max_speed_mps = positive(f["max_speed_mps"], 100.0);
    const YamlField tracks = f.required("tracks");
    const std::string rel = tracks.as_string();
    const fs::path path = fs::path(rel).is_absolute() ? fs::path(rel) : base_dir_ / rel;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      tracks.fail("tracks file not found: '" + path.lexically_normal().string() + "'");
    }
    CrowdSpec crowd;
    // Problems inside the tracks file are reported at their line there.
    crowd.tracks = load_pedestrian_tracks(path.lexically_normal().string(), options);
    if (crowd.tracks.tracks.empty()) tracks.fail("the tracks file has no tracks");
    std::string stem = path.stem().string();
    for (char& c : stem) {
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
    }
    crowd.name_prefix = stem.substr(0, 80);
    if (const YamlField t = f["transform"]; t.present()) {
      t.require_map();
      t.check_keys({"x", "y", "theta"});
      if (t["x"].present()) crowd.transform.x = t["x"].as_double({-kMaxLengthM, kMaxLengthM});
      if (t["y"].present()) crowd.transform.y = t["y"].as_double({-kMaxLengthM, kMaxLengthM});
      if (t["theta"].present()) crowd.transform.theta = t["theta"].as_double({-100.0, 100.0});
    }
    if (const YamlField s = f["start_s"]; s.present()) {
      const double v = s.as_double();
      if (v < crowd.first_s() || v > crowd.last_s()) {
        s.fail(fmt::format("must lie within the recording, {} .. {} s, got {}",
                           format_number(crowd.first_s()), format_number(crowd.last_s()),
                           format_number(v)));
      }
      crowd.start_s = v;
    }
    if (const YamlField ids = f["ids"]; ids.present()) {
      if (ids.is_scalar()) {
        if (ids.node().Scalar() != "all") ids.fail("expected 'all' or a list of track ids");
      } else {
        ids.require_sequence(crowd.tracks.tracks.size());
        if (ids.size() == 0) ids.fail("an empty list replays no one (give 'all' or track ids)");
        for (std::size_t i = 0; i < ids.size(); ++i) {
          const int id = ids.at(i).as_int();
          if (crowd.tracks.index_of(id) < 0) {
            ids.at(i).fail(fmt::format("no track with id {} in '{}'", id, crowd.tracks.source));
          }
          if (std::find(crowd.ids.begin(), crowd.ids.end(), id) != crowd.ids.end()) {
            ids.at(i).fail(fmt::format("track id {} is listed twice", id));
          }
          crowd.ids.push_back(id);
        }
      }
    }
    crowd.radius_m = positive_or_default(f["radius"], 2.0, crowd.radius_m);
    for (const PedestrianTrack* t : crowd.selected()) {
      const std::string name = crowd.person_name(t->id);
      for (const PersonSpec& p : sc_.persons) {
        if (p.name == name) {
          tracks.fail(fmt::format("track {} would be a person named '{}', as a persons: entry is",
                                  t->id, name));
        }
      }
    }
    crowd_field_ = f;
    sc_.crowd = std::move(crowd);
  }

  void read_sensing(const YamlField& f) {
    if (!f.present()) return;
    f.check_keys({"measurement_noise"});
    if (f["measurement_noise"].present()) {
      sc_.measurement_noise_m = f["measurement_noise"].as_double({0.0, 1.0});
    }
  }

  void read_tasks(const YamlField& f) {
    if (!f.present()) return;
    f.require_sequence(kMaxTasks);
    std::vector<std::string> names;
    for (const PlaceSpec& p : sc_.places) names.push_back(p.name);
    for (std::size_t i = 0; i < f.size(); ++i) {
      const YamlField t = f.at(i);
      t.require_map();
      t.check_keys({"object", "from", "to"});
      TaskSpec task;
      task.object = t.required("object").as_string();
      task.from = read_place_name(t.required("from"), names);
      task.to = read_place_name(t.required("to"), names);
      if (task.from == task.to) t["to"].fail("the same place as 'from' ('" + task.to + "')");
      sc_.tasks.push_back(std::move(task));
    }
  }

  std::string read_place_name(const YamlField& f, const std::vector<std::string>& names) const {
    const std::string name = f.as_string();
    if (!sc_.find_place(name)) f.fail("unknown place '" + name + "'" + did_you_mean(name, names));
    return name;
  }

  void build_world(const YamlField& map) {
    if (!sc_.map_yaml_path.empty()) {
      // Problems inside the map file are reported at their place in that file.
      RosMap ros = load_ros_map(sc_.map_yaml_path);
      for (std::string& w : ros.warnings) sc_.warnings.push_back(std::move(w));
      sc_.grid = std::move(ros.grid);
    } else {
      std::vector<Shape> shapes;
      for (const ShapeSpec& s : sc_.shapes) shapes.push_back(s.shape);
      try {
        sc_.grid = grid_from_shapes(extent_, shapes);
      } catch (const std::invalid_argument& e) {
        map["size"].fail(e.what());
      }
    }
    sc_.distance_field = DistanceField(sc_.grid);
  }

  bool on_map(const Vec2& p) const { return sc_.grid.contains(sc_.grid.cell_of(p)); }

  // The fill starts from the cell of the start or, if its centre is a little
  // too close to a wall for the disc, from its freest neighbour.
  CellIndex seed_cell(const Vec2& p) const {
    const CellIndex c = sc_.grid.cell_of(p);
    CellIndex best = c;
    double best_d = -1.0;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const CellIndex n{c.ix + dx, c.iy + dy};
        if (!sc_.grid.contains(n)) continue;
        const double d = sc_.distance_field.cell_distance(n.ix, n.iy);
        if (d > best_d) {
          best_d = d;
          best = n;
        }
      }
    }
    return best;
  }

  bool reachable_near(const ReachableSet& reach, const Vec2& p) const {
    const CellIndex c = sc_.grid.cell_of(p);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const CellIndex n{c.ix + dx, c.iy + dy};
        if (sc_.grid.contains(n) && reach.contains(n)) return true;
      }
    }
    return false;
  }

  void check_free(const YamlField& f, const Vec2& p, double radius, const std::string& what) const {
    if (!on_map(p)) f.fail(what + " at " + point_text(p) + " lies outside the map");
    if (sc_.grid.state_at(p) == CellState::kUnknown) {
      f.fail(what + " at " + point_text(p) + " lies in unknown (unexplored) space of the map");
    }
    const double clearance = sc_.distance_field.clearance(p, radius);
    if (clearance < 0.0) {
      f.fail(fmt::format("{} (radius {} m) at {} overlaps an obstacle (clearance {} m)", what,
                         format_number(radius), point_text(p), metres(clearance)));
    }
  }

  void check_geometry() const {
    const double radius = sc_.robot.radius_m;
    const Vec2 start = sc_.robot_start.position();
    check_free(*start_field_, start, radius, "the robot's start");
    const ReachableSet reach =
        reachable_cells(sc_.distance_field, sc_.grid.cell_center(seed_cell(start)), radius);
    for (std::size_t i = 0; i < sc_.places.size(); ++i) {
      const Vec2 p = sc_.places[i].approach.position();
      check_free(place_fields_[i], p, radius, "the robot");
      if (!reachable_near(reach, p)) {
        place_fields_[i].fail(fmt::format(
            "unreachable from the robot's start {}: no free path for a disc of radius {} m",
            point_text(start), format_number(radius)));
      }
    }
    for (std::size_t i = 0; i < sc_.persons.size(); ++i) check_route(i);
    if (sc_.crowd) check_crowd();
  }

  // Every recorded position of a replayed track must be on the map and
  // outside obstacles: else the transform (or the map) is wrong.
  void check_crowd() const {
    const CrowdSpec& crowd = *sc_.crowd;
    const YamlField f = *crowd_field_;
    const YamlField where = f["transform"].present() ? f["transform"] : f["tracks"];
    for (const PedestrianTrack* t : crowd.selected()) {
      for (std::size_t k = 0; k < t->frames.size(); ++k) {
        const Vec2 p = crowd.transform.apply(t->positions[k]);
        const std::string what =
            fmt::format("track {} at frame {} lies at {}", t->id, t->frames[k], point_text(p));
        if (!on_map(p)) where.fail(what + ", outside the map");
        if (sc_.grid.state_at(p) == CellState::kOccupied) where.fail(what + ", in an obstacle");
      }
    }
  }

  void check_route(std::size_t i) const {
    const PersonSpec& person = sc_.persons[i];
    const YamlField route = person_fields_[i]["route"];
    const std::size_t n = person.route.size();
    for (std::size_t k = 0; k < n; ++k) {
      check_free(route.at(k), person.route[k], person.radius_m,
                 "waypoint of '" + person.name + "'");
    }
    const std::size_t legs = person.loop ? n : n - 1;
    for (std::size_t k = 0; k < legs; ++k) {
      const Vec2& a = person.route[k];
      const Vec2& b = person.route[(k + 1) % n];
      const double step = 0.25 * sc_.grid.resolution();
      const int samples = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
      for (int s = 1; s < samples; ++s) {
        const Vec2 p = a + (b - a) * (static_cast<double>(s) / samples);
        if (sc_.distance_field.clearance(p, person.radius_m) < 0.0) {
          route.at((k + 1) % n)
              .fail(fmt::format("the {}leg from {} to {} passes through an obstacle near {}",
                                k + 1 == n ? "closing " : "", point_text(a), point_text(b),
                                point_text(p)));
        }
      }
    }
  }

  std::string file_;
  fs::path base_dir_;
  Scenario sc_;
  GridExtent extent_;
  double border_m_ = 0.1;
  std::optional<YamlField> start_field_;
  std::vector<YamlField> place_fields_;
  std::vector<YamlField> person_fields_;
  std::optional<YamlField> crowd_field_;
};

}  // namespace

const PlaceSpec* Scenario::find_place(std::string_view name) const {
  return strata::find_place(places, name);
}

Scenario load_scenario_text(const std::string& yaml, const std::string& source_name) {
  if (yaml.size() > kMaxScenarioFileBytes) {
    throw InputError(
        {source_name, 0, 0}, "",
        fmt::format("file too large ({} bytes, at most {})", yaml.size(), kMaxScenarioFileBytes));
  }
  return Loader(source_name, fs::path()).load(yaml);
}

Scenario load_scenario_file(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError({path, 0, 0}, "", "cannot open file");
  const auto bytes = fs::file_size(path, ec);
  if (ec) throw InputError({path, 0, 0}, "", "cannot open file");
  if (bytes > kMaxScenarioFileBytes) {
    throw InputError(
        {path, 0, 0}, "",
        fmt::format("file too large ({} bytes, at most {})", bytes, kMaxScenarioFileBytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "", "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return Loader(path, fs::path(path).parent_path()).load(text.str());
}

Scenario builtin_kitchen() {
  return load_scenario_text(std::string(builtin_kitchen_yaml()), "<builtin kitchen>");
}

std::string scenario_summary(const Scenario& s) {
  const OccupancyGrid& g = s.grid;
  std::string line =
      fmt::format("{}: map {} x {} m ({} x {} cells, {} m), {} places, {} persons, {} tasks",
                  s.name, format_measured(g.width_m(), g.resolution()),
                  format_measured(g.height_m(), g.resolution()), g.width(), g.height(),
                  format_number(g.resolution()), s.places.size(), s.persons.size(), s.tasks.size());
  if (s.crowd) {
    line += fmt::format(", a crowd of {} recorded persons ({:.1f} s)", s.crowd->selected().size(),
                        s.crowd->last_s() - s.crowd->first_s());
  }
  // A mission's time limit is the executive's (executive.max_mission_s).
  if (s.tasks.empty()) line += fmt::format(", {} s", format_number(s.duration_s));
  return line;
}

}  // namespace strata
