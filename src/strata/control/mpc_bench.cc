#include "strata/control/mpc_bench.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <numbers>

#include "strata/control/experience_policy.h"
#include "strata/control/mpc_solver.h"
#include "strata/control/person_prediction.h"
#include "strata/core/cpu_time.h"
#include "strata/knowledge/knowledge_base.h"

namespace strata {
namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

const RobotState& path_at(const std::vector<RobotState>& path, std::size_t i) {
  return path[std::min(i, path.size() - 1)];
}

MpcProblem base_problem(const MpcBenchSetup& s) {
  MpcProblem p;
  p.robot = s.robot;
  p.config = s.control;
  p.map = s.map;
  return p;
}

void fill_reference(const MpcBenchSetup& s, const std::vector<RobotState>& path, std::size_t k,
                    MpcProblem& p) {
  p.reference.clear();
  for (int j = 1; j <= s.control.horizon; ++j) {
    p.reference.push_back(path_at(path, k + static_cast<std::size_t>(j)));
  }
  // Unwrap the reference headings next to the robot's, so the feed-forward
  // guess turns the short way.
  for (RobotState& y : p.reference) y[2] = p.x0[2] + wrap_angle(y[2] - p.x0[2]);
}

bool clear_of_map(const MpcBenchSetup& s, const Vec2& pos, double radius) {
  return !s.map || s.map->distance(pos) >= radius;
}

}  // namespace

std::vector<MpcProblem> random_mpc_problems(const MpcBenchSetup& s, int n, Rng& rng) {
  std::vector<MpcProblem> out;
  if (s.paths.empty()) return out;
  const int h = s.control.horizon;
  const double dt = s.control.dt_s;
  const double need_robot = s.robot.radius_m + s.control.static_margin_m + 0.02;
  while (static_cast<int>(out.size()) < n) {
    const auto& path = s.paths[rng.uniform_index(s.paths.size())];
    const std::size_t k = rng.uniform_index(std::max<std::size_t>(path.size() - 1, 1));
    MpcProblem p = base_problem(s);
    const RobotState& on = path[k];
    p.x0 = RobotState(on[0] + rng.normal(0.0, 0.1), on[1] + rng.normal(0.0, 0.1),
                      wrap_angle(on[2] + rng.normal(0.0, 0.15)));
    if (!clear_of_map(s, p.x0.head<2>(), need_robot)) continue;
    fill_reference(s, path, k, p);
    bool ok = true;
    for (int i = 0; i < s.persons && ok; ++i) {
      PredictedDisc f;
      f.radius_m = s.person_radius_m;
      const double ahead_m = rng.uniform(0.5, 3.0);
      // Path samples are Δt apart; walk along until `ahead_m` is covered.
      std::size_t idx = k;
      double covered = 0.0;
      while (idx + 1 < path.size() && covered < ahead_m) {
        covered += (path[idx + 1].head<2>() - path[idx].head<2>()).norm();
        ++idx;
      }
      const Vec2 q0 = path[idx].head<2>() + Vec2(rng.normal(0.0, 0.6), rng.normal(0.0, 0.6));
      Vec2 vel = Vec2::Zero();
      if (!rng.bernoulli(0.2)) {
        const double speed = rng.uniform(0.2, 1.0);
        const double dir = rng.uniform(-std::numbers::pi, std::numbers::pi);
        vel = speed * Vec2(std::cos(dir), std::sin(dir));
      }
      const double clear = s.robot.radius_m + f.radius_m + s.control.person_margin_m + 0.05;
      if ((q0 - p.x0.head<2>()).norm() < clear || !clear_of_map(s, q0, f.radius_m)) {
        ok = false;
        break;
      }
      for (int j = 0; j <= h; ++j) f.positions.push_back(q0 + (j * dt) * vel);
      p.persons.push_back(std::move(f));
    }
    if (!ok) continue;
    p.z0 = location_at_step(p, p.x0.head<2>(), 0);
    // The robot is moving as it follows the path: its applied input is the
    // feed-forward of the reference with some error, within the bounds.
    MpcProblem at_rest = p;
    at_rest.robot.accel_limit_m_s2 = at_rest.robot.turn_accel_limit_rad_s2 =
        std::numeric_limits<double>::infinity();
    std::vector<RobotInput> ff(static_cast<std::size_t>(h));
    reference_guess(at_rest, ff);
    p.previous_input = (ff[0] + RobotInput(rng.normal(0.0, 0.1), rng.normal(0.0, 0.2)))
                           .cwiseMax(p.robot.input_min())
                           .cwiseMin(p.robot.input_max());
    out.push_back(std::move(p));
  }
  return out;
}

