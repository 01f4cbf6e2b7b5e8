#pragma once
// Shared by the binding translation units of strata._strata: the JSON →
// Python conversion and the registration functions of each part.

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace strata::python {

namespace py = pybind11;

/// dicts, lists, str, int, float, bool and None for a JSON value.
py::object to_python(const nlohmann::json& value);

/// `key=value` strings for a settings dict (values as the CLI's --set reads
/// them: bools as true/false, floats round-trip) or a list of such strings.
std::vector<std::string> setting_strings(const py::object& settings);

/// os.fspath(path) as text (str or a path-like object).
std::string path_text(const py::object& path);

void bind_scenario_and_runs(py::module_& m);  // module.cc
void bind_planning(py::module_& m);           // planning.cc
void bind_control(py::module_& m);            // control.cc

}  // namespace strata::python
