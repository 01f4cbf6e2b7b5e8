// The planning layer from Python: one planned leg (`strata plan`), finite
// MDPs (`strata mdp`) and a step-by-step environment over a Σ, so that a
// learner written in Python meets the episodes the built-in learners see.

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "strata/core/error.h"
#include "strata/core/rng.h"
#include "strata/executive/executive_config.h"
#include "strata/experiment/mdp_learn.h"
#include "strata/experiment/mission_output.h"
#include "strata/experiment/plan_leg.h"
#include "strata/planning/abstraction.h"
#include "strata/planning/mdp_file.h"
#include "strata/planning/person_penalty.h"
#include "strata/planning/planner.h"
#include "strata/scenario/scenario.h"

namespace strata::python {
namespace {

py::array_t<double> array_of(const std::vector<double>& values) {
  py::array_t<double> a(static_cast<py::ssize_t>(values.size()));
  auto v = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < values.size(); ++i) v(static_cast<py::ssize_t>(i)) = values[i];
  return a;
}

// A Σ with the episode rules a problem adds: person penalties (a scenario's
// leg), the reward of a refused move and the episode's step limit.
struct Mdp {
  std::shared_ptr<const TransitionSystem> system;
  std::shared_ptr<const StepPenalties> penalties;  // null: none
  double blocked_reward = -10.0;
  int max_steps = 1000;
  std::string source;
  std::vector<Pose2> poses;  // each state's representative pose (a scenario's leg)

  const TransitionSystem& sys() const { return *system; }
  void check_state(StateId s) const {
    if (s < 0 || s >= sys().num_states()) {
      throw py::index_error("state " + std::to_string(s) + " out of range [0, " +
                            std::to_string(sys().num_states()) + ")");
    }
  }
  void check_action(ActionId a) const {
    if (a < 0 || a >= sys().num_actions()) {
      throw py::index_error("action " + std::to_string(a) + " out of range [0, " +
                            std::to_string(sys().num_actions()) + ")");
    }
  }
};

// One episode at a time over an Mdp, with the rules of planner.h: start in
// the start state at step 0; the successor drawn by δ's probabilities (one
// uniform draw, as the learners draw it); a move into a forbidden state is
// refused (stay, blocked_reward); entering s' at step k + 1 costs the
// penalty at (k + 1, s'); entering a goal, or a state without actions, ends
// the episode; it is cut after max_steps steps.
class Environment {
 public:
  Environment(Mdp mdp, std::uint64_t seed, std::optional<int> max_steps)
      : mdp_(std::move(mdp)), rng_(seed), max_steps_(max_steps.value_or(mdp_.max_steps)) {
    if (max_steps_ < 1) throw py::value_error("max_steps must be at least 1");
  }

  StateId reset(std::optional<std::uint64_t> seed) {
    if (seed) rng_ = Rng(*seed);
    state_ = mdp_.sys().start();
    step_ = 0;
    done_ = false;
    return state_;
  }

  py::tuple step(ActionId a) {
    if (done_) throw py::value_error("the episode has ended: call reset()");
    mdp_.check_action(a);
    const TransitionSystem& sys = mdp_.sys();
    if (!sys.available(state_, a)) {
      throw py::value_error("action " + std::to_string(a) + " (" + sys.action_name(a) +
                            ") is not available in state " + std::to_string(state_) + " (" +
                            sys.state_name(state_) + "): see available_actions()");
    }
    const std::int32_t begin = sys.begin(state_, a);
    const std::int32_t count = sys.end(state_, a) - begin;
    std::int32_t i = 0;
    if (count > 1) {
      const double u = rng_.uniform01();
      const auto cumulative = sys.successor_cumulative();
      for (std::int32_t j = 0; j + 1 < count; ++j) i += cumulative[begin + j] <= u;
    }
    StateId next = sys.successor_states()[begin + i];
    double reward = sys.successor_rewards()[begin + i];
    const bool refused = sys.is_forbidden(next);
    if (refused) {
      next = state_;
      reward = mdp_.blocked_reward;
    }
    if (mdp_.penalties) reward -= mdp_.penalties->at(step_ + 1, next);
    ++step_;
    state_ = next;
    const bool goal = sys.is_goal(next);
    const bool dead_end = sys.available_actions(next).empty();
    const bool truncated = !goal && !dead_end && step_ >= max_steps_;
    done_ = goal || dead_end || truncated;
    py::dict info(py::arg("step") = step_, py::arg("state_name") = sys.state_name(next),
                  py::arg("goal") = goal, py::arg("refused") = refused,
                  py::arg("truncated") = truncated,
                  py::arg("available_actions") = available_actions(next));
    return py::make_tuple(next, reward, done_, info);
  }

