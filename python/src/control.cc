// The control layer from Python: one MPC problem (mpc_problem.h) with the
// robot, Δt, horizon, margins and static map of a scenario, solved by a
// solver of the registry (mpc_solver.h) with the same verification by exact
// simulation the executive relies on.

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "strata/control/mpc_problem.h"
#include "strata/control/mpc_solver.h"
#include "strata/executive/executive_config.h"
#include "strata/experiment/mission_output.h"
#include "strata/scenario/scenario.h"

namespace strata::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Rows of `cols` numbers; `what` names the argument in the error.
Array rows_of(const py::object& value, py::ssize_t cols, const char* what) {
  Array a = Array::ensure(value);
  if (!a) throw py::type_error(std::string(what) + ": an array of numbers");
  if (a.ndim() == 1 && a.shape(0) == cols) a = a.reshape({py::ssize_t{1}, cols});
  if (a.ndim() != 2 || a.shape(1) != cols) {
    throw py::value_error(std::string(what) + ": shape (n, " + std::to_string(cols) + ") expected");
  }
  return a;
}

// The problem and the scenario whose map it borrows.
struct Problem {
  std::shared_ptr<const Scenario> scenario;
  MpcProblem problem;
};

Problem make_problem(const std::shared_ptr<Scenario>& scenario, const py::object& x0,
                     const py::object& reference, const py::object& persons, const py::object& goal,
                     const std::string& z0, const py::object& previous_input, bool static_map,
                     const py::object& settings) {
  Problem out;
  {
    ExecutiveConfig unused;
    out.scenario = std::make_shared<const Scenario>(
        with_settings(scenario ? *scenario : builtin_kitchen(), setting_strings(settings), unused));
  }
  MpcProblem& p = out.problem;
  const Scenario& sc = *out.scenario;
  p.robot = sc.robot;
  p.config = sc.control;
  const int h = p.config.horizon;
  const Array x = rows_of(x0, 3, "x0");
  if (x.shape(0) != 1) throw py::value_error("x0: one state (x m, y m, φ rad)");
  p.x0 = RobotState(x.at(0, 0), x.at(0, 1), x.at(0, 2));
  if (z0 != "z1" && z0 != "z2") throw py::value_error("z0: 'z1' (full speed) or 'z2' (slow)");
  p.z0 = z0 == "z2" ? RobotLocation::kZ2 : RobotLocation::kZ1;
  if (reference.is_none()) {
    p.reference.assign(static_cast<std::size_t>(h), p.x0);  // hold the current pose
  } else {
    const Array y = rows_of(reference, 3, "reference");
    if (y.shape(0) != h) {
      throw py::value_error("reference: " + std::to_string(h) +
                            " rows y(t_k+1) .. y(t_k+H) expected (control.horizon), got " +
                            std::to_string(y.shape(0)));
    }
    for (py::ssize_t j = 0; j < h; ++j)
      p.reference.emplace_back(y.at(j, 0), y.at(j, 1), y.at(j, 2));
  }
  if (!persons.is_none()) {
    for (const py::handle item : persons) {
      const auto pair = item.cast<py::tuple>();
      if (pair.size() != 2) throw py::value_error("persons: (radius_m, positions) pairs");
      PredictedDisc disc{.radius_m = pair[0].cast<double>(), .positions = {}};
      const Array q = rows_of(py::reinterpret_borrow<py::object>(pair[1]), 2, "persons positions");
      if (q.shape(0) != h + 1) {
        throw py::value_error("persons: " + std::to_string(h + 1) +
                              " positions q(t_k) .. q(t_k+H) per person expected, got " +
                              std::to_string(q.shape(0)));
      }
      for (py::ssize_t j = 0; j <= h; ++j) disc.positions.emplace_back(q.at(j, 0), q.at(j, 1));
      p.persons.push_back(std::move(disc));
    }
  }
  if (!goal.is_none()) {
    const auto pair = goal.cast<py::tuple>();
    if (pair.size() != 2) throw py::value_error("goal: ((x, y), radius_m)");
    const Array c = rows_of(py::reinterpret_borrow<py::object>(pair[0]), 2, "goal centre");
    p.has_goal = true;
    p.goal = GoalRegion{.center = Vec2(c.at(0, 0), c.at(0, 1)), .radius_m = pair[1].cast<double>()};
  }
  if (!previous_input.is_none()) {
    const Array u = rows_of(previous_input, 2, "previous_input");
    p.previous_input = RobotInput(u.at(0, 0), u.at(0, 1));
  }
  p.map = static_map ? &sc.distance_field : nullptr;
  return out;
}

// One row per Eigen vector (states, inputs).
template <typename Vector>
py::array_t<double> matrix(const std::vector<Vector>& rows) {
  const auto cols = static_cast<py::ssize_t>(Vector::RowsAtCompileTime);
  py::array_t<double> a({static_cast<py::ssize_t>(rows.size()), cols});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (py::ssize_t c = 0; c < cols; ++c) v(static_cast<py::ssize_t>(i), c) = rows[i](c);
  }
  return a;
}

