#include "strata/report/replay_page.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string_view>

#include "strata/core/error.h"
#include "strata/executive/run_json.h"
#include "strata/report/replay_assets.h"

namespace strata {
namespace {

// Quantisation of the page's data. 1 cm is a tenth of the smallest radius
// drawn (a person's 0.25 m) and far below a pixel of a room-sized map at
// screen size; 1 mrad turns a 0.3 m heading tick by 0.3 mm.
constexpr double kPositionUnitM = 0.01;
constexpr double kAngleUnitRad = 0.001;
constexpr double kTimeUnitS = 0.001;
// Forecast hypotheses are drawn as polylines: one point every this many
// seconds of lead time is smooth enough for walking persons (a person at
// 1.5 m/s bends its way by well under 0.75 m between points).
constexpr double kForecastPointStepS = 0.5;

// A compact JSON text writer: the big series go out as integers (to_chars),
// everything else through nlohmann, so the page costs little to write.
class Text {
 public:
  std::string& str() { return s_; }
  void raw(std::string_view v) { s_.append(v); }
  void key(std::string_view k) {
    s_ += '"';
    s_.append(k);
    s_ += "\":";
  }
  void integer(long long v) {
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    s_.append(buf, static_cast<std::size_t>(r.ptr - buf));
  }
  void number(double v, int significant = 5) {
    if (!std::isfinite(v)) {
      s_ += "null";
      return;
    }
    fmt::format_to(std::back_inserter(s_), "{:.{}g}", v, significant);
  }
  void string(std::string_view v) {
    s_ += nlohmann::json(std::string(v))
              .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  void json(const nlohmann::json& j) {
    s_ += j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }

 private:
  std::string s_;
};

// One delta-coded integer series: [first, v1 - v0, v2 - v1, ...] of the values
// quantised by `unit`; a non-finite value is null and the next one absolute.
class DeltaSeries {
 public:
  explicit DeltaSeries(double unit) : unit_(unit) { t_.raw("["); }
  void add(double v) {
    if (n_++ > 0) t_.raw(",");
    if (!std::isfinite(v)) {
      t_.raw("null");
      has_previous_ = false;
      return;
    }
    const long long q = std::llround(v / unit_);
    t_.integer(has_previous_ ? q - previous_ : q);
    previous_ = q;
    has_previous_ = true;
  }
  std::string& close() {
    t_.raw("]");
    return t_.str();
  }

 private:
  Text t_;
  double unit_;
  long long previous_ = 0;
  bool has_previous_ = false;
  std::size_t n_ = 0;
};

// Plain integer series.
class IntSeries {
 public:
  IntSeries() { t_.raw("["); }
  void add(long long v) {
    if (n_++ > 0) t_.raw(",");
    t_.integer(v);
  }
  std::string& close() {
    t_.raw("]");
    return t_.str();
  }

 private:
  Text t_;
  std::size_t n_ = 0;
};

// Strings as indices into a table of the distinct values.
class Dictionary {
 public:
  long long index(const std::string& v) {
    const auto [it, added] = index_.try_emplace(v, static_cast<long long>(values_.size()));
    if (added) values_.push_back(v);
    return it->second;
  }
  nlohmann::json table() const { return values_; }

 private:
  std::map<std::string, long long, std::less<>> index_;
  std::vector<std::string> values_;
};

// Polylines of points as {"n": [points of each], "x": delta, "y": delta}.
class Ragged {
 public:
  Ragged() : x_(kPositionUnitM), y_(kPositionUnitM) {}
  void add(const std::vector<Vec2>& points, std::size_t stride = 1) {
    std::size_t count = 0;
    for (std::size_t i = 0; i < points.size(); i += stride) {
      put(points[i]);
      ++count;
      // The last point always goes in: a forecast ends where it ends.
      if (i + stride >= points.size() && i + 1 < points.size()) {
        put(points.back());
        ++count;
      }
    }
    n_.add(static_cast<long long>(count));
  }
  void add(const std::vector<Pose2>& poses) {
    for (const Pose2& p : poses) put(p.position());
    n_.add(static_cast<long long>(poses.size()));
  }
  void write(Text& t) {
    t.raw("{\"n\":");
    t.raw(n_.close());
    t.raw(",\"x\":");
    t.raw(x_.close());
    t.raw(",\"y\":");
    t.raw(y_.close());
    t.raw("}");
  }