  std::vector<ActionId> available_actions(std::optional<StateId> s) const {
    const StateId state = s.value_or(state_);
    mdp_.check_state(state);
    const auto a = mdp_.sys().available_actions(state);
    return {a.begin(), a.end()};
  }

  const Mdp& mdp() const { return mdp_; }
  StateId state() const { return state_; }
  int steps() const { return step_; }
  int max_steps() const { return max_steps_; }

 private:
  Mdp mdp_;
  Rng rng_;
  int max_steps_;
  StateId state_ = 0;
  int step_ = 0;
  bool done_ = true;
};

// The leg's Σ of a scenario (the abstraction `strata plan` plans on) with
// the persons' penalties of the chosen forecast.
Mdp scenario_leg(const Scenario& scenario, const std::string& start, const std::string& goal,
                 const std::string& persons, std::optional<std::uint64_t> seed,
                 const py::object& settings) {
  if (persons != "tracked" && persons != "oracle" && persons != "none") {
    throw InputError({}, "persons",
                     "unknown person forecast '" + persons + "' (tracked, oracle or none)");
  }
  ExecutiveConfig unused;
  const Scenario sc = with_settings(scenario, setting_strings(settings), unused);
  const Place& from = place_or_throw(sc, start, "start");
  const Place& to = place_or_throw(sc, goal, "goal");
  const PlanningConfig& cfg = sc.planning;
  const AbstractionParams ap = AbstractionParams::from(cfg);
  Mdp mdp;
  {
    const py::gil_scoped_release unlocked;
    const Abstraction abstraction(sc.distance_field, sc.robot, ap,
                                  lattice_seeds(sc.robot_start, sc.places));
    mdp.system = std::make_shared<const TransitionSystem>(
        leg_system(abstraction, from, to, cfg.goal_radius_m));
    if (persons != "none" && !sc.persons.empty()) {
      mdp.penalties = std::make_shared<const StepPenalties>(
          person_penalties(abstraction, person_forecasts(sc, cfg, persons, seed.value_or(sc.seed)),
                           cfg.person_penalty, cfg.person_margin_m));
    }
    for (StateId s = 0; s < mdp.system->num_states(); ++s) {
      mdp.poses.push_back(abstraction.representative(s));
    }
  }
  mdp.blocked_reward = ap.obstacle_reward;
  mdp.max_steps = cfg.max_steps;
  mdp.source = sc.source + ": " + from.name + " -> " + to.name;
  return mdp;
}

// What plan() keeps: the leg's summary, curves and reference.
struct Plan {
  LegPlan leg;
};

}  // namespace