MpcResult solve(const Problem& p, const std::string& solver, const py::object& warm_start) {
  const std::unique_ptr<MpcSolver> s = make_mpc_solver(solver, p.problem.config);
  std::vector<RobotInput> warm;
  if (!warm_start.is_none()) {
    const Array u = rows_of(warm_start, 2, "warm_start");
    for (py::ssize_t j = 0; j < u.shape(0); ++j) warm.emplace_back(u.at(j, 0), u.at(j, 1));
  }
  std::unique_ptr<MpcWorkspace> workspace;
  const py::gil_scoped_release unlocked;
  return s->solve(p.problem, warm, workspace);
}

}  // namespace

void bind_control(py::module_& m) {
  py::class_<Problem>(
      m, "MpcProblem",
      "One MPC problem of the control layer (SPEC §1.3): from the state x0 = (x m, y m,\n"
      "φ rad) in location z0, follow the reference y(t_k+1) .. y(t_k+H) (H rows; default:\n"
      "hold x0) outside every person's forbidden circle (persons: (radius_m, positions)\n"
      "pairs with H + 1 positions each, the person's own radius), clear of the scenario's\n"
      "static map, ending in goal ((x, y), radius_m) when given. Robot, Δt, H, margins and\n"
      "weights are the scenario's (default: the built-in kitchen), with `settings` applied.")
      .def(py::init(&make_problem), py::kw_only(), py::arg("scenario") = nullptr, py::arg("x0"),
           py::arg("reference") = py::none(), py::arg("persons") = py::none(),
           py::arg("goal") = py::none(), py::arg("z0") = "z1",
           py::arg("previous_input") = py::none(), py::arg("static_map") = true,
           py::arg("settings") = py::none())
      .def_property_readonly("horizon", [](const Problem& p) { return p.problem.horizon(); })
      .def_property_readonly("dt_s", [](const Problem& p) { return p.problem.config.dt_s; })
      .def_property_readonly("robot_radius_m",
                             [](const Problem& p) { return p.problem.robot.radius_m; })
      .def_property_readonly("person_margin_m",
                             [](const Problem& p) { return p.problem.config.person_margin_m; })
      .def_property_readonly(
          "input_bounds",
          [](const Problem& p) {
            const RobotParams& r = p.problem.robot;
            return py::make_tuple(py::make_tuple(r.speed_min_m_s, r.speed_max_m_s),
                                  py::make_tuple(r.turn_rate_min_rad_s, r.turn_rate_max_rad_s));
          },
          "((v_min, v_max) m/s, (ω_min, ω_max) rad/s)")
      .def_property_readonly("num_persons",
                             [](const Problem& p) { return p.problem.num_persons(); })
      .def_property_readonly("num_constraints",
                             [](const Problem& p) { return p.problem.num_constraints(); })
      .def_property_readonly(
          "x0", [](const Problem& p) { return matrix(std::vector<RobotState>{p.problem.x0}); })
      .def_property_readonly("reference",
                             [](const Problem& p) { return matrix(p.problem.reference); })
      .def(
          "validate", [](const Problem& p) { return validate_problem(p.problem); },
          "'' when the problem is well formed, else why not");

  py::class_<MpcResult>(m, "MpcResult",
                        "A solver's answer, verified by exact simulation: the braking fallback\n"
                        "unless ok.")
      .def_property_readonly("status", [](const MpcResult& r) { return to_string(r.status); })
      .def_property_readonly("ok", &MpcResult::ok)
      .def_property_readonly(
          "inputs", [](const MpcResult& r) { return matrix(r.inputs); },
          "u_0 .. u_{H-1}: (v m/s, ω rad/s) rows")
      .def_property_readonly(
          "states", [](const MpcResult& r) { return matrix(r.states); },
          "x_0 .. x_H by exact simulation: (x m, y m, φ rad) rows")
      .def_readonly("cost", &MpcResult::cost)
      .def_readonly("iterations", &MpcResult::iterations)
      .def_readonly("max_violation", &MpcResult::max_violation)
      .def_readonly("solve_time_us", &MpcResult::solve_time_us)
      .def_readonly("used_fallback", &MpcResult::used_fallback)
      .def_readonly("message", &MpcResult::message)
      .def_property_readonly(
          "cause",
          [](const MpcResult& r) {
            return py::dict(py::arg("kind") = to_string(r.cause.kind),
                            py::arg("person") = r.cause.person, py::arg("step") = r.cause.step,
                            py::arg("amount") = r.cause.amount);
          },
          "the worst violated constraint (kind none when feasible)")
      .def("__repr__", [](const MpcResult& r) {
        return std::string("<strata.MpcResult ") + to_string(r.status) +
               " cost=" + std::to_string(r.cost) + ">";
      });

  m.def("solve", &solve, py::arg("problem"), py::arg("solver") = "native",
        py::arg("warm_start") = py::none(),
        "Solves one MpcProblem with a solver of strata.mpc_solvers() (native, ipopt, mppi,\n"
        "...), starting from warm_start (H rows of (v, ω); default: the reference's\n"
        "feed-forward guess).");
  m.def("mpc_solvers", &mpc_solver_names, "the MPC solvers' names");
}

}  // namespace strata::python