 private:
  void put(const Vec2& p) {
    x_.add(p.x());
    y_.add(p.y());
  }
  IntSeries n_;
  DeltaSeries x_, y_;
};

long long ms(double t_s) {
  return std::llround(t_s / kTimeUnitS);
}

void write_map(Text& t, const OccupancyGrid& g) {
  // Run-length code of the cells, row 0 (the bottom) first: [state, count, ...].
  IntSeries rle;
  const std::vector<CellState>& cells = g.cells();
  for (std::size_t i = 0; i < cells.size();) {
    std::size_t j = i;
    while (j < cells.size() && cells[j] == cells[i]) ++j;
    rle.add(static_cast<long long>(cells[i]));
    rle.add(static_cast<long long>(j - i));
    i = j;
  }
  t.raw("{\"width\":");
  t.integer(g.width());
  t.raw(",\"height\":");
  t.integer(g.height());
  t.raw(",\"resolution\":");
  t.number(g.resolution(), 9);
  t.raw(",\"origin\":[");
  t.number(g.origin().x, 9);
  t.raw(",");
  t.number(g.origin().y, 9);
  t.raw(",");
  t.number(g.origin().yaw, 9);
  t.raw("],\"rle\":");
  t.raw(rle.close());
  t.raw("}");
}

void write_ticks(Text& t, const MissionResult& r, Dictionary& modes) {
  DeltaSeries time(kTimeUnitS), x(kPositionUnitM), y(kPositionUnitM), phi(kAngleUnitRad);
  std::string z2;
  IntSeries mode_spans;  // [first sample, mode index, ...]
  std::size_t persons = r.person_names.size();
  for (const TickSample& s : r.samples) persons = std::max(persons, s.persons.size());
  std::vector<DeltaSeries> px(persons, DeltaSeries(kPositionUnitM));
  std::vector<DeltaSeries> py(persons, DeltaSeries(kPositionUnitM));
  long long last_mode = -1;
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const TickSample& s = r.samples[i];
    time.add(s.time_s);
    x.add(s.robot.x);
    y.add(s.robot.y);
    phi.add(s.robot.phi);
    z2 += s.location == RobotLocation::kZ2 ? '1' : '0';
    const long long m = modes.index(s.mode);
    if (m != last_mode) {
      mode_spans.add(static_cast<long long>(i));
      mode_spans.add(m);
      last_mode = m;
    }
    for (std::size_t p = 0; p < persons; ++p) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      px[p].add(p < s.persons.size() ? s.persons[p].x() : nan);
      py[p].add(p < s.persons.size() ? s.persons[p].y() : nan);
    }
  }
  t.raw("{\"n\":");
  t.integer(static_cast<long long>(r.samples.size()));
  t.raw(",\"t\":");
  t.raw(time.close());
  t.raw(",\"x\":");
  t.raw(x.close());
  t.raw(",\"y\":");
  t.raw(y.close());
  t.raw(",\"phi\":");
  t.raw(phi.close());
  t.raw(",\"z2\":\"");
  t.raw(z2);
  t.raw("\",\"mode_spans\":");
  t.raw(mode_spans.close());
  t.raw(",\"persons\":[");
  for (std::size_t p = 0; p < persons; ++p) {
    if (p > 0) t.raw(",");
    t.raw("{\"x\":");
    t.raw(px[p].close());
    t.raw(",\"y\":");
    t.raw(py[p].close());
    t.raw("}");
  }
  t.raw("]}");
}

void write_mpc(Text& t, const RunTrace& trace) {
  Dictionary components, solvers, statuses, causes, kbs;
  DeltaSeries time(kTimeUnitS);
  IntSeries component, solver, status, cause, cause_person, us_tenths, iterations, kb, fallback;
  IntSeries forbidden_count, forbidden_person, forbidden_radius;
  Text cost;
  cost.raw("[");
  Ragged predicted, reference, forbidden;
  for (std::size_t i = 0; i < trace.mpc.size(); ++i) {
    const MpcSolveRecord& m = trace.mpc[i];
    time.add(m.time_s);
    component.add(components.index(m.component));
    solver.add(solvers.index(m.solver));
    status.add(statuses.index(m.status));
    cause.add(causes.index(m.cause));
    cause_person.add(m.cause_person);
    us_tenths.add(std::llround(m.solve_time_us * 10.0));
    iterations.add(m.iterations);
    if (i > 0) cost.raw(",");
    cost.number(m.cost, 4);
    kb.add(kbs.index(m.kb));
    fallback.add(m.used_fallback ? 1 : 0);
    predicted.add(m.horizon.predicted);
    reference.add(m.horizon.reference);
    forbidden_count.add(static_cast<long long>(m.horizon.forbidden.size()));
    for (const MpcHorizonRecord::Forbidden& f : m.horizon.forbidden) {
      forbidden_person.add(f.person);
      forbidden_radius.add(std::llround(f.radius_m / kPositionUnitM));
      forbidden.add(f.centres);
    }
  }
  cost.raw("]");
  t.raw("{\"t\":");
  t.raw(time.close());
  const auto column = [&t](std::string_view name, IntSeries& s) {
    t.raw(",");
    t.key(name);
    t.raw(s.close());
  };
  const auto table = [&t](std::string_view name, const Dictionary& d) {
    t.raw(",");
    t.key(name);
    t.json(d.table());
  };
  column("component", component);
  table("components", components);
  column("solver", solver);
  table("solvers", solvers);
  column("status", status);
  table("statuses", statuses);
  column("cause", cause);
  table("causes", causes);
  column("cause_person", cause_person);
  column("us_tenths", us_tenths);
  column("iterations", iterations);
  t.raw(",\"cost\":");
  t.raw(cost.str());
  column("kb", kb);
  table("kbs", kbs);
  column("fallback", fallback);
  t.raw(",\"predicted\":");
  predicted.write(t);
  t.raw(",\"reference\":");
  reference.write(t);
  column("forbidden_count", forbidden_count);
  column("forbidden_person", forbidden_person);
  column("forbidden_radius", forbidden_radius);
  t.raw(",\"forbidden\":");
  forbidden.write(t);
  t.raw("}");
}

void write_plans(Text& t, const RunTrace& trace) {
  nlohmann::json plans = nlohmann::json::array();
  Ragged reference, sigma;
  for (const PlanRecord& p : trace.plans) {
    plans.push_back({{"t", ms(p.time_s)},
                     {"leg", p.leg},
                     {"trigger", p.trigger},
                     {"goal", p.goal},
                     {"learner", p.learner},
                     {"status", p.status},
                     {"message", p.message},
                     {"actions", p.actions},
                     {"episodes", p.episodes},
                     {"blocked_states", p.blocked_states}});
    reference.add(p.reference);
    sigma.add(p.plan_poses);
  }
  t.raw("{\"list\":");
  t.json(plans);
  t.raw(",\"reference\":");
  reference.write(t);
  t.raw(",\"sigma\":");
  sigma.write(t);
  t.raw("}");
}

void write_forecasts(Text& t, const RunTrace& trace) {
  DeltaSeries time(kTimeUnitS);
  IntSeries count, person, flags;
  Ragged points;
  double step_s = 0.0;
  for (const ForecastRecord& f : trace.forecasts) {
    time.add(f.time_s);
    count.add(static_cast<long long>(f.hypotheses.size()));
    if (f.step_s > 0) step_s = f.step_s;
    const auto stride = static_cast<std::size_t>(
        f.step_s > 0 ? std::max(1.0, std::round(kForecastPointStepS / f.step_s)) : 1.0);
    for (const ForecastRecord::Hypothesis& h : f.hypotheses) {
      person.add(h.person);
      flags.add((h.walking ? 1 : 0) + (h.primary ? 2 : 0));
      points.add(h.positions, stride);
    }
  }
  t.raw("{\"point_step_s\":");
  t.number(step_s > 0 ? step_s * std::max(1.0, std::round(kForecastPointStepS / step_s)) : 0.0);
  t.raw(",\"t\":");
  t.raw(time.close());
  t.raw(",\"count\":");
  t.raw(count.close());
  t.raw(",\"person\":");
  t.raw(person.close());
  t.raw(",\"flags\":");
  t.raw(flags.close());
  t.raw(",\"points\":");
  points.write(t);
  t.raw("}");
}

}  // namespace

