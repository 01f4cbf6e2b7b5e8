#include "strata/control/experience_policy.h"

#include <array>
#include <chrono>

namespace strata {

const char* to_string(KbOutcome o) {
  switch (o) {
    case KbOutcome::kHit:
      return "hit";
    case KbOutcome::kWarm:
      return "warm";
    case KbOutcome::kCold:
      return "cold";
  }
  return "unknown";
}

Situation situation_of(const MpcProblem& p, std::span<const RobotInput> inputs, double cost) {
  // Positions relative to the map's origin: the keys are floats, and at a
  // map far from zero (UTM northings) their resolution would be gone.
  Vec2 origin = Vec2::Zero();
  if (p.map != nullptr) origin = Vec2(p.map->grid().origin().x, p.map->grid().origin().y);
  Situation s;
  s.robot = p.x0;
  s.robot.head<2>() -= origin;
  const double dt = p.config.dt_s;
  for (const PredictedDisc& f : p.persons) {
    PersonSnapshot ps;
    ps.position = f.positions.front() - origin;
    ps.velocity =
        f.positions.size() > 1 ? Vec2((f.positions[1] - f.positions[0]) / dt) : Vec2::Zero();
    ps.radius_m = f.radius_m;
    s.persons.push_back(ps);
  }
  for (const RobotState& y : p.reference) {
    s.reference.emplace_back(y[0] - p.x0[0], y[1] - p.x0[1], wrap_angle(y[2] - p.x0[2]));
  }
  s.has_goal = p.has_goal;
  s.goal = p.goal.center - origin;
  s.inputs.assign(inputs.begin(), inputs.end());
  s.cost = cost;
  canonicalize(s);
  return s;
}

ExperienceGuidedMpc::ExperienceGuidedMpc(const MpcSolver& solver, KnowledgeBase& kb)
    : solver_(&solver), kb_(&kb) {}

KbStepResult ExperienceGuidedMpc::solve(const MpcProblem& p, std::span<const RobotInput> previous,
                                        MpcResult& out, bool learn) {
  const auto t0 = std::chrono::steady_clock::now();
  KbStepResult step;
  const int h = p.horizon();
  guess_.resize(static_cast<std::size_t>(std::max(h, 0)));
  const bool valid = validate_problem(p).empty();
  // The nearest situations within the ball, tried nearest first: the first
  // whose inputs, re-simulated on this problem, keep every constraint and
  // cost no more than they promised is a hit; else the nearest starts the solver.
  std::size_t found = 0;
  if (valid && kb_->config().enabled && kb_->size() > 0) {
    // The key needs only state, persons, reference and goal: no inputs yet.
    const Situation probe = situation_of(p, {}, 0.0);
    candidates_.resize(static_cast<std::size_t>(std::max(1, kb_->config().candidates)));
    found = kb_->lookup(kb_->key_of(probe), kb_->config().max_distance, candidates_);
  }
  const Situation* match = nullptr;
  for (std::size_t c = 0; c < found; ++c) {
    const Situation* s = kb_->find(candidates_[c].id);
    if (s == nullptr || static_cast<int>(s->inputs.size()) != h) continue;
    if (match == nullptr) {
      match = s;
      step.matched_id = candidates_[c].id;
      step.distance = candidates_[c].distance;
    }
    std::vector<RobotInput>& u = trial_;
    u.assign(s->inputs.begin(), s->inputs.end());
    out.states.resize(static_cast<std::size_t>(h) + 1);
    const MpcEvaluation ev = evaluate(p, u, out.states, {});
    const KnowledgeConfig& cfg = kb_->config();
    if (ev.finite && ev.max_violation <= 1e-6 && inputs_within_bounds(p, u) &&
        ev.cost <= s->cost * (1.0 + cfg.hit_relative_tolerance) + cfg.hit_absolute_tolerance) {
      step.outcome = KbOutcome::kHit;
      step.matched_id = candidates_[c].id;
      step.distance = candidates_[c].distance;
      out.status = MpcStatus::kFeasible;
      out.inputs = u;
      out.cost = ev.cost;
      out.iterations = 0;
      out.max_violation = ev.max_violation;
      out.cause = {};
      out.used_fallback = false;
      out.claim_rejected = false;
      out.message.clear();
      out.solve_time_us =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      return step;
    }
  }
  if (match != nullptr) {
    for (int j = 0; j < h; ++j) {
      guess_[static_cast<std::size_t>(j)] = match->inputs[static_cast<std::size_t>(j)];
    }
    step.outcome = KbOutcome::kWarm;
  } else {
    step.outcome = KbOutcome::kCold;
    step.matched_id = 0;
    if (valid) shift_inputs(p, previous, guess_);
  }
  solver_->solve_into(p,
                      valid ? std::span<const RobotInput>(guess_) : std::span<const RobotInput>(),
                      workspace_, out);
  out.solve_time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  if (learn && out.ok() && kb_->config().enabled)
    kb_->insert(situation_of(p, out.inputs, out.cost));
  return step;
}

}  // namespace strata