bool independent_contact(const MpcProblem& p, std::span<const RobotState> states, int steps,
                         const std::function<Vec2(int, double)>& truth,
                         std::span<const double> radii) {
  const double dt = p.config.dt_s;
  const int n = std::min<int>(steps, static_cast<int>(states.size()) - 1);
  for (int j = 0; j < n; ++j) {
    const Vec2 a = states[static_cast<std::size_t>(j)].head<2>();
    const Vec2 b = states[static_cast<std::size_t>(j) + 1].head<2>();
    for (int sub = 1; sub <= kCheckSubsteps; ++sub) {
      const double f = static_cast<double>(sub) / kCheckSubsteps;
      // The automaton's step is a straight segment at the heading of x_j.
      const Vec2 pos = a + f * (b - a);
      const double t = (j + f) * dt;
      for (std::size_t i = 0; i < radii.size(); ++i) {
        const Vec2 q = truth(static_cast<int>(i), t);
        if ((pos - q).norm() < p.robot.radius_m + radii[i]) return true;
      }
      if (p.map && p.map->distance(pos) < p.robot.radius_m) return true;
    }
  }
  return false;
}

KbLookupFixture make_kb_lookup_fixture(const MpcBenchSetup& setup, int entries, int queries,
                                       Rng& rng) {
  KnowledgeConfig cfg = setup.knowledge;
  cfg.capacity = std::max(entries, 1);
  // The scenario's tree (knowledge_base.index); the linear oracle would time
  // a scan of every entry, not the index the policy runs on.
  if (cfg.index == "linear") cfg.index = "kdtree";
  KbLookupFixture f;
  f.kb = std::make_unique<KnowledgeBase>(cfg);
  KnowledgeBase& kb = *f.kb;
  const std::vector<RobotInput> no_inputs;
  std::vector<Situation> kept;
  const int keep_every = std::max(1, entries / std::max(queries, 1));
  int drawn = 0;
  // Problems are drawn in chunks to keep memory small.
  while (static_cast<int>(kb.size()) < entries) {
    const int chunk = std::min(5000, entries - static_cast<int>(kb.size()));
    for (const MpcProblem& p : random_mpc_problems(setup, chunk, rng)) {
      Situation s = situation_of(p, no_inputs, 0.0);
      if (drawn++ % keep_every == 0 && static_cast<int>(kept.size()) < queries) kept.push_back(s);
      kb.insert(std::move(s));
    }
  }
  const double sigma = setup.measurement_noise_m;
  for (Situation s : kept) {
    s.robot[0] += rng.normal(0.0, sigma);
    s.robot[1] += rng.normal(0.0, sigma);
    s.robot[2] += rng.normal(0.0, sigma);
    for (PersonSnapshot& q : s.persons)
      q.position += Vec2(rng.normal(0.0, sigma), rng.normal(0.0, sigma));
    canonicalize(s);
    f.revisit.push_back(kb.key_of(s));
  }
  for (const MpcProblem& p : random_mpc_problems(setup, queries, rng)) {
    f.novel.push_back(kb.key_of(situation_of(p, no_inputs, 0.0)));
  }
  return f;
}

