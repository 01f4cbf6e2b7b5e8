#pragma once
/// @file
/// MPC with the knowledge base (SPEC §1.3): before optimising, the most
/// similar stored situation θ (knowledge/situation.h) is retrieved.
///
///   hit  — its input sequence, re-simulated exactly on the current problem,
///          is feasible and costs at most J_stored·(1 + rel) + abs: use it, no
///          optimisation (0 iterations);
///   warm — a similar situation exists but is no hit: the solver starts from
///          its input sequence;
///   cold — nothing similar within max_distance: the solver starts from the
///          previous solution shifted by one step.
///
/// Every optimised result that is feasible is stored as a new situation.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "strata/control/mpc_solver.h"
#include "strata/knowledge/knowledge_base.h"

namespace strata {

enum class KbOutcome : int { kHit = 0, kWarm, kCold };
const char* to_string(KbOutcome o);

struct KbStepResult {
  KbOutcome outcome = KbOutcome::kCold;
  std::uint64_t matched_id = 0;  ///< the retrieved situation (hit or warm)
  double distance = 0.0;         ///< its key distance
};

/// The situation θ of a problem and the inputs that solved it with cost J.
/// Positions (robot, persons, goal) are taken relative to the origin of
/// p.map's grid when there is one; the reference relative to the robot.
Situation situation_of(const MpcProblem& p, std::span<const RobotInput> inputs, double cost);

class ExperienceGuidedMpc {
 public:
  /// Borrows the solver and the knowledge base; both must outlive this.
  ExperienceGuidedMpc(const MpcSolver& solver, KnowledgeBase& kb);

  /// Solves `p` as described above into `out`; `previous` is the last applied
  /// solution (empty at the start). Stores the result when it was optimised
  /// and is feasible (`learn`).
  KbStepResult solve(const MpcProblem& p, std::span<const RobotInput> previous, MpcResult& out,
                     bool learn = true);

 private:
  const MpcSolver* solver_;
  KnowledgeBase* kb_;
  std::unique_ptr<MpcWorkspace> workspace_;
  std::vector<RobotInput> guess_;
  std::vector<RobotInput> trial_;  // a candidate's inputs under the hit test
  std::vector<Neighbor> candidates_;
};

}  // namespace strata
