// The components at the world's edge: robot_sensor, task_list and
// knowledge_base, and the executive's registry of all component types.

#include <algorithm>
#include <memory>
#include <span>
#include <string>

#include "strata/executive/components.h"
#include "strata/executive/planning_layer.h"
#include "strata/knowledge/knowledge_base.h"

namespace strata {
namespace {

PortSpec in(std::string name, PortType type, std::string description) {
  return input_port(std::move(name), type, true, std::move(description));
}
PortSpec out(std::string name, PortType type, std::string description) {
  return output_port(std::move(name), type, std::move(description));
}

PortSpecs sensor_ports() {
  return {.outputs = {out("pose", PortType::kPose, "the robot's pose"),
                      out("persons", PortType::kPersonTracks,
                          "person positions with the scenario's measurement noise"),
                      out("velocity", PortType::kVelocity,
                          "the input the robot drives with now (odometry)")}};
}

class SensorComponent final : public Component {
 public:
  explicit SensorComponent(MissionContext& ctx) : Component(sensor_ports()), ctx_(ctx) {}

 private:
  void do_step(ComponentContext& c) override {
    const std::vector<Vec2> sensed = ctx_.world->sense_person_positions();
    const std::span<const PersonAutomaton> world = ctx_.world->persons();
    PersonTracks persons;
    persons.reserve(sensed.size());
    // Only the persons in the scene: a recorded one before or after its track
    // is nowhere to be seen. A person's place in this list changes as others
    // come and go; person_tracker matches measurements to filters by name.
    for (std::size_t i = 0; i < sensed.size(); ++i) {
      if (!world[i].present()) continue;
      const PersonParams& spec = world[i].params();
      persons.push_back({.name = spec.name,
                         .position = sensed[i],
                         .velocity = Vec2::Zero(),
                         .radius_m = spec.radius_m});
    }
    c.send("pose", ctx_.world->robot_pose());
    c.send("persons", std::move(persons));
    const RobotInput u = ctx_.world->robot_input();
    c.send("velocity", RobotVelocity{.speed_m_s = u[0], .turn_rate_rad_s = u[1]});
  }
  MissionContext& ctx_;
};

PortSpecs task_ports() {
  return {.inputs = {in("pose", PortType::kPose, "robot pose")},
          .outputs = {out("goal", PortType::kPose, "the approach pose of the place driven to"),
                      out("goal_reached", PortType::kFlag, "at the goal, picking or placing"),
                      out("tasks_left", PortType::kNumber, "deliveries not yet done")}};
}

// Chooses the next delivery by the planning layer's values, and picks or
// places after standing executive.handle_dwell_s at the goal.
class TaskComponent final : public Component {
 public:
  explicit TaskComponent(MissionContext& ctx) : Component(task_ports()), ctx_(ctx) {}

 private:
  void do_step(ComponentContext& c) override {
    const Pose2* pose = c.input_as<Pose2>("pose");
    if (pose == nullptr) return;
    const double t = c.time_s();
    TaskList& tasks = *ctx_.tasks;
    if (tasks.current() < 0 && !tasks.done()) {
      PlanningLayer* planning = ctx_.planning;
      tasks.choose_next(
          *pose, [planning](const Pose2& a, const Pose2& b) { return planning->path_cost(a, b); },
          t, *ctx_.trace);
    }
    bool reached = false;
    if (const PlaceSpec* goal = tasks.goal()) {
      reached =
          (pose->position() - goal->approach.position()).norm() < ctx_.config->goal_tolerance_m;
      if (!reached) {
        arrived_s_ = -1.0;
      } else if (arrived_s_ < 0) {
        arrived_s_ = t;
      } else if (t - arrived_s_ >= ctx_.config->handle_dwell_s - 1e-9) {
        tasks.handle(t, *ctx_.trace);
        arrived_s_ = -1.0;
        reached = false;
        if (tasks.current() < 0 && !tasks.done()) {
          PlanningLayer* planning = ctx_.planning;
          tasks.choose_next(
              *pose,
              [planning](const Pose2& a, const Pose2& b) { return planning->path_cost(a, b); }, t,
              *ctx_.trace);
        }
      }
    }
    if (const PlaceSpec* goal = tasks.goal()) c.send("goal", goal->approach);
    c.send("goal_reached", reached);
    c.send("tasks_left", static_cast<double>(tasks.left()));
  }

  MissionContext& ctx_;
  double arrived_s_ = -1.0;
};

PortSpecs kb_ports() {
  return {.outputs = {out("kb_size", PortType::kNumber, "situations stored")}};
}

class KnowledgeComponent final : public Component {
 public:
  explicit KnowledgeComponent(MissionContext& ctx) : Component(kb_ports()), ctx_(ctx) {}

 private:
  void do_step(ComponentContext& c) override {
    c.send("kb_size", ctx_.kb ? static_cast<double>(ctx_.kb->size()) : 0.0);
  }
  MissionContext& ctx_;
};

}  // namespace

void register_world_components(ComponentRegistry& registry, MissionContext& context) {
  registry.add({.type = "robot_sensor",
                .description = "the robot's pose and the persons' noisy positions",
                .ports = sensor_ports(),
                .algorithms = {},
                .factory = [&context](const ComponentDecl&) {
                  return std::make_unique<SensorComponent>(context);
                }});
  registry.add({.type = "task_list",
                .description = "the deliveries, nearest feasible first by the planning values",
                .ports = task_ports(),
                .algorithms = {},
                .factory = [&context](const ComponentDecl&) {
                  return std::make_unique<TaskComponent>(context);
                }});
  registry.add({.type = "knowledge_base",
                .description = "stored MPC situations (similarity retrieval)",
                .ports = kb_ports(),
                .algorithms = {},
                .factory = [&context](const ComponentDecl&) {
                  return std::make_unique<KnowledgeComponent>(context);
                }});
}

ComponentRegistry make_executive_registry(MissionContext& context) {
  ComponentRegistry registry;
  register_world_components(registry, context);
  register_control_components(registry, context);
  register_planner_component(registry, context);
  return registry;
}

PortSpec input_port(std::string name, PortType type, bool required, std::string description) {
  return {.name = std::move(name),
          .type = type,
          .required = required,
          .description = std::move(description)};
}

PortSpec output_port(std::string name, PortType type, std::string description) {
  return input_port(std::move(name), type, true, std::move(description));
}

std::vector<std::string> with_default(std::vector<std::string> names, const std::string& first) {
  auto it = std::find(names.begin(), names.end(), first);
  if (it != names.end()) std::rotate(names.begin(), it, it + 1);
  return names;
}

}  // namespace strata
