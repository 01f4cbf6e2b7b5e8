#include "strata/adaptation/mode_switch_diagram.h"

#include <gtest/gtest.h>

#include "test_registry.h"

namespace strata {
namespace {

using Strings = std::vector<std::string>;

const std::string kData = std::string(STRATA_SOURCE_DIR) + "/tests/data/adaptation/";

// Lines 1-6; the modes follow from line 7.
const std::string kHeader =
    "components:\n"
    "  sensor: pose_sensor\n"
    "  tracker: person_tracker\n"
    "channels:\n"
    "  - {id: pose, from: sensor.pose, to: tracker.pose}\n"
    "modes:\n";

class DiagramTest : public ::testing::Test {
 protected:
  ModeSwitchDiagram parse(const std::string& yaml) {
    return parse_mode_switch_diagram_text(yaml, "inline.yaml", registry_);
  }
  std::string error_of(const std::string& yaml) {
    try {
      parse(yaml);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
  std::string file_error(const std::string& name) {
    try {
      load_mode_switch_diagram(kData + name, registry_);
    } catch (const InputError& e) {
      std::string what = e.what();
      return what.rfind(kData, 0) == 0 ? what.substr(kData.size()) : what;
    }
    return "no error";
  }
  ModeSwitchDiagram kitchen() {
    return load_mode_switch_diagram(kData + "kitchen_modes.yaml", registry_);
  }

  testing::Script script_;
  ComponentRegistry registry_ = testing::make_registry(script_);
};

TEST_F(DiagramTest, ParsesTheKitchenDiagram) {
  const ModeSwitchDiagram d = kitchen();
  EXPECT_EQ(d.modes(), (Strings{"deliver", "drive", "careful", "wait", "done"}));
  EXPECT_EQ(d.leaf_modes(), (Strings{"drive", "careful", "wait", "done"}));
  EXPECT_EQ(d.initial_mode(), "deliver");
  EXPECT_EQ(d.initial_leaf(), "drive");
  EXPECT_EQ(d.path("careful"), "deliver/careful");
  EXPECT_EQ(d.parent("wait"), "deliver");
  EXPECT_EQ(d.parent("deliver"), "");
  EXPECT_FALSE(d.is_leaf("deliver"));
  EXPECT_EQ(d.entry_leaf("deliver"), "drive");
  EXPECT_EQ(d.system_spec().components.size(), 7u);
  EXPECT_EQ(d.system_spec().channels.size(), 8u);
  EXPECT_TRUE(d.system_spec().channels.back().delayed);

  using Map = std::map<std::string, std::string, std::less<>>;
  EXPECT_EQ(d.configuration("drive").components, (Map{{"kb", ""},
                                                      {"mpc", "native"},
                                                      {"planner", "sarsa"},
                                                      {"sensor", ""},
                                                      {"tasks", ""},
                                                      {"tracker", ""}}));
  EXPECT_EQ(d.configuration("careful").components.at("mpc"), "ipopt");
  EXPECT_EQ(d.configuration("careful").components.at("planner"), "sarsa");  // the declared default
  EXPECT_EQ(d.configuration("wait").components,
            (Map{{"holder", ""}, {"kb", ""}, {"sensor", ""}, {"tasks", ""}, {"tracker", ""}}));
  EXPECT_EQ(d.configuration("done").components, (Map{{"sensor", ""}}));
  EXPECT_EQ(d.variables("done"),
            (Strings{"pose_phi", "pose_x", "pose_y", "time_in_mode_s", "time_s"}));
  const Strings drive = d.variables("drive");
  EXPECT_NE(std::find(drive.begin(), drive.end(), "plan_feasible"), drive.end());
  EXPECT_NE(std::find(drive.begin(), drive.end(), "result_solve_time_us"), drive.end());
}

TEST_F(DiagramTest, DescribesItselfAsATree) {
  EXPECT_EQ(kitchen().describe(),
            "deliver [sensor, tracker, kb, tasks]\n"
            "  -> done when tasks_left == 0 (priority 100)\n"
            "  drive * [planner: sarsa, mpc: native]\n"
            "    -> wait when !plan_feasible (priority 10)\n"
            "    -> careful when min_person_distance < 1.0\n"
            "  careful [planner, mpc: ipopt]\n"
            "    -> wait when !plan_feasible (priority 10)\n"
            "    -> drive when min_person_distance > 1.5\n"
            "  wait [holder]\n"
            "    -> drive when time_in_mode_s >= 2 && way_clear\n"
            "done [sensor]\n");
}

TEST_F(DiagramTest, NextModePicksTheHighestPriorityEnabledTransition) {
  const ModeSwitchDiagram d = kitchen();
  VariableMap in{{"plan_feasible", 1}, {"min_person_distance", 3}, {"tasks_left", 2}};
  EXPECT_EQ(d.next_mode("drive", in), std::nullopt);

  in["min_person_distance"] = 0.5;
  auto s = d.next_mode("drive", in);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->to, "careful");
  EXPECT_EQ(s->predicate, "min_person_distance < 1.0");
  EXPECT_EQ(s->values, (VariableMap{{"min_person_distance", 0.5}}));

  in["plan_feasible"] = 0;  // priority 10 beats 0
  s = d.next_mode("drive", in);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->to, "wait");
  EXPECT_EQ(s->predicate, "!plan_feasible");
  EXPECT_EQ(s->priority, 10);
  EXPECT_EQ(s->declared_in, "drive");

