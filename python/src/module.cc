// strata._strata: scenarios, missions and campaigns (this file), planning
// (planning.cc) and MPC (control.cc). The library's calls are the CLI's own
// (experiment/): what Python returns is what the commands print.

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "strata/core/error.h"
#include "strata/core/version.h"
#include "strata/executive/mission.h"
#include "strata/executive/run_json.h"
#include "strata/experiment/campaign.h"
#include "strata/experiment/experience.h"
#include "strata/experiment/mission_output.h"
#include "strata/experiment/scenario_check.h"
#include "strata/hybrid/person_model.h"
#include "strata/knowledge/experience_store.h"
#include "strata/scenario/scenario.h"

namespace strata::python {

py::object to_python(const nlohmann::json& j) {
  using T = nlohmann::json::value_t;
  switch (j.type()) {
    case T::boolean:
      return py::bool_(j.get<bool>());
    case T::number_integer:
      return py::int_(j.get<std::int64_t>());
    case T::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case T::number_float:
      return py::float_(j.get<double>());
    case T::string:
      return py::str(j.get_ref<const std::string&>());
    case T::array: {
      py::list out;
      for (const nlohmann::json& e : j) out.append(to_python(e));
      return out;
    }
    case T::object: {
      py::dict out;
      for (auto it = j.begin(); it != j.end(); ++it) out[py::str(it.key())] = to_python(it.value());
      return out;
    }
    default:  // null, and the binary and discarded values JSON text never holds
      return py::none();
  }
}

std::vector<std::string> setting_strings(const py::object& settings) {
  std::vector<std::string> out;
  if (settings.is_none()) return out;
  if (py::isinstance<py::dict>(settings)) {
    for (const auto& [key, value] : settings.cast<py::dict>()) {
      std::string text;
      if (py::isinstance<py::bool_>(value)) {
        text = value.cast<bool>() ? "true" : "false";
      } else if (py::isinstance<py::float_>(value)) {
        text = py::repr(value).cast<std::string>();  // round-trips
      } else {
        text = py::str(value).cast<std::string>();
      }
      out.push_back(py::str(key).cast<std::string>() + "=" + text);
    }
    return out;
  }
  if (py::isinstance<py::str>(settings)) {
    throw py::type_error("settings: a dict {key: value} or a list of 'key=value' strings");
  }
  for (const py::handle item : settings) out.push_back(py::str(item).cast<std::string>());
  return out;
}

std::string path_text(const py::object& path) {
  return py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
}

namespace {

// strata.InputError, a ValueError with the location of the bad input.
PyObject* input_error_type = nullptr;

void raise_input_error(const InputError& e) {
  py::object type = py::reinterpret_borrow<py::object>(input_error_type);
  py::object error = type(py::str(e.what()));
  error.attr("file") = py::str(e.location().file);
  error.attr("line") = e.location().line;
  error.attr("column") = e.location().column;
  error.attr("field") = py::str(e.field());
  error.attr("message") = py::str(e.message());
  PyErr_SetObject(input_error_type, error.ptr());
}

// What run() keeps: the scenario as it ran (settings applied) and the result.
struct Run {
  std::shared_ptr<const Scenario> scenario;
  MissionResult result;
  std::optional<nlohmann::json> json;     // run.json, made on first use
  std::optional<nlohmann::json> summary;  // its summary