KbLookupTimes measure_kb_lookup_us(const MpcBenchSetup& setup, int entries, int queries, Rng& rng) {
  const KbLookupFixture f = make_kb_lookup_fixture(setup, entries, queries, rng);
  const KnowledgeBase& kb = *f.kb;
  const double radius = kb.config().max_distance;
  std::array<Neighbor, 1> nn{};
  // Thread CPU time: the machine the bench runs on may be shared.
  auto first_pass = [&](const std::vector<SituationKey>& keys, double* found) {
    std::size_t n = 0;
    const double t0 = thread_cpu_us();
    for (const SituationKey& k : keys) n += kb.lookup(k, radius, nn);
    const double us = thread_cpu_us() - t0;
    const double count = std::max<double>(1.0, static_cast<double>(keys.size()));
    *found = static_cast<double>(n) / count;
    return us / count;
  };
  auto median_us = [&](const std::vector<SituationKey>& keys) {
    // The lookup writes its answer into `nn` through a virtual call in
    // another translation unit, so it cannot be optimised away.
    std::vector<double> per_query;
    for (int pass = 0; pass < kLookupPasses; ++pass) {
      for (std::size_t b = 0; b < keys.size(); b += kLookupBatch) {
        const std::size_t e = std::min(keys.size(), b + kLookupBatch);
        const double t0 = thread_cpu_us();
        for (std::size_t i = b; i < e; ++i) kb.lookup(keys[i], radius, nn);
        per_query.push_back((thread_cpu_us() - t0) / static_cast<double>(e - b));
      }
    }
    return quantile(std::move(per_query), 0.5);
  };
  KbLookupTimes t;
  t.revisit_first_pass_us = first_pass(f.revisit, &t.revisit_found);
  t.novel_first_pass_us = first_pass(f.novel, &t.novel_found);
  t.revisit_us = median_us(f.revisit);
  t.novel_us = median_us(f.novel);
  return t;
}

