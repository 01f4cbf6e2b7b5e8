// `strata forecast`: the person forecast scored on recorded pedestrians with
// the trajectory-prediction literature's protocol.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "strata/cli/commands.h"
#include "strata/control/person_prediction_score.h"
#include "strata/core/error.h"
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
  return j;
}

void print_row(const std::string& name, const ForecastScore& s) {
  std::printf("%-28s %7d %6.3f %6.3f %6.3f %6.3f %6.3f %6.3f %8.2f\n", name.c_str(), s.windows,
              s.cv.ade_m, s.cv.fde_m, s.most_likely.ade_m, s.most_likely.fde_m, s.best_of_k.ade_m,
              s.best_of_k.fde_m, s.us_per_person);
}

int run_forecast(const ForecastArgs& a) {
  if (a.obs < 2) throw InputError({}, "--obs", "must be at least 2 frames");
  if (a.pred < 1) throw InputError({}, "--pred", "must be at least 1 frame");
  if (!(a.frame_s > 0.0) || !std::isfinite(a.frame_s)) {
    throw InputError({}, "--frame-s", "must be a positive number of seconds");
  }
  if (!(a.max_speed_mps > 0.0) || !std::isfinite(a.max_speed_mps)) {
    throw InputError({}, "--max-speed-mps", "must be a positive speed");
  }
  const TrackFileOptions options{.frame_s = a.frame_s, .max_speed_mps = a.max_speed_mps};
  const ForecastProtocol protocol{.obs = a.obs, .pred = a.pred};
  const PersonForecaster forecaster;
  std::vector<ForecastScore> scenes;
  for (const std::string& file : a.tracks) {
    scenes.push_back(score_forecasts(load_pedestrian_tracks(file, options), protocol, forecaster));
  }
  const ForecastScore total = total_score(scenes);
  if (a.json) {
    nlohmann::json out;
    out["scenes"] = nlohmann::json::array();
    for (const ForecastScore& s : scenes) out["scenes"].push_back(score_json(s, true));
    out["total"] = score_json(total, false);
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("windows of %d observed + %d predicted frames of %.2f s, stride 1 frame\n", a.obs,
              a.pred, a.frame_s);
  std::printf("%-28s %7s %13s %13s %13s %8s\n", "", "", "constant vel.", "most likely",
              ("best of " + std::to_string(total.k)).c_str(), "");
  std::printf("%-28s %7s %6s %6s %6s %6s %6s %6s %8s\n", "scene", "windows", "ADE", "FDE", "ADE",
              "FDE", "ADE", "FDE", "us/pers.");
  for (const ForecastScore& s : scenes) print_row(s.file, s);
  print_row("total", total);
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
      "forecast's most likely hypothesis and of the best of its K hypotheses");
  cmd->add_option("TRACKS", args->tracks, "track files (e.g. data/pedestrians/*.csv)")->required();
  cmd->add_option("--obs", args->obs, "observed frames per window")->capture_default_str();
  cmd->add_option("--pred", args->pred, "predicted frames per window")->capture_default_str();
  cmd->add_option("--frame-s", args->frame_s, "time between frames, s")->capture_default_str();
  cmd->add_option("--max-speed-mps", args->max_speed_mps,
                  "a track faster than this between two frames is refused, m/s")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "print the results as JSON");
  cmd->callback([args, &exit_code] { exit_code = run_forecast(*args); });
}

}  // namespace strata::cli
