#include "strata/adaptation/component_registry.h"

#include <gtest/gtest.h>

#include "test_registry.h"

namespace strata {
namespace {

using testing::in;
using testing::out;
using Strings = std::vector<std::string>;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ComponentRegistry, NamesAreSortedAndDescribed) {
  testing::Script script;
  const ComponentRegistry r = testing::make_registry(script);
  EXPECT_EQ(r.names(), (Strings{"hold_position", "knowledge_base", "mpc", "person_tracker",
                                "pose_sensor", "rl_planner", "task_list"}));
  const std::string text = r.describe();
  EXPECT_NE(text.find("mpc             model predictive control [algorithms: native, mppi, "
                      "ipopt]\n"),
            std::string::npos)
      << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 7);
}

TEST(ComponentRegistry, RejectsBadRegistrations) {
  ComponentRegistry r;
  auto factory = [](const ComponentDecl&) { return testing::make({}); };
  r.add({.type = "a", .factory = factory});
  EXPECT_THROW(r.add({.type = "a", .factory = factory}), std::invalid_argument);
  EXPECT_THROW(r.add({.type = "b"}), std::invalid_argument);
  EXPECT_THROW(r.add({.type = "c d", .factory = factory}), std::invalid_argument);
  EXPECT_THROW(r.add({.type = "e", .algorithms = {"x", "x"}, .factory = factory}),
               std::invalid_argument);
  EXPECT_THROW(r.add({.type = "f",
                      .ports = {.inputs = {in("p", PortType::kFlag), in("p", PortType::kFlag)}},
                      .factory = factory}),
               std::invalid_argument);
}

TEST(ComponentRegistry, ResolvesAlgorithms) {
  testing::Script script;
  const ComponentRegistry r = testing::make_registry(script);
  EXPECT_EQ(r.resolve_algorithm({.name = "planner", .type = "rl_planner"}, "f"), "sarsa");
  EXPECT_EQ(r.resolve_algorithm(
                {.name = "planner", .type = "rl_planner", .algorithm = "q_learning"}, "f"),
            "q_learning");
  EXPECT_EQ(r.resolve_algorithm({.name = "sensor", .type = "pose_sensor"}, "f"), "");
  EXPECT_EQ(error_of([&] {
              r.resolve_algorithm({.name = "planner",
                                   .type = "rl_planner",
                                   .algorithm = "dqn",
                                   .location = {"s.yaml", 3, 4}},
                                  "components.planner");
            }),
            "s.yaml:3:4: components.planner.algorithm: unknown algorithm 'dqn' for component type "
            "'rl_planner' (known: sarsa, q_learning, value_iteration)");
  EXPECT_EQ(error_of([&] {
              r.resolve_algorithm({.name = "s", .type = "pose_sensor", .algorithm = "x"}, "f");
            }),
            "f.algorithm: component type 'pose_sensor' has no algorithm choice");
  EXPECT_EQ(error_of([&] { r.at("lidar", {}, "components.l.type"); }),
            "components.l.type: unknown component type 'lidar' (known: hold_position, "
            "knowledge_base, mpc, person_tracker, pose_sensor, rl_planner, task_list)");
}

TEST(ComponentRegistry, CreateChecksTheFactoryAgainstTheDeclaredPorts) {
  ComponentRegistry r;
  r.add({.type = "liar",
         .ports = {.outputs = {out("x", PortType::kNumber)}},
         .factory = [](const ComponentDecl&) {
           return testing::make({.outputs = {out("x", PortType::kFlag)}});
         }});
  r.add({.type = "null", .factory = [](const ComponentDecl&) { return nullptr; }});
  EXPECT_THROW(r.create({.name = "l", .type = "liar"}), std::logic_error);
  EXPECT_THROW(r.create({.name = "n", .type = "null"}), std::logic_error);
}

TEST(ComponentRegistry, BuildsASystemFromASpec) {
  testing::Script script;
  const ComponentRegistry r = testing::make_registry(script);
  SystemSpec spec{
      .components = {{.name = "sensor", .type = "pose_sensor"},
                     {.name = "tracker", .type = "person_tracker"}},
      .channels = {{.id = "pose", .from = {"sensor", "pose"}, .to = {"tracker", "pose"}}}};
  System system = build_system(spec, r);
  EXPECT_EQ(system.step_order(), (Strings{"sensor", "tracker"}));
  system.step(0.5);
  EXPECT_EQ(script.log, (Strings{"step sensor:", "step tracker:"}));
  EXPECT_EQ(system.variables().at("min_person_distance"), 5.0);

  spec.channels.clear();
  spec.components[1].location = {"k.yaml", 9, 5};
  EXPECT_EQ(error_of([&] { check_system_spec(spec, r); }),
            "k.yaml:9:5: tracker.pose: required input is not connected");
}

}  // namespace
}  // namespace strata