namespace {

// A mission: the robot drives every path in turn in closed loop with the
// native solver; two persons walk back and forth across its way. Returns the
// problems of each tick with predictions from noisy measurements drawn from
// `noise_seed`, for the recorded robot states.
struct Walker {
  Vec2 a, b;
  double speed;
  double s = 0.0;  // position along a → b → a, m
  Vec2 at() const {
    const double len = (b - a).norm();
    const double period = 2.0 * len;
    double u = std::fmod(s, period);
    if (u > len) u = period - u;
    return a + (len > 0 ? u / len : 0.0) * (b - a);
  }
};

struct MissionRecord {
  std::vector<RobotState> robot;
  std::vector<RobotLocation> location;
  std::vector<std::pair<int, std::size_t>> path_tick;  // path index, sample index
  std::vector<std::vector<Vec2>> persons;              // true positions per tick
  std::vector<RobotInput> previous_input;              // the input applied before the tick
  std::vector<Walker> walkers;                         // at tick 0: the true motion
  double dt_s = 0.1;
  // Person i's true position `after_s` seconds after tick t.
  Vec2 truth(std::size_t t, int i, double after_s) const {
    Walker w = walkers[static_cast<std::size_t>(i)];
    w.s += w.speed * (static_cast<double>(t) * dt_s + after_s);
    return w.at();
  }
};

MissionRecord record_mission(const MpcBenchSetup& s, Rng& rng, int max_ticks) {
  MissionRecord rec;
  const auto native = make_mpc_solver("native", s.control);
  std::unique_ptr<MpcWorkspace> ws;
  std::vector<Walker> walkers;
  for (int i = 0; i < s.persons; ++i) {
    // Crossing segments centred on random points of random paths.
    const auto& path = s.paths[rng.uniform_index(s.paths.size())];
    const Vec2 c = path[rng.uniform_index(path.size())].head<2>();
    const double dir = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const Vec2 d(std::cos(dir), std::sin(dir));
    walkers.push_back({c - 1.5 * d, c + 1.5 * d, rng.uniform(0.3, 0.8), rng.uniform(0.0, 3.0)});
  }
  rec.walkers = walkers;
  rec.dt_s = s.control.dt_s;
  std::vector<RobotInput> previous;
  RobotInput applied = RobotInput::Zero();
  for (std::size_t pi = 0; pi < s.paths.size(); ++pi) {
    const auto& path = s.paths[pi];
    RobotState x = path.front();
    RobotLocation z = RobotLocation::kZ1;
    previous.clear();
    applied = RobotInput::Zero();  // each path starts at rest
    for (std::size_t k = 0; k + 1 < path.size(); ++k) {
      if (static_cast<int>(rec.robot.size()) >= max_ticks) return rec;
      std::vector<Vec2> truth;
      for (const Walker& w : walkers) truth.push_back(w.at());
      MpcProblem p = base_problem(s);
      p.x0 = x;
      p.z0 = z;
      fill_reference(s, path, k, p);
      for (const Walker& w : walkers) {
        PredictedDisc f;
        f.radius_m = s.person_radius_m;
        Walker ahead = w;
        for (int j = 0; j <= s.control.horizon; ++j) {
          f.positions.push_back(ahead.at());
          ahead.s += w.speed * s.control.dt_s;
        }
        p.persons.push_back(std::move(f));
      }
      rec.robot.push_back(x);
      rec.location.push_back(z);
      rec.path_tick.emplace_back(static_cast<int>(pi), k);
      rec.persons.push_back(truth);
      rec.previous_input.push_back(applied);
      p.previous_input = applied;
      std::vector<RobotInput> guess(static_cast<std::size_t>(s.control.horizon));
      shift_inputs(p, previous, guess);
      const MpcResult r = native->solve(p, guess, ws);
      previous = r.inputs;
      applied = r.inputs[0];
      x = r.states[1];
      z = location_at_step(p, x.head<2>(), 1);
      for (Walker& w : walkers) w.s += w.speed * s.control.dt_s;
    }
  }
  return rec;
}

std::vector<MpcProblem> mission_problems(const MpcBenchSetup& s, const MissionRecord& rec,
                                         std::uint64_t noise_seed) {
  Rng noise(noise_seed);
  std::vector<MpcProblem> out;
  std::vector<PersonTracker> trackers;
  for (int i = 0; i < s.persons; ++i) {
    trackers.emplace_back(s.control.prediction, s.measurement_noise_m, s.person_radius_m);
  }
  for (std::size_t t = 0; t < rec.robot.size(); ++t) {
    MpcProblem p = base_problem(s);
    p.x0 = rec.robot[t];
    p.z0 = rec.location[t];
    p.previous_input = rec.previous_input[t];
    fill_reference(s, s.paths[static_cast<std::size_t>(rec.path_tick[t].first)],
                   rec.path_tick[t].second, p);
    for (int i = 0; i < s.persons; ++i) {
      const Vec2 truth = rec.persons[t][static_cast<std::size_t>(i)];
      trackers[static_cast<std::size_t>(i)].update(
          truth + Vec2(noise.normal(0.0, s.measurement_noise_m),
                       noise.normal(0.0, s.measurement_noise_m)),
          s.control.dt_s);
      p.persons.push_back(
          trackers[static_cast<std::size_t>(i)].predict(s.control.horizon, s.control.dt_s));
    }
    out.push_back(std::move(p));
  }
  return out;
}

// Times, feasibility, the independent contact check and the cost gaps to `ref`.
SolverBenchStats summarize(const std::string& name, const std::vector<MpcProblem>& probs,
                           const std::vector<MpcResult>& results, const std::vector<MpcResult>& ref,
                           const std::function<bool(std::size_t, const MpcResult&)>& contact) {
  SolverBenchStats st;
  st.name = name;
  std::vector<double> times, wall, gaps;
  int feasible = 0;
  double iterations = 0.0;
  for (std::size_t i = 0; i < probs.size(); ++i) {
    const MpcResult& r = results[i];
    times.push_back(r.solve_cpu_us);
    wall.push_back(r.solve_time_us);
    iterations += r.iterations;
    if (r.claim_rejected) ++st.self_check_violations;
    if (r.ok()) {
      ++feasible;
      if (evaluate(probs[i], r.inputs, {}, {}).max_violation > 1e-6 ||
          !inputs_within_bounds(probs[i], r.inputs)) {
        ++st.self_check_violations;
      }
      if (contact(i, r)) ++st.violations;
      if (ref[i].ok()) gaps.push_back((r.cost - ref[i].cost) / std::max(ref[i].cost, 1e-6));
    } else if (contact(i, r)) {
      ++st.fallback_contacts;
    }
    if (!inputs_within_bounds(probs[i], r.inputs)) ++st.rate_violations;
  }
  const double n = std::max<double>(1.0, static_cast<double>(probs.size()));
  st.median_us = quantile(times, 0.5);
  st.p99_us = quantile(times, 0.99);
  st.median_wall_us = quantile(wall, 0.5);
  st.p99_wall_us = quantile(wall, 0.99);
  st.feasible_rate = feasible / n;
  st.mean_iterations = iterations / n;
  st.both_solved = static_cast<int>(gaps.size());
  st.cost_gap_median = quantile(gaps, 0.5);
  st.cost_gap_p95 = quantile(gaps, 0.95);
  st.within_1pct_rate = gaps.empty()
                            ? 0.0
                            : static_cast<double>(std::count_if(
                                  gaps.begin(), gaps.end(), [](double g) { return g <= 0.01; })) /
                                  static_cast<double>(gaps.size());
  return st;
}

}  // namespace

