#pragma once
/// @file
/// What a mission learns and keeps in the experience store (issue 12's
/// "experience lasts").
///
/// - **Where persons really get in the way.** Every tick that the robot
///   follows a plan, the place it is at (a cell of edge robot.slow_radius_m,
///   the distance at which a person slows it) counts the time spent there
///   and the time it was held up there: slowed in z2, stopped, or without a
///   feasible MPC solution. That is the observed cost of the transitions
///   driven through the cell. Its estimate, the fraction f of the time held
///   there (with one unhindered primitive of T as the prior: the model's
///   own belief), costs f / (1 − f) extra steps per step, the extra time per
///   unit of progress, capped at planning.person_penalty (a place where the
///   robot is always held costs what a standing person costs). The cost is
///   added to the person penalties of every step that the planner learns
///   with, so the learned Q, not only its initialisation, carries it.
/// - **Q-tables** per (scenario, map, robot, abstraction, goal): the
///   stationary layer of the last leg's learned table, the next leg's start.
/// - **The knowledge base's MPC situations** of the scenario.
/// - **The map of dynamics** per (scenario, map): the persons' observed
///   motion as FlowMap's sums (control/flow_map.h). A mission starts from
///   the stored map and adds what it observes; at the end it adds only its
///   own observations to what the store holds then, so that missions
///   writing one store concurrently merge by addition.
///
/// Everything is keyed by the scenario, so the scenarios of one campaign,
/// run in parallel, never read or write each other's entries. A mission
/// reads the store when it starts (a table when its goal is first planned)
/// and writes once, when it ends. Without a store a mission learns nothing
/// across legs: it is the paper's mission, as before.

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "strata/control/flow_map.h"
#include "strata/core/geometry.h"

namespace strata {

class Abstraction;
class ExperienceStore;
class KnowledgeBase;
class OccupancyGrid;
class StepPenalties;
struct Scenario;

class MissionExperience {
 public:
  /// `store` is borrowed (nullptr: a mission without experience); with
  /// `writable` false nothing is written. Reads the scenario's delay map.
  MissionExperience(ExperienceStore* store, bool writable, const Scenario& scenario);
  ~MissionExperience();
  MissionExperience(const MissionExperience&) = delete;
  MissionExperience& operator=(const MissionExperience&) = delete;

  bool enabled() const { return store_ != nullptr; }
  const std::string& scope() const { return scope_; }

  /// The stored Q-table under `key` (|S|·|A| entries), or an empty vector.
  std::vector<double> q_table(const std::string& key, int num_states, int num_actions);
  /// Keeps `q` (|S|·|A|) under `key`, written when the mission ends.
  void keep_q_table(const std::string& key, int num_states, int num_actions,
                    std::span<const double> q);

  /// One tick of following a plan at `position`, held up or not.
  void observe(const Vec2& position, double dt_s, bool held);
  /// Adds the learned cost of every state's place to `penalties` (created
  /// with `steps` steps when empty); nothing when nothing is learned.
  void add_costs(const Abstraction& abstraction, int steps, StepPenalties& penalties) const;
  /// The learned extra steps per step at `position` (0 where nothing is known).
  double cost_at(const Vec2& position) const;

  /// One observed step of a person (its tracked position and velocity,
  /// dt_s of observation) into the map of dynamics.
  void observe_person(const Vec2& position, const Vec2& velocity, double dt_s);
  /// Time the persons were observed for (the map's intensity denominator).
  void add_person_observation_time(double dt_s);
  /// The stored map of dynamics plus what this mission observed.
  const FlowMap& flow_map() const { return flow_; }

  /// Inserts the scenario's stored situations into `kb`; returns how many.
  std::size_t load_situations(KnowledgeBase& kb) const;
  /// Writes the tables kept, the delay map, the map of dynamics (the store's
  /// current one plus this mission's observations) and the knowledge base's
  /// situations (kb may be null); no-op when not writable.
  void save(const KnowledgeBase* kb);

  std::int64_t tables_loaded() const { return tables_loaded_; }
  /// Seconds of plan following observed by this mission.
  double observed_s() const { return observed_s_; }

 private:
  struct Table {
    int num_states = 0;
    int num_actions = 0;
    std::vector<double> q;
  };
  int cell_index(const Vec2& p) const;

  ExperienceStore* store_;
  bool writable_;
  std::string scope_;
  std::string map_key_;
  double step_s_;  // T: the prior's unhindered time per cell
  double cap_;     // planning.person_penalty
  double cell_m_;  // robot.slow_radius_m
  Vec2 origin_{};
  int cols_ = 0, rows_ = 0;
  std::vector<double> visit_s_, held_s_;  // per cell, over all missions kept
  FlowMap flow_;                          // stored + this mission's
  FlowMap flow_delta_;                    // this mission's alone
  std::map<std::string, std::unique_ptr<Table>> tables_;
  std::int64_t tables_loaded_ = 0;
  double observed_s_ = 0.0;
};

/// Blob kinds: a scenario's knowledge-base situations, its delay map.
inline constexpr const char* kMissionSituationsKind = "kb_scenario";
inline constexpr const char* kDelayMapKind = "delay_map";
/// Blob kind of a (scenario, map)'s map of dynamics.
inline constexpr const char* kFlowMapKind = "flow_map";

}  // namespace strata
