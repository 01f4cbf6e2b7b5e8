#pragma once
/// @file
/// The replay page of a mission: one self-contained HTML file (the run's
/// data, the script and the style inline, no request leaves the page, it
/// opens from file://) that scrubs through the run on a canvas scaled to the
/// map — occupancy, places, the Σ plan and reference y of the current leg, the
/// MPC's predicted horizon and forbidden circles, the robot coloured by its
/// location z1/z2, the persons with their forecasts and trails — with a
/// timeline of the mode switch diagram's modes, deliveries, contacts and
/// replans, and a panel of the tick's values.
///
/// The data goes in compactly so that a long mission stays a few MB:
/// positions quantised to 1 cm, headings to 1 mrad, times to 1 ms, every
/// series delta-coded in columnar arrays (replay/replay.js decodes them).
/// The script and the style are files of the repository (replay/), embedded
/// at build time.

#include <filesystem>
#include <string>

#include "strata/executive/mission.h"
#include "strata/scenario/scenario.h"

namespace strata {

/// The page's data as JSON text (the object replay.js reads): the mission's
/// samples, trace (MPC solves with their horizons, plans, forecasts, mode
/// switches, events, deliveries), summary, and the scenario's map, places,
/// robot and persons.
std::string replay_data_json(const Scenario& scenario, const MissionResult& result);

/// The whole page.
std::string replay_page_html(const Scenario& scenario, const MissionResult& result);

/// Writes replay_page_html() to `path`. Throws InputError (field `--out`)
/// when the file cannot be written.
void write_replay_page(const Scenario& scenario, const MissionResult& result,
                       const std::filesystem::path& path);

}  // namespace strata