  in["tasks_left"] = 0;  // the parent's transition, priority 100, beats both
  s = d.next_mode("drive", in);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->from, "drive");
  EXPECT_EQ(s->to, "done");
  EXPECT_EQ(s->declared_in, "deliver");
  // ... and applies in every sub-mode of `deliver`.
  EXPECT_EQ(d.next_mode("wait", {{"tasks_left", 0}})->to, "done");
}

TEST_F(DiagramTest, NextModeIgnoresPredicatesOnUnknownValues) {
  const ModeSwitchDiagram d = kitchen();
  // wait -> drive needs way_clear; without a value the transition is not enabled.
  EXPECT_EQ(d.next_mode("wait", {{"time_in_mode_s", 5}}), std::nullopt);
  EXPECT_EQ(d.next_mode("wait", {{"time_in_mode_s", 5}, {"way_clear", 1}})->to, "drive");
  EXPECT_EQ(d.next_mode("wait", {{"time_in_mode_s", 1}, {"way_clear", 1}}), std::nullopt);
  EXPECT_THROW(d.next_mode("deliver", {}), std::invalid_argument);
  EXPECT_THROW(d.next_mode("nowhere", {}), std::invalid_argument);
}

TEST_F(DiagramTest, NestedModesEnterInitialChildrenAndTiesGoOutward) {
  const ModeSwitchDiagram d =
      parse(kHeader +
            "  outer:\n"
            "    components: [sensor]\n"
            "    transitions:\n"
            "      - {to: restart_me, when: pose_x > 10, priority: 1}\n"
            "      - {to: outer, when: pose_x < 0}\n"
            "    modes:\n"
            "      restart_me:\n"
            "        initial: a\n"
            "        modes:\n"
            "          b:\n"
            "            transitions: [{to: other, when: pose_x > 10, priority: 1}]\n"
            "          a:\n"
            "            components: [tracker]\n"
            "            transitions: [{to: b, when: way_clear}]\n"
            "      other:\n"
            "        transitions: [{to: restart_me, when: pose_y > 0}]\n");
  EXPECT_EQ(d.initial_leaf(), "a");  // outer -> restart_me (first child) -> a (its initial)
  EXPECT_EQ(d.path("a"), "outer/restart_me/a");
  EXPECT_EQ(d.configuration("a").components.size(), 2u);  // sensor inherited, tracker own
  EXPECT_EQ(d.configuration("b").components.size(), 1u);
  EXPECT_EQ(d.next_mode("a", {{"way_clear", 1}, {"pose_x", 0}})->to, "b");
  // In b both `outer` and `b` have a priority-1 transition enabled: the outer one wins.
  const auto s = d.next_mode("b", {{"pose_x", 11}});
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->declared_in, "outer");
  EXPECT_EQ(s->target, "restart_me");
  EXPECT_EQ(s->to, "a");
  // From a the same outer transition would lead to a itself: not enabled.
  EXPECT_EQ(d.next_mode("a", {{"pose_x", 11}, {"way_clear", 0}}), std::nullopt);
  // `to: outer` from inside outer restarts it at its initial leaf.
  EXPECT_EQ(d.next_mode("other", {{"pose_x", -1}, {"pose_y", 0}})->to, "a");
}