MpcBenchReport run_mpc_bench(const MpcBenchSetup& setup, int problems, std::uint64_t seed,
                             std::span<const std::string> solvers, KnowledgeBase* experience) {
  MpcBenchReport rep;
  rep.problems = problems;
  Rng rng(seed);
  Rng problem_rng = rng.derive(1);
  const std::vector<MpcProblem> probs = random_mpc_problems(setup, problems, problem_rng);

  std::vector<std::string> names(solvers.begin(), solvers.end());
  if (std::find(names.begin(), names.end(), "ipopt") == names.end()) names.push_back("ipopt");
  // IPOPT first: it is the reference of the cost gaps.
  std::stable_partition(names.begin(), names.end(), [](const auto& n) { return n == "ipopt"; });
  // Independent problems: every solver starts cold (no warm start to carry).
  ControlConfig cold = setup.control;
  cold.ipopt.warm_start = false;
  std::vector<std::vector<MpcResult>> results(names.size());
  for (std::size_t si = 0; si < names.size(); ++si) {
    auto solver = make_mpc_solver(names[si], cold);
    std::unique_ptr<MpcWorkspace> ws;
    MpcResult r;
    for (const MpcProblem& p : probs) {
      // Same initial guess for all: the reference feed-forward (empty warm start).
      solver->solve_into(p, {}, ws, r);
      results[si].push_back(r);
    }
  }
  // The random problems' persons walk at constant velocity: their forecast
  // is their true motion, so the check interpolates it between the steps.
  std::vector<std::vector<double>> radii(probs.size());
  for (std::size_t i = 0; i < probs.size(); ++i) {
    for (const PredictedDisc& f : probs[i].persons) radii[i].push_back(f.radius_m);
  }
  auto random_contact = [&](std::size_t i, const MpcResult& r) {
    const MpcProblem& p = probs[i];
    const double dt = p.config.dt_s;
    return independent_contact(
        p, r.states, p.horizon(),
        [&](int k, double t) {
          const auto& q = p.persons[static_cast<std::size_t>(k)].positions;
          const double pos = std::min(t / dt, static_cast<double>(q.size() - 1));
          const std::size_t lo = std::min(static_cast<std::size_t>(pos), q.size() - 2);
          return Vec2(q[lo] + (pos - static_cast<double>(lo)) * (q[lo + 1] - q[lo]));
        },
        radii[i]);
  };
  const std::vector<MpcResult>& ref = results[0];
  double ipopt_median = 0.0, native_median = 0.0;
  for (std::size_t si = 0; si < names.size(); ++si) {
    SolverBenchStats st = summarize(names[si], probs, results[si], ref, random_contact);
    if (st.name == "mppi") {
      st.samples = std::max(cold.mppi.samples, 2);  // the solver's own floor
      st.iterations = cold.mppi.iterations;
      std::vector<double> per;
      for (std::size_t i = 0; i < probs.size(); ++i) {
        const MpcResult& r = results[si][i];
        const double n =
            static_cast<double>(st.samples) * probs[i].horizon() * std::max(r.iterations, 1);
        per.push_back(r.solve_cpu_us * 1e3 / n);
      }
      st.ns_per_sample_step = quantile(per, 0.5);
    }
    if (st.name == "ipopt") ipopt_median = st.median_us;
    if (st.name == "native") native_median = st.median_us;
    rep.solvers.push_back(st);
  }
  std::sort(rep.solvers.begin(), rep.solvers.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  rep.native_over_ipopt_median = ipopt_median > 0.0 ? native_median / ipopt_median : 0.0;

  // Closed-loop sequences: a mission driven by the native solver, each tick's
  // problem (tracked, noisy forecasts) solved by every solver from its own
  // previous answer shifted one step — IPOPT warm (with its multipliers) and
  // cold (the reference feed-forward), as a controller would call them.
  {
    Rng seq_rng = rng.derive(4);
    const MissionRecord rec = record_mission(setup, seq_rng, problems);
    const std::vector<MpcProblem> seq = mission_problems(setup, rec, seed * 2 + 13);
    rep.sequence_problems = static_cast<int>(seq.size());
    std::vector<double> person_radii(static_cast<std::size_t>(setup.persons),
                                     setup.person_radius_m);
    const std::vector<std::string> seq_names{"ipopt_warm", "ipopt_cold", "native"};
    std::vector<std::vector<MpcResult>> seq_results(seq_names.size());
    for (std::size_t si = 0; si < seq_names.size(); ++si) {
      const bool warm = seq_names[si] != "ipopt_cold";
      ControlConfig cfg = setup.control;
      cfg.ipopt.warm_start = warm;
      auto solver = make_mpc_solver(seq_names[si] == "native" ? "native" : "ipopt", cfg);
      std::unique_ptr<MpcWorkspace> ws;
      std::vector<RobotInput> previous, guess(static_cast<std::size_t>(setup.control.horizon));
      MpcResult r;
      for (std::size_t t = 0; t < seq.size(); ++t) {
        if (t > 0 && rec.path_tick[t].first != rec.path_tick[t - 1].first) previous.clear();
        if (warm) {
          shift_inputs(seq[t], previous, guess);
          solver->solve_into(seq[t], guess, ws, r);
        } else {
          solver->solve_into(seq[t], {}, ws, r);
        }
        previous = r.inputs;
        seq_results[si].push_back(r);
      }
    }
    auto seq_contact = [&](std::size_t t, const MpcResult& r) {
      return independent_contact(
          seq[t], r.states, seq[t].horizon(),
          [&](int k, double after) { return rec.truth(t, k, after); }, person_radii);
    };
    double warm_median = 0.0, cold_median = 0.0, native_seq = 0.0;
    for (std::size_t si = 0; si < seq_names.size(); ++si) {
      SolverBenchStats st =
          summarize(seq_names[si], seq, seq_results[si], seq_results[0], seq_contact);
      // The executed step alone against the true motion.
      for (std::size_t t = 0; t < seq.size(); ++t) {
        st.first_step_contacts += independent_contact(
            seq[t], seq_results[si][t].states, 1,
            [&](int k, double after) { return rec.truth(t, k, after); }, person_radii);
      }
      if (st.name == "ipopt_warm") warm_median = st.median_us;
      if (st.name == "ipopt_cold") cold_median = st.median_us;
      if (st.name == "native") native_seq = st.median_us;
      rep.sequence.push_back(st);
    }
    rep.native_over_ipopt_warm_median = warm_median > 0.0 ? native_seq / warm_median : 0.0;
    rep.native_over_ipopt_cold_sequence_median = cold_median > 0.0 ? native_seq / cold_median : 0.0;
  }

  // Knowledge base: lookup times.
  Rng kb_rng = rng.derive(2);
  rep.kb.lookup_1000 = measure_kb_lookup_us(setup, 1000, 2000, kb_rng);
  rep.kb.lookup_10000 = measure_kb_lookup_us(setup, 10000, 2000, kb_rng);
  rep.kb.lookup_100000 = measure_kb_lookup_us(setup, 100000, 2000, kb_rng);

  // Knowledge base: a mission replayed twice (second pass reported).
  Rng mission_rng = rng.derive(3);
  const MissionRecord rec = record_mission(setup, mission_rng, 400);
  const auto pass1 = mission_problems(setup, rec, seed * 2 + 11);
  const auto pass2 = mission_problems(setup, rec, seed * 2 + 12);
  auto native = make_mpc_solver("native", setup.control);
  KnowledgeConfig kcfg = setup.knowledge;
  kcfg.enabled = true;
  KnowledgeBase local_kb(kcfg);
  KnowledgeBase& kb = experience ? *experience : local_kb;
  ExperienceGuidedMpc guided(*native, kb);
  MpcResult r;
  std::vector<RobotInput> previous;
  for (std::size_t t = 0; t < pass1.size(); ++t) {
    if (t > 0 && rec.path_tick[t].first != rec.path_tick[t - 1].first) previous.clear();
    guided.solve(pass1[t], previous, r);
    previous = r.inputs;
  }
  int hits = 0, warms = 0, feasible = 0;
  double it_kb = 0.0, cost_kb = 0.0;
  previous.clear();
  for (std::size_t t = 0; t < pass2.size(); ++t) {
    if (t > 0 && rec.path_tick[t].first != rec.path_tick[t - 1].first) previous.clear();
    const KbStepResult k = guided.solve(pass2[t], previous, r);
    hits += k.outcome == KbOutcome::kHit;
    warms += k.outcome == KbOutcome::kWarm;
    feasible += r.ok();
    it_kb += r.iterations;
    cost_kb += r.cost;
    previous = r.inputs;
  }
  std::unique_ptr<MpcWorkspace> ws;
  std::vector<RobotInput> guess(static_cast<std::size_t>(setup.control.horizon));
  double it_shift = 0.0, cost_shift = 0.0;
  previous.clear();
  for (std::size_t t = 0; t < pass2.size(); ++t) {
    if (t > 0 && rec.path_tick[t].first != rec.path_tick[t - 1].first) previous.clear();
    shift_inputs(pass2[t], previous, guess);
    native->solve_into(pass2[t], guess, ws, r);
    it_shift += r.iterations;
    cost_shift += r.cost;
    previous = r.inputs;
  }
  const double m = std::max<double>(1.0, static_cast<double>(pass2.size()));
  rep.kb.mission_problems = static_cast<int>(pass2.size());
  rep.kb.hit_rate = hits / m;
  rep.kb.warm_rate = warms / m;
  rep.kb.iterations_kb = it_kb / m;
  rep.kb.iterations_shift = it_shift / m;
  rep.kb.feasible_rate_kb = feasible / m;
  rep.kb.cost_kb = cost_kb / m;
  rep.kb.cost_shift = cost_shift / m;
  return rep;
}

}  // namespace strata