std::string replay_data_json(const Scenario& sc, const MissionResult& r) {
  Text t;
  t.str().reserve(1 << 20);
  t.raw("{\"format\":1,\"scenario\":");
  t.string(r.scenario);
  t.raw(",\"seed\":");
  t.integer(static_cast<long long>(r.seed));
  t.raw(",\"dt_s\":");
  t.number(sc.control.dt_s, 9);
  t.raw(",\"units\":{\"position_m\":");
  t.number(kPositionUnitM);
  t.raw(",\"angle_rad\":");
  t.number(kAngleUnitRad);
  t.raw(",\"time_s\":");
  t.number(kTimeUnitS);
  t.raw("},\"summary\":");
  t.json(summary_json(r.summary));
  t.raw(",\"robot\":");
  t.json({{"radius_m", r.robot_radius_m},
          {"slow_radius_m", sc.robot.slow_radius_m},
          {"horizon", sc.control.horizon},
          {"person_margin_m", sc.control.person_margin_m}});
  nlohmann::json persons = nlohmann::json::array();
  for (std::size_t i = 0; i < r.person_names.size(); ++i) {
    persons.push_back({{"name", r.person_names[i]},
                       {"radius_m", i < r.person_radii.size() ? r.person_radii[i] : 0.25}});
  }
  t.raw(",\"persons\":");
  t.json(persons);
  nlohmann::json places = nlohmann::json::array();
  for (const PlaceSpec& p : sc.places) {
    places.push_back(
        {{"name", p.name}, {"x", p.approach.x}, {"y", p.approach.y}, {"phi", p.approach.phi}});
  }
  t.raw(",\"places\":");
  t.json(places);
  t.raw(",\"map\":");
  write_map(t, sc.grid);
  Dictionary modes;
  for (const std::string& m : r.modes) modes.index(m);
  t.raw(",\"ticks\":");
  write_ticks(t, r, modes);
  t.raw(",\"modes\":");
  t.json(modes.table());

  nlohmann::json switches = nlohmann::json::array();
  for (const ModeSwitchRecord& m : r.trace.mode_switches) {
    nlohmann::json values = nlohmann::json::object();
    for (const auto& [k, v] : m.values) values[k] = std::isfinite(v) ? nlohmann::json(v) : nullptr;
    switches.push_back({ms(m.time_s), m.from, m.to, m.predicate, values});
  }
  t.raw(",\"switches\":");
  t.json(switches);
  nlohmann::json events = nlohmann::json::array();
  for (const TraceEvent& e : r.trace.events) events.push_back({ms(e.time_s), e.kind, e.detail});
  t.raw(",\"events\":");
  t.json(events);
  nlohmann::json deliveries = nlohmann::json::array();
  for (const DeliveryRecord& d : r.trace.deliveries) {
    deliveries.push_back(
        {{"object", d.object},
         {"from", d.from},
         {"to", d.to},
         {"picked_t", d.picked_s >= 0 ? nlohmann::json(ms(d.picked_s)) : nullptr},
         {"placed_t", d.placed_s >= 0 ? nlohmann::json(ms(d.placed_s)) : nullptr}});
  }
  t.raw(",\"deliveries\":");
  t.json(deliveries);
  t.raw(",\"mpc\":");
  write_mpc(t, r.trace);
  t.raw(",\"plans\":");
  write_plans(t, r.trace);
  t.raw(",\"forecasts\":");
  write_forecasts(t, r.trace);
  t.raw("}");
  return std::move(t.str());
}

std::string replay_page_html(const Scenario& sc, const MissionResult& r) {
  const std::string data = script_safe_json(replay_data_json(sc, r));
  const std::string title = escape_html(fmt::format("{} seed {}", r.scenario, r.seed));
  return fill_page(detail::replay_html_text(), {{"/*STRATA_CSS*/", detail::replay_css_text()},
                                                {"/*STRATA_JS*/", detail::replay_js_text()},
                                                {"/*STRATA_DATA*/", data},
                                                {"STRATA_TITLE", title}});
}

void write_replay_page(const Scenario& sc, const MissionResult& r,
                       const std::filesystem::path& path) {
  const std::string page = replay_page_html(sc, r);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError({path.string(), 0, 0}, "--out", "cannot write file");
  out.write(page.data(), static_cast<std::streamsize>(page.size()));
  if (!out) throw InputError({path.string(), 0, 0}, "--out", "write failed");
}

}  // namespace strata