TEST_F(DiagramTest, ComponentsMayBeAMap) {
  const ModeSwitchDiagram d = parse(kHeader +
                                    "  only:\n"
                                    "    components: {sensor: ~, tracker: }\n");
  EXPECT_EQ(d.configuration("only").components.size(), 2u);
  EXPECT_EQ(d.initial_leaf(), "only");
}

TEST_F(DiagramTest, RejectsUnreachableModes) {
  EXPECT_EQ(file_error("bad_unreachable.yaml"),
            "bad_unreachable.yaml:17:5: adaptation.modes.parked: mode 'parked' is unreachable "
            "from the initial mode 'watch'");
  // A composite mode none of whose leaves is reachable is reported itself.
  EXPECT_EQ(error_of(kHeader + "  start:\n"
                               "    components: [sensor]\n"
                               "  island:\n"
                               "    modes:\n"
                               "      x: {transitions: [{to: y, when: 'true'}]}\n"
                               "      y: {transitions: [{to: x, when: 'true'}]}\n"),
            "inline.yaml:9:3: adaptation.modes.island: mode 'island' is unreachable from the "
            "initial mode 'start'");
}

TEST_F(DiagramTest, RejectsPredicatesOnVariablesTheModeLacks) {
  EXPECT_EQ(file_error("bad_missing_variable.yaml"),
            "bad_missing_variable.yaml:18:29: adaptation.modes.wait.transitions[0].when: variable "
            "'plan_feasible' is not provided in mode 'wait' (provided: holding, pose_phi, pose_x, "
            "pose_y, time_in_mode_s, time_s)");
  // A transition of a composite mode must work in each of its leaves.
  EXPECT_EQ(error_of(kHeader + "  top:\n"
                               "    components: [sensor]\n"
                               "    transitions: [{to: end, when: way_clear}]\n"
                               "    modes:\n"
                               "      seeing: {components: [tracker]}\n"
                               "      blind: {}\n"
                               "  end: {}\n"),
            "inline.yaml:9:35: adaptation.modes.top.transitions[0].when: variable 'way_clear' is "
            "not provided in mode 'top/blind' (provided: pose_phi, pose_x, pose_y, time_in_mode_s, "
            "time_s)");
}

TEST_F(DiagramTest, RejectsUnknownNames) {
  EXPECT_EQ(error_of(kHeader + "  a:\n    components: [sensor, lidar]\n"),
            "inline.yaml:8:26: adaptation.modes.a.components[1]: unknown component 'lidar' "
            "(declared: sensor, tracker)");
  EXPECT_EQ(error_of(kHeader + "  a:\n    transitions: [{to: b, when: 'true'}]\n"),
            "inline.yaml:8:24: adaptation.modes.a.transitions[0].to: unknown mode 'b'");
  EXPECT_EQ(error_of("initial: start\n" + kHeader + "  a: {}\n"),
            "inline.yaml:1:10: adaptation.initial: unknown mode 'start'");
  EXPECT_EQ(error_of("components:\n  s: {type: lidar}\nmodes:\n  a: {}\n"),
            "inline.yaml:2:13: adaptation.components.s.type: unknown component type 'lidar' "
            "(known: hold_position, knowledge_base, mpc, person_tracker, pose_sensor, rl_planner, "
            "task_list)");
  EXPECT_EQ(error_of("components:\n  p: {type: rl_planner, algorithm: dqn}\nmodes:\n  a: {}\n"),
            "inline.yaml:2:36: adaptation.components.p.algorithm: unknown algorithm 'dqn' for "
            "component type 'rl_planner' (known: sarsa, q_learning, value_iteration)");
  EXPECT_EQ(
      error_of("components:\n  s: pose_sensor\n  p: rl_planner\n"
               "channels: [{id: pose, from: s.pose, to: p.pose}]\n"
               "modes:\n  a:\n    components: [s, p: ppo]\n"),
      "inline.yaml:7:24: adaptation.modes.a.components[1].algorithm: unknown algorithm 'ppo' for "
      "component type 'rl_planner' (known: sarsa, q_learning, value_iteration)");
  EXPECT_EQ(error_of(kHeader + "  a:\n    modes:\n      b: {}\n  b: {}\n"),
            "inline.yaml:10:3: adaptation.modes.b: duplicate mode name (also a/b); mode names are "
            "global");
}