namespace strata {
namespace {

struct SceneExtent {
  Vec2 lo = Vec2::Constant(1e300), hi = Vec2::Constant(-1e300);
};

SceneExtent extent_of(const PedestrianTracks& t) {
  SceneExtent e;
  for (const PedestrianTrack& tr : t.tracks) {
    for (const Vec2& q : tr.positions) {
      e.lo = e.lo.cwiseMin(q);
      e.hi = e.hi.cwiseMax(q);
    }
  }
  return e;
}

// The persons of `scene` present at `frame`, forecast from their frames
// within the last `observed` ones, appended to `out` up to `limit`.
void forecast_persons_at(const PedestrianTracks& scene, int frame, const CrowdBenchSetup& s,
                         std::size_t limit, std::vector<PersonForecast>& out) {
  const PersonForecaster forecaster(s.forecast);
  std::vector<Vec2> p;
  std::vector<double> t;
  for (const PedestrianTrack& tr : scene.tracks) {
    if (out.size() >= limit) return;
    const auto it = std::lower_bound(tr.frames.begin(), tr.frames.end(), frame);
    if (it == tr.frames.end() || *it != frame) continue;
    p.clear();
    t.clear();
    for (auto j = tr.frames.begin(); j <= it; ++j) {
      if (*j <= frame - s.observed_frames) continue;
      const std::size_t k = static_cast<std::size_t>(j - tr.frames.begin());
      p.push_back(tr.positions[k]);
      t.push_back((*j - frame) * scene.frame_s);
    }
    PersonForecast f;
    f.person = tr.id;
    f.radius_m = s.person_radius_m;
    forecaster.forecast(p, t, s.control.horizon, s.control.dt_s, f);
    out.push_back(std::move(f));
  }
}

}  // namespace

std::vector<MpcProblem> crowd_mpc_problems(const CrowdBenchSetup& s, int persons, int n, Rng& rng) {
  std::vector<MpcProblem> out;
  if (s.scenes.empty() || persons < 0) return out;
  std::vector<SceneExtent> extents;
  for (const PedestrianTracks* t : s.scenes) extents.push_back(extent_of(*t));
  const int h = s.control.horizon;
  const double dt = s.control.dt_s;
  const std::size_t want = static_cast<std::size_t>(persons);
  std::vector<PersonForecast> crowd;
  int attempts = 0;
  while (static_cast<int>(out.size()) < n && attempts++ < 100 * std::max(n, 1)) {
    const std::size_t si = rng.uniform_index(s.scenes.size());
    const PedestrianTracks& scene = *s.scenes[si];
    const int first = scene.first_frame + s.observed_frames - 1;
    const int span = scene.last_frame - first + 1;
    if (span < 1) continue;
    const int f0 = first + static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(span)));
    crowd.clear();
    for (int m = 0; crowd.size() < want && m * s.overlay_stride < 4 * span; ++m) {
      forecast_persons_at(scene, first + (f0 - first + m * s.overlay_stride) % span, s, want,
                          crowd);
    }
    MpcProblem p;
    p.robot = s.robot;
    p.config = s.control;
    for (const PersonForecast& f : crowd) f.append_discs(s.hypothesis_min_weight, dt, h, p.persons);
    const SceneExtent& e = extents[si];
    bool placed = false;
    for (int tries = 0; tries < 100 && !placed; ++tries) {
      const Vec2 at(rng.uniform(e.lo.x(), e.hi.x()), rng.uniform(e.lo.y(), e.hi.y()));
      placed = true;
      for (const PredictedDisc& d : p.persons) {
        const double clear = s.robot.radius_m + d.radius_m + s.control.person_margin_m + 0.05;
        if ((d.positions.front() - at).norm() < clear) {
          placed = false;
          break;
        }
      }
      if (placed)
        p.x0 = RobotState(at.x(), at.y(), rng.uniform(-std::numbers::pi, std::numbers::pi));
    }
    if (!placed) continue;
    // Straight ahead at full speed (the paper's φ: direction (sin φ, cos φ)).
    const Vec2 dir(std::sin(p.x0[2]), std::cos(p.x0[2]));
    for (int j = 1; j <= h; ++j) {
      const Vec2 q = p.x0.head<2>() + (j * dt * s.robot.speed_max_m_s) * dir;
      p.reference.emplace_back(q.x(), q.y(), p.x0[2]);
    }
    p.z0 = location_at_step(p, p.x0.head<2>(), 0);
    out.push_back(std::move(p));
  }
  return out;
}

