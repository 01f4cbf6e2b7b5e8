#pragma once
// A registry shaped like the executive's (sensor, tracker, planner, MPC,
// holder, knowledge base) whose components publish what a shared Script
// says, so tests drive the predicates' variables directly.

#include <memory>
#include <string>
#include <vector>

#include "strata/adaptation/component_registry.h"
#include "test_components.h"

namespace strata::testing {

struct Script {
  bool plan_feasible = true;
  bool goal_reached = false;
  bool way_clear = true;
  double min_person_distance = 5.0;
  double tasks_left = 3.0;
  std::vector<std::string> log;  // "step <name>:<algorithm>"
};

inline ComponentRegistry make_registry(Script& s) {
  ComponentRegistry r;
  auto add = [&](std::string type, std::string description, PortSpecs ports,
                 std::vector<std::string> algorithms, LambdaComponent::StepFn step) {
    r.add({.type = type,
           .description = std::move(description),
           .ports = ports,
           .algorithms = std::move(algorithms),
           .factory = [ports, step, &s](const ComponentDecl&) {
             return make(ports, [step, &s](ComponentContext& ctx) {
               s.log.push_back("step " + ctx.component_name() + ":" + ctx.algorithm());
               step(ctx);
             });
           }});
  };
  add("pose_sensor", "robot pose from odometry", {.outputs = {out("pose", PortType::kPose)}}, {},
      [](ComponentContext& ctx) {
        ctx.send("pose", Pose2{ctx.time_s(), 0.0, 0.0});
      });
  add("person_tracker", "tracks persons near the robot",
      {.inputs = {in("pose", PortType::kPose)},
       .outputs = {out("tracks", PortType::kPersonTracks),
                   out("min_person_distance", PortType::kNumber),
                   out("way_clear", PortType::kFlag)}},
      {}, [&s](ComponentContext& ctx) {
        ctx.send("tracks", PersonTracks{PersonTrack{.name = "p1"}});
        ctx.send("min_person_distance", s.min_person_distance);
        ctx.send("way_clear", s.way_clear);
      });
  add("rl_planner", "reinforcement-learning planner",
      {.inputs = {in("pose", PortType::kPose), in("tracks", PortType::kPersonTracks, false),
                  in("mpc", PortType::kMpcResult, false)},
       .outputs = {out("plan", PortType::kPlan), out("reference", PortType::kReferenceTrajectory)}},
      {"sarsa", "q_learning", "value_iteration"}, [&s](ComponentContext& ctx) {
        ctx.send("plan", PlanMessage{.feasible = s.plan_feasible, .actions = {0, 1}});
        ctx.send("reference", ReferenceTrajectory{.poses = {Pose2{}}});
      });
  add("task_list", "the deliveries still to do",
      {.outputs = {out("goal_reached", PortType::kFlag), out("tasks_left", PortType::kNumber)}}, {},
      [&s](ComponentContext& ctx) {
        ctx.send("goal_reached", s.goal_reached);
        ctx.send("tasks_left", s.tasks_left);
      });
  add("mpc", "model predictive control",
      {.inputs = {in("pose", PortType::kPose), in("reference", PortType::kReferenceTrajectory),
                  in("tracks", PortType::kPersonTracks, false)},
       .outputs = {out("result", PortType::kMpcResult)}},
      {"native", "mppi", "ipopt"},
      [](ComponentContext& ctx) { ctx.send("result", MpcResultMessage{.feasible = true}); });
  add("hold_position", "stops and holds a safe pose",
      {.inputs = {in("pose", PortType::kPose)}, .outputs = {out("holding", PortType::kFlag)}}, {},
      [](ComponentContext& ctx) { ctx.send("holding", true); });
  add("knowledge_base", "stored MPC strategies", {.outputs = {out("kb_size", PortType::kNumber)}},
      {}, [](ComponentContext& ctx) { ctx.send("kb_size", 0.0); });
  return r;
}

}  // namespace strata::testing