TEST_F(DiagramTest, RejectsMalformedBlocks) {
  EXPECT_EQ(error_of(kHeader + "  a:\n    transitons: []\n"),
            "inline.yaml:8:5: adaptation.modes.a: unknown key 'transitons' (expected: components, "
            "description, initial, modes, transitions)");
  EXPECT_EQ(error_of(kHeader + "  a:\n    transitions: [{to: a2, when: 'x <', priority: 1}]\n"
                               "  a2: {}\n"),
            "inline.yaml:8:38: adaptation.modes.a.transitions[0].when: bad expression 'x <': "
            "Unexpected end of expression");
  EXPECT_EQ(error_of(kHeader + "  a:\n    transitions: [{to: a2, when: 'true', priority: high}]\n"
                               "  a2: {}\n"),
            "inline.yaml:8:52: adaptation.modes.a.transitions[0].priority: expected an integer");
  EXPECT_EQ(error_of(kHeader + "  a:\n    transitions: [{to: a, when: 'true'}]\n"),
            "inline.yaml:8:24: adaptation.modes.a.transitions[0].to: a leaf mode's transition to "
            "itself can never fire");
  EXPECT_EQ(error_of("components: {}\nchannels: []\n"),
            "inline.yaml:1:1: adaptation: missing key 'modes'");
  EXPECT_EQ(error_of("components: {}\nmodes: []\n"),
            "inline.yaml:2:8: adaptation.modes: expected a map");
  EXPECT_EQ(error_of("modes:\n  a: {}\n  a: {}\n"),
            "inline.yaml:3:3: adaptation.modes: duplicate key 'a'");
  EXPECT_EQ(error_of("modes: {a: {}\n"), "inline.yaml:2:1: end of map flow not found");
  EXPECT_EQ(
      file_error("bad_yaml_tag.yaml"),
      "bad_yaml_tag.yaml:8:29: adaptation.modes.idle.transitions[0].when: '!plan_feasible' is "
      "read as a YAML tag; quote the expression, e.g. when: \"!plan_feasible\"");
}

TEST_F(DiagramTest, RejectsWiringErrorsWithTheirLocation) {
  EXPECT_EQ(error_of("components:\n  s: pose_sensor\n  m: mpc\n"
                     "channels:\n  - {id: ref, from: s.pose, to: m.reference}\n"
                     "modes:\n  a: {}\n"),
            "inline.yaml:5:5: adaptation.channels.ref: type mismatch: s.pose is pose but "
            "m.reference is reference_trajectory");
  EXPECT_EQ(error_of("components:\n  s: pose_sensor\n  t: person_tracker\n"
                     "modes:\n  a: {}\n"),
            "inline.yaml:3:3: t.pose: required input is not connected");
  EXPECT_EQ(error_of("components:\n  s: pose_sensor\n"
                     "channels:\n  - {id: x, from: s, to: s.pose}\n"
                     "modes:\n  a: {}\n"),
            "inline.yaml:4:19: adaptation.channels[0].from: expected component.port, got 's'");
}