  const nlohmann::json& run_json_cached() {
    if (!json) json = run_json(result);
    return *json;
  }
  const nlohmann::json& summary_cached() {
    if (!summary) summary = summary_json(result.summary);
    return *summary;
  }
};

py::array_t<double> trajectory_array(const MissionResult& r) {
  py::array_t<double> a({static_cast<py::ssize_t>(r.samples.size()), py::ssize_t{4}});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const TickSample& s = r.samples[i];
    const auto k = static_cast<py::ssize_t>(i);
    v(k, 0) = s.time_s;
    v(k, 1) = s.robot.x;
    v(k, 2) = s.robot.y;
    v(k, 3) = s.robot.phi;
  }
  return a;
}

py::array_t<double> person_array(const MissionResult& r) {
  const auto n = static_cast<py::ssize_t>(r.samples.size());
  const auto p = static_cast<py::ssize_t>(r.person_names.size());
  py::array_t<double> a({n, p, py::ssize_t{2}});
  auto v = a.mutable_unchecked<3>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const TickSample& s = r.samples[static_cast<std::size_t>(i)];
    for (py::ssize_t j = 0; j < p; ++j) {
      const bool known = static_cast<std::size_t>(j) < s.persons.size();
      v(i, j, 0) = known ? s.persons[static_cast<std::size_t>(j)].x() : std::nan("");
      v(i, j, 1) = known ? s.persons[static_cast<std::size_t>(j)].y() : std::nan("");
    }
  }
  return a;
}

std::shared_ptr<Run> run_scenario(const Scenario& scenario, std::optional<std::uint64_t> seed,
                                  const py::object& settings, const py::object& experience,
                                  bool experience_read_only, bool record_samples) {
  MissionOptions mo;
  // Like plan(): no store unless `experience` names one (`strata run` uses
  // the default store; a script says which it wants).
  std::string note;
  const std::unique_ptr<ExperienceStore> store =
      experience.is_none()
          ? nullptr
          : open_experience(
                {.use = true, .read_only = experience_read_only, .path = path_text(experience)},
                note);
  mo.experience = store.get();
  mo.experience_read_only = experience_read_only;
  auto sc =
      std::make_shared<Scenario>(with_settings(scenario, setting_strings(settings), mo.executive));
  mo.seed = seed.value_or(sc->seed);
  mo.record_samples = record_samples;
  auto run = std::make_shared<Run>();
  {
    const py::gil_scoped_release unlocked;
    run->result = run_mission(*sc, mo);
  }
  run->scenario = std::move(sc);
  return run;
}

py::dict campaign(const py::object& scenarios, int seeds, int jobs, std::uint64_t first_seed,
                  const py::object& settings, const std::string& person_model,
                  const std::string& shard, const py::object& out) {
  CampaignSpec spec;
  const auto add = [&](const py::handle& s) {
    if (py::isinstance<Scenario>(s)) {
      const Scenario& sc = s.cast<const Scenario&>();
      // A campaign reloads its scenarios by name: the built-in kitchen, or the file.
      spec.scenarios.push_back(sc.source == "<builtin kitchen>" ? "kitchen" : sc.source);
    } else {
      spec.scenarios.push_back(path_text(py::reinterpret_borrow<py::object>(s)));
    }
  };
  if (py::isinstance<py::str>(scenarios) || py::isinstance<Scenario>(scenarios) ||
      py::hasattr(scenarios, "__fspath__")) {
    add(scenarios);
  } else if (!scenarios.is_none()) {
    for (const py::handle s : scenarios) add(s);
  }
  spec.seeds = seeds;
  spec.jobs = jobs;
  spec.first_seed = first_seed;
  spec.settings = setting_strings(settings);
  spec.person_model = person_model;
  spec.shard = shard;
  if (!out.is_none()) spec.out_dir = path_text(out);
  nlohmann::json j;
  {
    const py::gil_scoped_release unlocked;
    j = run_campaign(spec);
  }
  return to_python(j).cast<py::dict>();
}

}  // namespace

