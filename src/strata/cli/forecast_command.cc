// `strata forecast`: the person forecast scored on recorded pedestrians with
// the trajectory-prediction literature's protocol.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "strata/cli/commands.h"
#include "strata/control/person_prediction_score.h"
#include "strata/core/error.h"
#include "strata/core/rng.h"
#include "strata/hybrid/person.h"
#include "strata/report/flow_map_figure.h"
#include "strata/scenario/scenario.h"
#include "strata/world/pedestrian_tracks.h"

namespace strata::cli {
namespace {

struct ForecastArgs {
  std::vector<std::string> tracks;
  int obs = 8;
  int pred = 12;
  double frame_s = 0.4;
  double max_speed_mps = 3.0;
  bool json = false;
  std::string scenario;  ///< also score on the scenario's synthetic persons
  double duration_s = 600.0;
  std::uint64_t seed = 1;
  int first_frame = 0;
  int last_frame = 1 << 30;
  bool no_flow = false;
  std::string flow_map_png;  ///< the map learned from each recording, drawn
};

nlohmann::json error_json(const DisplacementError& e) {
  return {{"ade_m", e.ade_m}, {"fde_m", e.fde_m}};
}

nlohmann::json score_json(const ForecastScore& s, bool with_file) {
  nlohmann::json j;
  if (with_file) j["file"] = s.file;
  j["windows"] = s.windows;
  j["cv"] = error_json(s.cv);
  j["most_likely"] = error_json(s.most_likely);
  j["best_of_k"] = {{"k", s.k}, {"ade_m", s.best_of_k.ade_m}, {"fde_m", s.best_of_k.fde_m}};
  j["us_per_person"] = s.us_per_person;
  if (s.has_flow) j["flow"] = error_json(s.flow);
  j["calibration"] = nlohmann::json::array();
  for (const CalibrationPoint& c : s.calibration) {
    j["calibration"].push_back(
        {{"horizon_s", c.horizon_s}, {"coverage", c.coverage}, {"radius_m", c.radius_m}});
  }
  return j;
}

void print_row(const std::string& name, const ForecastScore& s) {
  std::printf("%-34s %7d %6.3f %6.3f %6.3f %6.3f %6.3f %6.3f %6.3f %6.3f %8.2f\n", name.c_str(),
              s.windows, s.cv.ade_m, s.cv.fde_m, s.most_likely.ade_m, s.most_likely.fde_m,
              s.best_of_k.ade_m, s.best_of_k.fde_m, s.flow.ade_m, s.flow.fde_m, s.us_per_person);
  for (const CalibrationPoint& c : s.calibration) {
    std::printf("%-34s   radius at %.1f s: %.2f m holds %.3f of the true positions\n", "",
                c.horizon_s, c.radius_m, c.coverage);
  }
}

// The PNG of scene i of n: the path as given for one scene, else the
// scene's file stem before the extension.
std::string flow_map_path(const std::string& png, const std::string& scene, std::size_t n) {
  if (n == 1) return png;
  const std::filesystem::path p(png);
  return (p.parent_path() / (p.stem().string() + "_" +
                             std::filesystem::path(scene).stem().string() + p.extension().string()))
      .string();
}

// The scenario's persons walked for duration_s by their automata (blind to
// any robot), one track each, sampled every control step.
PedestrianTracks synthetic_tracks(const Scenario& sc, double duration_s, std::uint64_t seed) {
  PedestrianTracks t;
  t.source = sc.name;
  t.frame_s = sc.control.dt_s;
  const int frames = static_cast<int>(std::floor(duration_s / t.frame_s)) + 1;
  Rng rng(seed);
  for (std::size_t i = 0; i < sc.persons.size(); ++i) {
    PersonAutomaton person(sc.persons[i], rng.derive(i + 1));
    PedestrianTrack tr;
    tr.id = static_cast<int>(i);
    for (int k = 0; k < frames; ++k) {
      tr.frames.push_back(k);
      tr.positions.push_back(person.position());
      person.step(t.frame_s);
    }
    t.tracks.push_back(std::move(tr));
  }
  t.frames = frames;
  t.last_frame = frames - 1;
  return t;
}

int run_forecast(const ForecastArgs& a) {
  if (a.tracks.empty() && a.scenario.empty()) {
    throw InputError({}, "TRACKS", "give track files or --scenario");
  }
  if (a.obs < 2) throw InputError({}, "--obs", "must be at least 2 frames");
  if (a.pred < 1) throw InputError({}, "--pred", "must be at least 1 frame");
  if (!(a.frame_s > 0.0) || !std::isfinite(a.frame_s)) {
    throw InputError({}, "--frame-s", "must be a positive number of seconds");
  }
  if (!(a.max_speed_mps > 0.0) || !std::isfinite(a.max_speed_mps)) {
    throw InputError({}, "--max-speed-mps", "must be a positive speed");
  }
  const TrackFileOptions options{.frame_s = a.frame_s, .max_speed_mps = a.max_speed_mps};
  if (!a.flow_map_png.empty() && a.tracks.empty()) {
    throw InputError({}, "--flow-map", "needs track files to learn the map from");
  }
  if (a.first_frame > a.last_frame) {
    throw InputError({}, "--last-frame", "must not be before --first-frame");
  }
  const ForecastProtocol protocol{.obs = a.obs,
                                  .pred = a.pred,
                                  .first_frame = a.first_frame,
                                  .last_frame = a.last_frame,
                                  .flow_map = !a.no_flow};
  const PersonForecaster forecaster;
  std::vector<ForecastScore> scenes;
  for (const std::string& file : a.tracks) {
    const PedestrianTracks tracks = load_pedestrian_tracks(file, options);
    FlowMap learned;
    scenes.push_back(score_forecasts(tracks, protocol, forecaster, &learned));
    if (!a.flow_map_png.empty()) {
      if (learned.empty()) throw InputError({file, 0, 0}, "--flow-map", "no person walks there");
      write_flow_map_png(learned, "map of dynamics: " + file,
                         flow_map_path(a.flow_map_png, file, a.tracks.size()));
    }
  }
  const ForecastScore total = total_score(scenes);
  // Synthetic persons: 1.6 s observed through the scenario's measurement
  // noise, the true positions 1 s and 3 s ahead scored.
  std::vector<std::pair<double, ForecastScore>> synthetic;
  if (!a.scenario.empty()) {
    if (!(a.duration_s > 0.0) || !std::isfinite(a.duration_s) || a.duration_s > 1e5) {
      throw InputError({}, "--duration-s", "must be a positive number of seconds up to 1e5");
    }
    const Scenario sc =
        a.scenario == "kitchen" ? builtin_kitchen() : load_scenario_file(a.scenario);
    const PedestrianTracks tracks = synthetic_tracks(sc, a.duration_s, a.seed);
    for (const double horizon_s : {1.0, 3.0}) {
      ForecastProtocol p;
      p.obs = static_cast<int>(std::lround(1.6 / tracks.frame_s));
      p.pred = std::max(1, static_cast<int>(std::lround(horizon_s / tracks.frame_s)));
      p.observation_noise_m = sc.measurement_noise_m;
      p.noise_seed = a.seed;
      p.flow_map = !a.no_flow;
      synthetic.emplace_back(horizon_s, score_forecasts(tracks, p, forecaster));
    }
  }
  if (a.json) {
    nlohmann::json out;
    out["scenes"] = nlohmann::json::array();
    for (const ForecastScore& s : scenes) out["scenes"].push_back(score_json(s, true));
    out["total"] = score_json(total, false);
    for (const auto& [horizon_s, s] : synthetic) {
      nlohmann::json j = score_json(s, true);
      j["horizon_s"] = horizon_s;
      out["synthetic"].push_back(j);
    }
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("windows of %d observed + %d predicted frames of %.2f s, stride 1 frame\n", a.obs,
              a.pred, a.frame_s);
  std::printf("%-34s %7s %13s %13s %13s %13s %8s\n", "", "", "constant vel.", "most likely",
              ("best of " + std::to_string(total.k)).c_str(), "flow", "");
  std::printf("%-34s %7s %6s %6s %6s %6s %6s %6s %6s %6s %8s\n", "scene", "windows", "ADE", "FDE",
              "ADE", "FDE", "ADE", "FDE", "ADE", "FDE", "us/pers.");
  for (const ForecastScore& s : scenes) print_row(s.file, s);
  print_row("total", total);
  for (const auto& [horizon_s, s] : synthetic) {
    print_row(s.file + " persons, " + std::to_string(static_cast<int>(horizon_s)) + " s", s);
  }
  return 0;
}

}  // namespace

void add_forecast_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ForecastArgs>();
  CLI::App* cmd = app.add_subcommand(
      "forecast",
      "score the person forecast on recorded pedestrian tracks (CSV frame,id,x_m,y_m):\n"
      "windows of --obs observed and --pred predicted frames, every person present in all\n"
      "of them, stride one frame; ADE/FDE of constant velocity (last displacement), of the\n"
      "forecast's most likely hypothesis, of the best of its K hypotheses and of the flow\n"
      "hypothesis (the map of dynamics learned online from the frames before each window),\n"
      "and the calibration of the most likely hypothesis' 90 % radius at 1.2, 2.4, 4.8 s");
  cmd->add_option("TRACKS", args->tracks, "track files (e.g. data/pedestrians/*.csv)");
  cmd->add_option("--scenario", args->scenario,
                  "also score on this scenario's synthetic persons ('kitchen': built in): 1.6 s "
                  "observed with its measurement noise, 1 s and 3 s ahead");
  cmd->add_option("--duration-s", args->duration_s, "how long the synthetic persons walk, s")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of the synthetic persons and their noise")
      ->check(kSeedValidator)
      ->capture_default_str();
  cmd->add_option("--obs", args->obs, "observed frames per window")->capture_default_str();
  cmd->add_option("--pred", args->pred, "predicted frames per window")->capture_default_str();
  cmd->add_option("--frame-s", args->frame_s, "time between frames, s")->capture_default_str();
  cmd->add_option("--max-speed-mps", args->max_speed_mps,
                  "a track faster than this between two frames is refused, m/s")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "print the results as JSON");
  cmd->add_option("--first-frame", args->first_frame,
                  "score only the windows that start at this frame or later (the map and the "
                  "calibration still learn from every frame before each window)")
      ->capture_default_str();
  cmd->add_option("--last-frame", args->last_frame,
                  "score only the windows that start at this frame or earlier");
  cmd->add_flag("--no-flow", args->no_flow,
                "no map of dynamics (no flow hypothesis): the forecast from the track alone");
  cmd->add_option("--flow-map", args->flow_map_png,
                  "draw the map of dynamics learned from each recording as PNG (with several "
                  "track files: the file's stem is appended to the name)");
  cmd->callback([args, &exit_code] { exit_code = run_forecast(*args); });
}

}  // namespace strata::cli