TEST_F(DiagramTest, RejectsModesWhoseComponentsLackTheirInputs) {
  // The MPC needs the planner's reference; a mode running the MPC alone is rejected.
  EXPECT_EQ(error_of("components:\n  s: pose_sensor\n  p: rl_planner\n  m: mpc\n"
                     "channels:\n"
                     "  - {id: pose_p, from: s.pose, to: p.pose}\n"
                     "  - {id: pose_m, from: s.pose, to: m.pose}\n"
                     "  - {id: ref, from: p.reference, to: m.reference}\n"
                     "modes:\n"
                     "  full: {components: [s, p, m]}\n"
                     "  broken: {components: [s, m]}\n"),
            "inline.yaml:11:3: adaptation.modes.broken: input m.reference is driven by channel "
            "'ref' from 'p', which is not active in mode 'broken'");
  // Two trackers expose the same variables: a predicate could not tell them apart.
  EXPECT_EQ(error_of("components:\n  s: pose_sensor\n  t1: person_tracker\n  t2: person_tracker\n"
                     "channels:\n"
                     "  - {id: p1, from: s.pose, to: t1.pose}\n"
                     "  - {id: p2, from: s.pose, to: t2.pose}\n"
                     "modes:\n"
                     "  both: {components: [s, t1, t2]}\n"),
            "inline.yaml:9:3: adaptation.modes.both: variable 'tracks_count' is exposed by both "
            "t1.tracks and t2.tracks in mode 'both'");
}

// Whatever the input, a malformed block is an InputError, never a crash.
TEST_F(DiagramTest, MalformedInputsAreInputErrors) {
  const std::vector<std::string> bad = {
      "",
      "[]",
      "modes: 5",
      "modes: {a: 5}",
      "modes: {a: {transitions: 5}}",
      "modes: {a: {transitions: [5]}}",
      "modes: {a: {transitions: [{to: a}]}}",
      "modes: {a: {transitions: [{when: 'true'}]}}",
      "modes: {a: {transitions: [{to: [x], when: 'true'}]}}",
      "modes: {a: {transitions: [{to: b, when: [1]}]}, b: {}}",
      "modes: {a: {modes: {}}}",
      "modes: {a: {modes: []}}",
      "modes: {a: {initial: b}}",
      "modes: {a: {initial: c, modes: {b: {}}}, c: {}}",
      "modes: {a: {components: 5}}",
      "modes: {a: {components: [{x: 1, y: 2}]}}",
      "modes: {'a b': {}}",
      "components: [a]\nmodes: {a: {}}",
      "components: {s: {algorithm: x}}\nmodes: {a: {}}",
      "components: {s: {type: pose_sensor, extra: 1}}\nmodes: {a: {}}",
      "components: {s: pose_sensor}\nchannels: {x: 1}\nmodes: {a: {}}",
      "components: {s: pose_sensor}\nchannels: [{id: x, from: s.pose}]\nmodes: {a: {}}",
      "components: {s: pose_sensor, t: person_tracker}\n"
      "channels: [{id: x, from: s.pose, to: t.pose, delayed: maybe}]\nmodes: {a: {}}",
      "components: {s: pose_sensor, t: person_tracker}\n"
      "channels: [{id: x, from: s.pose, to: t.pose}, {id: x, from: s.pose, to: t.pose}]\n"
      "modes: {a: {}}",
      "modes: {a: {transitions: [{to: b, when: 'x'}]}, b: {}}",
      "modes: {a: {transitions: [{to: b, when: '1 +* 2'}]}, b: {}}",
      "modes: {a: {transitions: [{to: b, when: 'true', priority: 1e99}]}, b: {}}",
      "modes: {a: {}}\nmodes: {b: {}}",
      "modes: {a: {}}\ninitial: [a]",
      "{{{",
  };
  for (const auto& yaml : bad) {
    EXPECT_THROW(parse(yaml), InputError) << yaml;
  }
}

}  // namespace
}  // namespace strata