CrowdBenchStats run_crowd_bench(const CrowdBenchSetup& setup, int persons, int problems,
                                std::uint64_t seed) {
  CrowdBenchStats st;
  st.persons = persons;
  Rng rng(seed);
  const std::vector<MpcProblem> probs = crowd_mpc_problems(setup, persons, problems, rng);
  st.problems = static_cast<int>(probs.size());
  if (probs.empty()) return st;
  const auto native = make_mpc_solver("native", setup.control);
  // One workspace per problem size, as a controller would keep them.
  std::map<int, std::unique_ptr<MpcWorkspace>> ws_kept, ws_all;
  DiscGrid grid;
  std::vector<int> scratch;
  MpcResult r, r_all;
  std::vector<double> cpu, wall, cpu_all;
  int feasible = 0;
  double discs = 0.0, kept = 0.0;
  // An untimed pass first: every workspace is made and the code is warm, so
  // the timed pass measures solves, not first-use allocation.
  for (const MpcProblem& p0 : probs) {
    MpcProblem p = p0;
    keep_reachable_discs(p, grid, scratch);
    native->solve_into(p, {}, ws_kept[p.num_persons()], r);
    native->solve_into(p0, {}, ws_all[p0.num_persons()], r_all);
  }
  for (const MpcProblem& p0 : probs) {
    MpcProblem p = p0;
    const auto w0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_us();
    keep_reachable_discs(p, grid, scratch);
    const double filter_cpu = thread_cpu_us() - c0;
    const double filter_wall =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - w0).count();
    native->solve_into(p, {}, ws_kept[p.num_persons()], r);
    cpu.push_back(filter_cpu + r.solve_cpu_us);
    wall.push_back(filter_wall + r.solve_time_us);
    feasible += r.ok();
    discs += p0.num_persons();
    kept += p.num_persons();
    native->solve_into(p0, {}, ws_all[p0.num_persons()], r_all);
    cpu_all.push_back(r_all.solve_cpu_us);
    if (r.status != r_all.status ||
        std::abs(r.cost - r_all.cost) > 1e-6 * std::max(1.0, std::abs(r_all.cost))) {
      ++st.mismatches;
    }
  }
  const double m = static_cast<double>(probs.size());
  st.discs_mean = discs / m;
  st.discs_kept_mean = kept / m;
  st.median_us = quantile(cpu, 0.5);
  st.p99_us = quantile(cpu, 0.99);
  st.median_wall_us = quantile(wall, 0.5);
  st.p99_wall_us = quantile(wall, 0.99);
  st.median_all_discs_us = quantile(cpu_all, 0.5);
  st.p99_all_discs_us = quantile(cpu_all, 0.99);
  st.feasible_rate = feasible / m;
  return st;
}

}  // namespace strata