void bind_scenario_and_runs(py::module_& m) {
  py::class_<Scenario, std::shared_ptr<Scenario>>(
      m, "Scenario",
      "A scenario: map, places, robot, persons, tasks and the planning, control and\n"
      "knowledge-base blocks, as `strata validate` loads it.")
      .def_static(
          "load",
          [](const py::object& path) {
            return std::make_shared<Scenario>(load_scenario_file(path_text(path)));
          },
          py::arg("path"),
          "Loads a scenario YAML file; a bad file raises strata.InputError with its location.")
      .def(
          "validate",
          [](const Scenario& sc) {
            const py::gil_scoped_release unlocked;
            return check_scenario(sc, sc.source).summary;
          },
          "What `strata validate` checks beyond loading: Σ built from the map, robot and\n"
          "planning block, every task's places reachable in it, the executive's components\n"
          "and modes and one control tick. Returns the summary line; raises InputError.")
      .def_readonly("name", &Scenario::name)
      .def_readonly("source", &Scenario::source, "the file, or '<builtin kitchen>'")
      .def_readonly("seed", &Scenario::seed)
      .def_readonly("duration_s", &Scenario::duration_s)
      .def_readonly("warnings", &Scenario::warnings)
      .def_readonly("unused", &Scenario::unused, "keys `run` would ignore")
      .def_property_readonly("places",
                             [](const Scenario& sc) {
                               std::vector<std::string> names;
                               for (const Place& p : sc.places) names.push_back(p.name);
                               return names;
                             })
      .def_property_readonly("persons",
                             [](const Scenario& sc) {
                               std::vector<std::string> names;
                               for (const PersonSpec& p : sc.persons) names.push_back(p.name);
                               return names;
                             })
      .def_property_readonly(
          "tasks",
          [](const Scenario& sc) {
            py::list out;
            for (const TaskSpec& t : sc.tasks) {
              out.append(py::dict(py::arg("object") = t.object, py::arg("from") = t.from,
                                  py::arg("to") = t.to));
            }
            return out;
          })
      .def_property_readonly(
          "robot_start",
          [](const Scenario& sc) {
            return py::make_tuple(sc.robot_start.x, sc.robot_start.y, sc.robot_start.phi);
          },
          "(x m, y m, φ rad), φ from the +y axis towards +x")
      .def_property_readonly(
          "place_poses",
          [](const Scenario& sc) {
            py::dict out;
            for (const Place& p : sc.places) {
              out[py::str(p.name)] = py::make_tuple(p.approach.x, p.approach.y, p.approach.phi);
            }
            return out;
          },
          "each place's approach pose (x m, y m, φ rad)")
      .def("summary", &scenario_summary)
      .def("__repr__", [](const Scenario& sc) {
        return "<strata.Scenario " + sc.name + " from " + sc.source + ">";
      });
  m.def(
      "kitchen", [] { return std::make_shared<Scenario>(builtin_kitchen()); },
      "The built-in kitchen (the paper's showcase).");

  py::class_<Run, std::shared_ptr<Run>>(
      m, "Run",
      "One mission: the summary of `strata run --json` as attributes (run.success,\n"
      "run.deliveries_done, ...; all of them in run.summary), the trajectory as an array\n"
      "and the trace of every layer as dicts.")
      .def_property_readonly(
          "summary", [](Run& r) { return to_python(r.summary_cached()); },
          "the summary dict (`strata run --json` without run_folder)")
      .def("__getattr__",
           [](Run& r, const std::string& name) -> py::object {
             const nlohmann::json& s = r.summary_cached();
             if (const auto it = s.find(name); it != s.end()) return to_python(*it);
             throw py::attribute_error("strata.Run has no attribute '" + name + "'");
           })
      .def_property_readonly("scenario", [](const Run& r) { return r.result.scenario; })
      .def_property_readonly("seed", [](const Run& r) { return r.result.seed; })
      .def_property_readonly(
          "trajectory", [](const Run& r) { return trajectory_array(r.result); },
          "every tick: (t s, x m, y m, φ rad), shape (ticks, 4)")
      .def_property_readonly(
          "person_positions", [](const Run& r) { return person_array(r.result); },
          "every tick: each person's (x, y) in m, shape (ticks, persons, 2)")
      .def_property_readonly("person_names", [](const Run& r) { return r.result.person_names; })
      .def_property_readonly(
          "modes",
          [](const Run& r) {
            std::vector<std::string> modes;
            for (const TickSample& s : r.result.samples) modes.push_back(s.mode);
            return modes;
          },
          "the leaf mode of every tick")
      .def_property_readonly(
          "trace",
          [](Run& r) {
            nlohmann::json t = r.run_json_cached();
            t.erase("summary");
            return to_python(t);
          },
          "run.json without its summary: mode_switches, plans, mpc_solves, events,\n"
          "deliveries, knowledge_base, ... as lists of dicts")
      .def(
          "json", [](Run& r) { return to_python(r.run_json_cached()); },
          "the whole run.json as a dict")
      .def(
          "write",
          [](const Run& r, const py::object& folder, bool figures) {
            return write_run_folder(*r.scenario, r.result, path_text(folder), figures);
          },
          py::arg("folder"), py::arg("figures") = true,
          "Writes run.json and, with figures, replay.html and the PNG figures (as `strata\n"
          "run`) into an existing folder; returns the files written.");

  m.def("run", &run_scenario, py::arg("scenario"), py::kw_only(), py::arg("seed") = py::none(),
        py::arg("settings") = py::none(), py::arg("experience") = py::none(),
        py::arg("experience_read_only") = false, py::arg("record_samples") = true,
        "Runs the scenario's mission through the executive (`strata run`): seed defaults to\n"
        "the scenario's; settings is a dict of `--set` keys (planning.*, control.*,\n"
        "executive.*, ...). With `experience` (a path) the mission reads that experience\n"
        "store and, unless experience_read_only, writes what it learned into it (no store\n"
        "otherwise). Returns a strata.Run.");
  m.def("campaign", &campaign, py::arg("scenarios") = py::none(), py::kw_only(),
        py::arg("seeds") = 10, py::arg("jobs") = 0, py::arg("first_seed") = 1,
        py::arg("settings") = py::none(), py::arg("person_model") = "", py::arg("shard") = "",
        py::arg("out") = py::none(),
        "Seeded missions of each scenario (paths, `kitchen` or strata.Scenario objects\n"
        "loaded from files) with randomised persons over `jobs` threads (0: all cores):\n"
        "the dict of `strata campaign --json`.");
  m.def("person_models", &person_model_names);
}

}  // namespace strata::python