void bind_planning(py::module_& m) {
  py::class_<Mdp>(m, "Mdp",
                  "A finite MDP Σ = (S, A, δ): from a file (Mdp.load, the format of `strata mdp`)\n"
                  "or a scenario's leg (Scenario.leg), with the episode rules of its problem.")
      .def_static(
          "load",
          [](const py::object& path) {
            Mdp mdp;
            mdp.source = path_text(path);
            mdp.system = std::make_shared<const TransitionSystem>(load_mdp_file(mdp.source));
            return mdp;
          },
          py::arg("path"), "Loads a YAML or JSON MDP file; raises InputError with its location.")
      .def(
          "learn",
          [](const Mdp& mdp, const std::string& learner, int episodes, double alpha, double gamma,
             double epsilon, double epsilon_decay, std::optional<int> max_steps,
             std::uint64_t seed) {
            const MdpLearnOptions o{.learner = learner,
                                    .episodes = episodes,
                                    .epsilon = epsilon,
                                    .epsilon_decay = epsilon_decay,
                                    .alpha = alpha,
                                    .gamma = gamma,
                                    .max_steps = max_steps.value_or(mdp.max_steps),
                                    .seed = seed,
                                    .penalties = mdp.penalties.get(),
                                    .blocked_reward = mdp.blocked_reward};
            nlohmann::json j;
            {
              const py::gil_scoped_release unlocked;
              j = learn_mdp(mdp.sys(), o);
            }
            return to_python(j).cast<py::dict>();
          },
          py::kw_only(), py::arg("learner") = "sarsa", py::arg("episodes") = 500,
          py::arg("alpha") = 0.5, py::arg("gamma") = 0.99, py::arg("epsilon") = 0.1,
          py::arg("epsilon_decay") = 1.0, py::arg("max_steps") = py::none(), py::arg("seed") = 1,
          "Learns with a built-in learner (strata.learners()): the dict of `strata mdp --json`\n"
          "(returns, greedy_path, greedy_return, optimal_return, ...).")
      .def(
          "environment",
          [](const Mdp& mdp, std::uint64_t seed, std::optional<int> max_steps) {
            return Environment(mdp, seed, max_steps);
          },
          py::kw_only(), py::arg("seed") = 1, py::arg("max_steps") = py::none(),
          "A step-by-step environment over this Σ (strata.Environment).")
      .def_property_readonly("num_states", [](const Mdp& d) { return d.sys().num_states(); })
      .def_property_readonly("num_actions", [](const Mdp& d) { return d.sys().num_actions(); })
      .def_property_readonly("num_transitions",
                             [](const Mdp& d) { return d.sys().num_transitions(); })
      .def_property_readonly("states",
                             [](const Mdp& d) {
                               std::vector<std::string> names;
                               for (StateId s = 0; s < d.sys().num_states(); ++s) {
                                 names.push_back(d.sys().state_name(s));
                               }
                               return names;
                             })
      .def_property_readonly("actions",
                             [](const Mdp& d) {
                               std::vector<std::string> names;
                               for (ActionId a = 0; a < d.sys().num_actions(); ++a) {
                                 names.push_back(d.sys().action_name(a));
                               }
                               return names;
                             })
      .def_property_readonly("start", [](const Mdp& d) { return d.sys().start(); })
      .def_property_readonly("goals", [](const Mdp& d) { return d.sys().goals(); })
      .def_readonly("blocked_reward", &Mdp::blocked_reward)
      .def_readonly("max_steps", &Mdp::max_steps)
      .def_readonly("source", &Mdp::source)
      .def_property_readonly(
          "has_penalties", [](const Mdp& d) { return d.penalties != nullptr; },
          "the leg's rewards include the persons' time-indexed penalties")
      .def_property_readonly(
          "state_poses",
          [](const Mdp& d) {
            py::array_t<double> a({static_cast<py::ssize_t>(d.poses.size()), py::ssize_t{3}});
            auto v = a.mutable_unchecked<2>();
            for (std::size_t i = 0; i < d.poses.size(); ++i) {
              const auto k = static_cast<py::ssize_t>(i);
              v(k, 0) = d.poses[i].x;
              v(k, 1) = d.poses[i].y;
              v(k, 2) = d.poses[i].phi;
            }
            return a;
          },
          "a scenario leg's representative pose (x m, y m, φ rad) of each state; (0, 3) for files")
      .def(
          "available_actions",
          [](const Mdp& d, StateId s) {
            d.check_state(s);
            const auto a = d.sys().available_actions(s);
            return std::vector<ActionId>(a.begin(), a.end());
          },
          py::arg("state"))
      .def(
          "successors",
          [](const Mdp& d, StateId s, ActionId a) {
            d.check_state(s);
            d.check_action(a);
            py::list out;
            for (const Successor& x : d.sys().successors(s, a)) {
              out.append(py::make_tuple(x.to, x.probability, x.reward));
            }
            return out;
          },
          py::arg("state"), py::arg("action"), "δ(s, a) as (to, probability, reward) tuples")
      .def("is_goal",
           [](const Mdp& d, StateId s) {
             d.check_state(s);
             return d.sys().is_goal(s);
           })
      .def("__repr__", [](const Mdp& d) {
        return "<strata.Mdp " + d.source + ": " + std::to_string(d.sys().num_states()) +
               " states, " + std::to_string(d.sys().num_actions()) + " actions>";
      });

  py::class_<Environment>(
      m, "Environment",
      "Episodes over an Mdp one step at a time, in the Gymnasium style: reset() -> state,\n"
      "step(action) -> (state, reward, done, info). States and actions are indices;\n"
      "info holds step, state_name, goal, refused, truncated and available_actions.\n"
      "The rules are the built-in learners': a move into a forbidden state is refused\n"
      "(stay, blocked_reward), a scenario leg's persons cost their time-indexed penalty,\n"
      "a goal ends the episode, max_steps cuts it (info['truncated']).")
      .def(py::init([](const Mdp& mdp, std::uint64_t seed, std::optional<int> max_steps) {
             return Environment(mdp, seed, max_steps);
           }),
           py::arg("mdp"), py::kw_only(), py::arg("seed") = 1, py::arg("max_steps") = py::none())
      .def("reset", &Environment::reset, py::arg("seed") = py::none(),
           "Starts an episode in the start state (re-seeding the draws when seed is given).")
      .def("step", &Environment::step, py::arg("action"))
      .def("available_actions", &Environment::available_actions, py::arg("state") = py::none(),
           "the actions available in `state` (default: the current state)")
      .def_property_readonly("state", &Environment::state)
      .def_property_readonly("steps", &Environment::steps)
      .def_property_readonly("max_steps", &Environment::max_steps)
      .def_property_readonly("num_states",
                             [](const Environment& e) { return e.mdp().sys().num_states(); })
      .def_property_readonly("num_actions",
                             [](const Environment& e) { return e.mdp().sys().num_actions(); })
      .def_property_readonly("mdp", &Environment::mdp);

  py::class_<Plan, std::shared_ptr<Plan>>(
      m, "Plan",
      "One planned leg (`strata plan`): its keys as attributes (plan.plan_reached_goal,\n"
      "plan.optimal_return, plan.plan for the action names, ...; all in plan.summary), the\n"
      "learning curves and the reference trajectory as arrays.")
      .def_property_readonly("summary", [](const Plan& p) { return to_python(p.leg.summary); })
      .def("__getattr__",
           [](const Plan& p, const std::string& name) -> py::object {
             if (const auto it = p.leg.summary.find(name); it != p.leg.summary.end()) {
               if (name == "learning_curve" || name == "greedy_curve") {
                 std::vector<double> v;
                 for (const EpisodeStats& e : p.leg.episodes) {
                   v.push_back(name == "learning_curve" ? e.total_reward : e.greedy_return);
                 }
                 return array_of(v);  // NaN where the summary has null
               }
               return to_python(*it);
             }
             throw py::attribute_error("strata.Plan has no attribute '" + name + "'");
           })
      .def_property_readonly(
          "reached_goal", [](const Plan& p) { return p.leg.reached_goal; },
          "the greedy plan reaches the goal")
      .def_property_readonly(
          "reference",
          [](const Plan& p) {
            py::array_t<double> a(
                {static_cast<py::ssize_t>(p.leg.reference.size()), py::ssize_t{4}});
            auto v = a.mutable_unchecked<2>();
            for (std::size_t i = 0; i < p.leg.reference.size(); ++i) {
              for (int c = 0; c < 4; ++c) v(static_cast<py::ssize_t>(i), c) = p.leg.reference[i][c];
            }
            return a;
          },
          "y(t) from the start place's pose: (t s, x m, y m, φ rad) rows")
      .def_property_readonly("notes", [](const Plan& p) { return p.leg.notes; });

  m.def(
      "plan",
      [](const Scenario& scenario, const std::string& start, const std::string& goal,
         const std::string& learner, const std::string& init, const std::string& persons,
         std::optional<std::uint64_t> seed, std::optional<int> episodes, const py::object& settings,
         const py::object& experience, bool experience_read_only) {
        ExecutiveConfig unused;
        const Scenario sc = with_settings(scenario, setting_strings(settings), unused);
        LegPlanOptions o{.from = start,
                         .to = goal,
                         .learner = learner,
                         .init = init,
                         .seed = seed,
                         .episodes = episodes,
                         .persons = persons,
                         .use_experience = !experience.is_none(),
                         .experience_read_only = experience_read_only,
                         .experience_path = experience.is_none() ? "" : path_text(experience)};
        auto plan = std::make_shared<Plan>();
        {
          const py::gil_scoped_release unlocked;
          plan->leg = plan_leg(sc, o);
        }
        return plan;
      },
      py::arg("scenario"), py::arg("start"), py::arg("goal"), py::kw_only(),
      py::arg("learner") = "", py::arg("init") = "", py::arg("persons") = "tracked",
      py::arg("seed") = py::none(), py::arg("episodes") = py::none(),
      py::arg("settings") = py::none(), py::arg("experience") = py::none(),
      py::arg("experience_read_only") = false,
      "Plans one leg between two places on Σ (`strata plan --json`): learner and init default\n"
      "to the scenario's planning block, persons is tracked, oracle or none. No experience\n"
      "store is read or written unless `experience` is a path.");

  // Scenario.leg: defined here, beside the Mdp it returns.
  auto scenario =
      py::reinterpret_borrow<py::class_<Scenario, std::shared_ptr<Scenario>>>(m.attr("Scenario"));
  scenario.def("leg", &scenario_leg, py::arg("start"), py::arg("goal"), py::kw_only(),
               py::arg("persons") = "none", py::arg("seed") = py::none(),
               py::arg("settings") = py::none(),
               "The Σ `strata plan` plans this leg on, as an Mdp (with the persons' penalties\n"
               "of the `tracked` or `oracle` forecast, or none).");

  m.def("learners", &planner_names, "the built-in learners' names");
}

}  // namespace strata::python
