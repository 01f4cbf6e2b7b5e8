// One planned leg (plan_leg.h), moved here from the CLI's `strata plan` so
// that the Python module plans exactly as the command does.

#include "strata/experiment/plan_leg.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

#include "strata/control/person_prediction.h"
#include "strata/core/error.h"
#include "strata/core/rng.h"
#include "strata/experiment/json_number.h"
#include "strata/hybrid/person.h"
#include "strata/knowledge/experience_store.h"
#include "strata/planning/convergence.h"
#include "strata/planning/learners.h"
#include "strata/planning/q_experience.h"
#include "strata/planning/value_iteration.h"

namespace strata {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

const Place& place_or_throw(const Scenario& sc, const std::string& name, const std::string& field) {
  if (const Place* p = sc.find_place(name)) return *p;
  std::string known;
  for (const Place& p : sc.places) known += (known.empty() ? "" : ", ") + p.name;
  throw InputError({}, field,
                   "unknown place '" + name + "' in " + sc.source + " (known: " + known + ")");
}

std::vector<RouteForecast> person_forecasts(const Scenario& sc, const PlanningConfig& cfg,
                                            const std::string& mode, std::uint64_t seed) {
  std::vector<RouteForecast> out;
  const double step = cfg.primitive_time_s;
  const int steps = static_cast<int>(std::ceil(cfg.person_forecast_s / step));
  if (mode == "oracle") {
    for (const PersonSpec& p : sc.persons) {
      out.push_back(forecast_route(p.route, p.loop, 0.5 * (p.speed_min_m_s + p.speed_max_m_s),
                                   0.5 * (p.dwell_min_s + p.dwell_max_s), p.radius_m, step, steps));
    }
  } else if (mode == "tracked") {
    const Rng base(seed);
    const double dt = sc.control.dt_s;
    const int observe = static_cast<int>(std::lround(cfg.observe_s / dt));
    for (std::size_t i = 0; i < sc.persons.size(); ++i) {
      const PersonSpec& spec = sc.persons[i];
      PersonAutomaton person(spec, base.derive(2 * i + 1));
      Rng noise = base.derive(2 * i + 2);
      PersonTracker tracker(sc.control.prediction, sc.measurement_noise_m, spec.radius_m);
      tracker.update(person.position() + Vec2(noise.normal(0.0, sc.measurement_noise_m),
                                              noise.normal(0.0, sc.measurement_noise_m)),
                     dt);
      for (int k = 0; k < observe; ++k) {
        person.step(dt);
        tracker.update(person.position() + Vec2(noise.normal(0.0, sc.measurement_noise_m),
                                                noise.normal(0.0, sc.measurement_noise_m)),
                       dt);
      }
      RouteForecast f{.positions = {}, .step_s = step, .radius_m = spec.radius_m};
      for (int k = 0; k <= steps; ++k) {
        f.positions.push_back(tracker.position() + tracker.velocity() * (k * step));
      }
      out.push_back(std::move(f));
    }
  }
  return out;
}

TransitionSystem leg_system(const Abstraction& abstraction, const Place& from, const Place& to,
                            double goal_radius_m) {
  const StateId start = abstraction.nearest_state(from.approach);
  std::vector<StateId> goals = abstraction.states_near(to.approach.position(), goal_radius_m);
  if (goals.empty())
    goals = abstraction.states_of_cell(
        abstraction.cell_of_state(abstraction.nearest_state(to.approach)));
  return abstraction.system().with_start(start).with_goals(goals);
}

LegPlan plan_leg(const Scenario& sc, const LegPlanOptions& args) {
  const auto t0 = args.started;
  LegPlan leg;
  const Place& from = place_or_throw(sc, args.from, "--from");
  const Place& to = place_or_throw(sc, args.to, "--to");
  PlanningConfig cfg = sc.planning;
  if (!args.learner.empty()) cfg.learner = args.learner;
  if (!args.init.empty()) cfg.init = args.init;
  if (args.episodes) cfg.episodes = *args.episodes;
  const std::uint64_t seed = args.seed.value_or(sc.seed);
  const std::string& persons = args.persons;
  if (persons != "tracked" && persons != "oracle" && persons != "none") {
    throw InputError({}, "--persons",
                     "unknown person forecast '" + persons + "' (tracked, oracle or none)");
  }
  if (cfg.init != "static" && cfg.init != "zero") {
    throw InputError({}, "--init", "unknown initialisation '" + cfg.init + "' (static or zero)");
  }
  if (cfg.episodes < 0) {
    throw InputError({}, "--episodes", "must be non-negative, got " + std::to_string(cfg.episodes));
  }

  const AbstractionParams ap = AbstractionParams::from(cfg);
  const std::vector<Pose2> seeds = lattice_seeds(sc.robot_start, sc.places);
  const auto t_build = std::chrono::steady_clock::now();
  const Abstraction abstraction(sc.distance_field, sc.robot, ap, seeds);
  const double build_s = seconds_since(t_build);
  const TransitionSystem system = leg_system(abstraction, from, to, cfg.goal_radius_m);

  StepPenalties penalties;
  if (persons != "none" && !sc.persons.empty()) {
    const std::vector<RouteForecast> forecasts = person_forecasts(sc, cfg, persons, seed);
    penalties = person_penalties(abstraction, forecasts, cfg.person_penalty, cfg.person_margin_m);
  }
  PlanningProblem problem{.system = &system,
                          .start = system.start(),
                          .blocked = {},
                          .penalties = penalties.empty() ? nullptr : &penalties,
                          .blocked_reward = ap.obstacle_reward,
                          .max_steps = cfg.max_steps,
                          .initial_q = {},
                          .greedy_evaluator = {},
                          .episode_max_steps = cfg.episode_max_steps,
                          .max_q_layers = cfg.q_time_layers};
  PlanningProblem static_problem = problem;
  static_problem.penalties = nullptr;

  const LearnerOptions lo = learner_options(cfg);
  const std::unique_ptr<Planner> planner = make_planner(cfg.learner, lo);

  // Initialisation (--init static): stored experience for this (map, robot,
  // goal) or the static solution (the paper); --init zero: zero.
  std::string init_source = cfg.init;
  std::unique_ptr<ExperienceStore> store;
  // The scenario first, as a mission keys its tables (mission_experience.h):
  // the same goal of the same scenario is one table for plan and run.
  const std::string key = sc.name + "/" + q_table_key(sc.grid, sc.robot, ap, system.goals(), seeds);
  const auto t_init = std::chrono::steady_clock::now();
  if (args.use_experience) {
    const std::string path =
        args.experience_path.empty() ? default_experience_path() : args.experience_path;
    if (args.experience_read_only && !std::filesystem::exists(path)) {
      leg.notes.push_back("experience: " + path + " (absent; read-only, nothing read)");
    } else {
      if (const auto dir = std::filesystem::path(path).parent_path(); !dir.empty()) {
        std::filesystem::create_directories(dir);
      }
      store = std::make_unique<ExperienceStore>(path);
      leg.notes.push_back("experience: " + store->path() +
                          (args.experience_read_only ? " (read-only)" : ""));
    }
  }
  if (cfg.init == "static") {
    std::optional<std::vector<double>> stored;
    if (store) stored = load_q_table(*store, key, system.num_states(), system.num_actions());
    problem.initial_q =
        cfg.static_init_policy == "epsilon-greedy"
            ? soft_value_iteration(static_problem, cfg.gamma, cfg.epsilon).q
            : value_iteration(static_problem, cfg.gamma, lo.vi_tolerance, lo.vi_max_iterations).q;
    // Stored experience replaces the static solution unless its greedy policy
    // is worse on this problem (a table stored by an unconverged run).
    if (stored && greedy_expected_return(problem, *stored) >=
                      greedy_expected_return(problem, problem.initial_q)) {
      problem.initial_q = std::move(*stored);
      init_source = "experience";
    }
  } else if (cfg.init != "zero") {
    throw InputError({}, "--init", "unknown initialisation '" + cfg.init + "' (static or zero)");
  }
  const double init_s = seconds_since(t_init);

  Rng rng(seed);
  const PlanningBudget budget{.max_episodes = cfg.episodes};
  const PlanResult result = planner->solve(problem, budget, rng);
  if (result.status == PlanStatus::kInvalidProblem) {
    throw std::runtime_error("planning problem rejected: " + result.message);
  }
  // The plan grounded in the continuous dynamics from the place's pose.
  const GroundedPlan grounded = ground_greedy_plan(abstraction, problem, result.q, from.approach);
  const double wall_s = seconds_since(t0);
  // The stationary (last) time layer is the part that does not depend on
  // this run's person prediction.
  const std::size_t layer_size =
      static_cast<std::size_t>(system.num_states()) * system.num_actions();
  if (store && !args.experience_read_only) {
    store_q_table(*store, key, system.num_states(), system.num_actions(),
                  std::span<const double>(result.q).last(layer_size));
  }

  const auto t_ref = std::chrono::steady_clock::now();
  const double optimal = optimal_expected_return(problem);
  const double static_optimal = optimal_expected_return(static_problem);
  const double reference_s = seconds_since(t_ref);

  const double substep_s = abstraction.substep_s();
  const std::vector<RobotState> y = reference_trajectory(abstraction, from.approach, result.plan);
  for (std::size_t i = 0; i < y.size(); ++i) {
    leg.reference.push_back({static_cast<double>(i) * substep_s, y[i][0], y[i][1], y[i][2]});
  }

  bool deterministic = true;
  for (StateId s = 0; s < system.num_states() && deterministic; ++s) {
    for (ActionId a : system.available_actions(s)) {
      if (system.end(s, a) - system.begin(s, a) != 1) deterministic = false;
    }
  }
  std::vector<double> learning_curve, greedy_curve;
  for (const EpisodeStats& e : result.episodes) {
    learning_curve.push_back(e.total_reward);
    greedy_curve.push_back(e.greedy_return);
  }
  const int to_optimum =
      result.episodes.empty() && !planner->capabilities().learns_from_episodes
          ? 0
          : episodes_to_optimum(result.initial_greedy_return, result.episodes, optimal,
                                budget.convergence_window, cfg.converge_tolerance);
  const int explore = explore_converge_episode(result.episodes, optimal, 10, 1.5);

  nlohmann::json out;
  out["scenario"] = sc.source;
  out["from"] = from.name;
  out["to"] = to.name;
  out["learner"] = std::string(planner->name());
  out["init"] = init_source;
  out["persons"] = persons;
  out["abstraction"] = ap.kind;
  out["deterministic"] = deterministic;
  out["seed"] = seed;
  out["states"] = system.num_states();
  out["actions"] = system.num_actions();
  out["transitions"] = system.num_transitions();
  out["episodes"] = result.episodes.size();
  out["episodes_to_converge"] = to_optimum >= 0 ? nlohmann::json(to_optimum) : nlohmann::json();
  // The earlier measure (within 2 % of the run's own final greedy return).
  out["episodes_to_settle"] = result.convergence_episode >= 0
                                  ? nlohmann::json(result.convergence_episode)
                                  : nlohmann::json();
  out["explore_converge_episode"] = explore >= 0 ? nlohmann::json(explore) : nlohmann::json();
  out["plan_actions"] = result.plan.size();
  out["plan_reached_goal"] = result.ok();
  if (!result.ok()) out["plan_message"] = result.message;
  std::vector<std::string> names;
  for (ActionId a : result.plan) names.push_back(system.action_name(a));
  out["plan"] = names;
  out["grounded_plan_actions"] = grounded.actions.size();
  out["grounded_reached_goal"] = grounded.reached_goal;
  out["grounding_error_max_m"] = abstraction.grounding_error(grounded);
  out["greedy_return"] = number_or_null(result.greedy_return);
  out["initial_greedy_return"] = number_or_null(result.initial_greedy_return);
  // "initial": learning ended worse than it started, so the plan follows the
  // initial table (PlanningBudget::keep_better_initial); the curve shows both.
  out["policy"] = result.kept_initial ? "initial" : "learned";
  out["plan_return"] = number_or_null(result.plan_return);
  out["plan_cycles"] = result.plan_cycles;
  out["optimal_return"] = optimal;
  out["static_optimal_return"] = static_optimal;
  out["updates"] = result.updates;
  out["build_time_s"] = build_s;
  out["init_time_s"] = init_s;
  out["learn_time_s"] = result.wall_time_s;
  out["wall_time_s"] = wall_s;
  out["reference_time_s"] = reference_s;
  nlohmann::json lc = nlohmann::json::array(), gc = nlohmann::json::array();
  for (double v : learning_curve) lc.push_back(v);
  for (double v : greedy_curve) gc.push_back(number_or_null(v));
  out["learning_curve"] = lc;
  out["greedy_curve"] = gc;
  out["experience"] = store ? nlohmann::json(store->path()) : nlohmann::json();
  out["experience_key"] = key;
  leg.summary = std::move(out);
  leg.episodes = result.episodes;
  leg.reached_goal = result.ok();
  return leg;
}

}  // namespace strata