PYBIND11_MODULE(_strata, m) {
  namespace py = pybind11;
  using namespace strata::python;
  m.doc() =
      "Strata's compiled core: hierarchical behaviour planning of autonomous robots among\n"
      "moving people. Import the package `strata`, which re-exports all of it.";
  m.attr("__version__") = strata::version();
  // Logs to stderr at warn, as the CLI (STRATA_LOG_LEVEL overrides).
  if (!spdlog::get("strata")) spdlog::set_default_logger(spdlog::stderr_color_mt("strata"));
  spdlog::set_pattern("[%l] %v");
  spdlog::set_level(spdlog::level::warn);
  if (const char* env = std::getenv("STRATA_LOG_LEVEL"); env && *env) {
    spdlog::set_level(spdlog::level::from_str(env));
  }
  m.def(
      "set_log_level",
      [](const std::string& level) { spdlog::set_level(spdlog::level::from_str(level)); },
      py::arg("level"), "trace, debug, info, warn (default), error, critical or off");

  input_error_type = PyErr_NewExceptionWithDoc(
      "strata.InputError",
      "Bad input (a scenario or MDP file, a setting, a name): str(e) is the one-line\n"
      "`file:line:column: field: message`; e.file, e.line, e.column (1-based, 0: unknown),\n"
      "e.field and e.message hold its parts.",
      PyExc_ValueError, nullptr);
  m.attr("InputError") = py::handle(input_error_type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const strata::InputError& e) {
      raise_input_error(e);
    }
  });

  bind_scenario_and_runs(m);
  bind_planning(m);
  bind_control(m);
}
