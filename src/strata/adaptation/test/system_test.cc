#include "strata/adaptation/system.h"

#include <gtest/gtest.h>

#include "test_components.h"

namespace strata {
namespace {

using testing::in;
using testing::make;
using testing::out;

using Strings = std::vector<std::string>;

PortSpecs number_source() {
  return {.outputs = {out("value", PortType::kNumber)}};
}
PortSpecs number_sink() {
  return {.inputs = {in("value", PortType::kNumber)}};
}

std::string build_error(SystemBuilder& builder) {
  try {
    builder.build();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SystemBuilder, RejectsDanglingInput) {
  SystemBuilder b;
  b.add("src", make(number_source()));
  b.add("sink", make(number_sink()));
  EXPECT_EQ(build_error(b), "sink.value: required input is not connected");
}

TEST(SystemBuilder, OptionalInputMayStayUnconnected) {
  SystemBuilder b;
  b.add("sink", make({.inputs = {in("value", PortType::kNumber, /*required=*/false)}}));
  EXPECT_NO_THROW(b.build());
}

TEST(SystemBuilder, RejectsDoublyDrivenInput) {
  SystemBuilder b;
  b.add("a", make(number_source()));
  b.add("b", make(number_source()));
  b.add("sink", make(number_sink()));
  b.connect("a", "value", "sink", "value", "from_a");
  b.connect("b", "value", "sink", "value", "from_b");
  EXPECT_EQ(build_error(b),
            "channels.from_b.to: input sink.value is already driven by channel 'from_a'");
}

TEST(SystemBuilder, RejectsTypeMismatch) {
  SystemBuilder b;
  b.add("planner", make({.outputs = {out("plan", PortType::kPlan)}}));
  b.add("mpc", make({.inputs = {in("reference", PortType::kReferenceTrajectory)}}));
  b.connect("planner", "plan", "mpc", "reference", "plan");
  EXPECT_EQ(build_error(b),
            "channels.plan: type mismatch: planner.plan is plan but mpc.reference is "
            "reference_trajectory");
}

TEST(SystemBuilder, RejectsDuplicateChannelId) {
  SystemBuilder b;
  b.add("src",
        make({.outputs = {out("value", PortType::kNumber), out("other", PortType::kNumber)}}));
  b.add("sink", make({.inputs = {in("value", PortType::kNumber), in("other", PortType::kNumber)}}));
  b.connect("src", "value", "sink", "value", "link");
  b.connect("src", "other", "sink", "other", "link");
  EXPECT_EQ(build_error(b), "channels.link: duplicate channel id");
}

TEST(SystemBuilder, RejectsUnknownComponentsAndPorts) {
  {
    SystemBuilder b;
    b.add("sink", make(number_sink()));
    b.connect("nobody", "value", "sink", "value", "link");
    EXPECT_EQ(build_error(b), "channels.link.from: unknown component 'nobody'");
  }
  {
    SystemBuilder b;
    b.add("src", make(number_source()));
    b.add("sink", make(number_sink()));
    b.connect("src", "value", "sink", "valu", "link");
    EXPECT_EQ(build_error(b),
              "channels.link.to: component 'sink' has no input port 'valu' (inputs: value)");
  }
  {
    SystemBuilder b;
    b.add("src", make(number_source()));
    b.add("sink", make(number_sink()));
    b.connect("sink", "value", "src", "value", "backwards");
    EXPECT_EQ(build_error(b),
              "channels.backwards.from: component 'sink' has no output port 'value' (outputs: "
              "none)");
  }
}

TEST(SystemBuilder, RejectsDuplicateAndMalformedNames) {
  {
    SystemBuilder b;
    b.add("src", make(number_source()));
    b.add("src", make(number_source()));
    EXPECT_EQ(build_error(b), "components.src: duplicate component name");
  }
  {
    SystemBuilder b;
    b.add("my-src", make(number_source()));
    EXPECT_EQ(build_error(b), "components.my-src: component name 'my-src' is not an identifier");
  }
}

TEST(SystemBuilder, ErrorsCarryTheSourceLocation) {
  SystemBuilder b;
  b.add("src", make(number_source()));
  b.add("sink", make({.inputs = {in("flag", PortType::kFlag)}}));
  b.connect({.id = "link",
             .from = {"src", "value"},
             .to = {"sink", "flag"},
             .location = {"kitchen.yaml", 12, 7}});
  try {
    b.build();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "kitchen.yaml:12:7: channels.link: type mismatch: src.value is number but "
                 "sink.flag is flag");
    EXPECT_EQ(e.field(), "channels.link");
    EXPECT_EQ(e.location().line, 12);
  }
}

TEST(SystemBuilder, RejectsCycleWithoutDelay) {
  const PortSpecs relay{.inputs = {in("in", PortType::kNumber)},
                        .outputs = {out("out", PortType::kNumber)}};
  SystemBuilder b;
  b.add("a", make(relay));
  b.add("b", make(relay));
  b.add("c", make(relay));
  b.connect("a", "out", "b", "in", "ab");
  b.connect("b", "out", "c", "in", "bc");
  b.connect("c", "out", "a", "in", "ca");
  EXPECT_EQ(build_error(b),
            "channels.ab: channels form a cycle without a delayed channel: a -> b -> c -> a "
            "(mark one of them delayed)");
}

TEST(SystemBuilder, IsSingleUse) {
  SystemBuilder b;
  b.add("src", make(number_source()));
  b.build();
  EXPECT_THROW(b.build(), std::logic_error);
  EXPECT_THROW(b.add("x", make(number_source())), std::logic_error);
}

TEST(System, StepsInChannelOrderAndDeliversWithinTheStep) {
  Strings log;
  const PortSpecs relay{.inputs = {in("in", PortType::kNumber)},
                        .outputs = {out("out", PortType::kNumber)}};
  Strings seen;
  auto forward = [&seen](ComponentContext& ctx) {
    const double* v = ctx.input_as<double>("in");
    ASSERT_NE(v, nullptr);
    seen.push_back(ctx.component_name() + "=" + std::to_string(static_cast<int>(*v)));
    ctx.send("out", *v + 1.0);
  };
  SystemBuilder b;
  // Added in reverse so that the order comes from the channels, not from add.
  b.add("sink", make(relay, forward, &log));
  b.add("middle", make(relay, forward, &log));
  b.add("source", make(
                      number_source(),
                      [](ComponentContext& ctx) { ctx.send("value", ctx.time_s() * 10); }, &log));
  b.connect("middle", "out", "sink", "in", "m2s");
  b.connect("source", "value", "middle", "in", "s2m");
  // The sink's output is unused: outputs need not be connected.
  System system = b.build();
  EXPECT_EQ(system.step_order(), (Strings{"source", "middle", "sink"}));
  log.clear();
  system.step(1.0);
  system.step(2.0);
  EXPECT_EQ(log, (Strings{"step source", "step middle", "step sink", "step source", "step middle",
                          "step sink"}));
  EXPECT_EQ(seen, (Strings{"middle=10", "sink=11", "middle=20", "sink=21"}));
  ASSERT_NE(system.output("sink", "out"), nullptr);
  EXPECT_EQ(std::get<double>(*system.output("sink", "out")), 22.0);
}

TEST(System, DelayedChannelDeliversAfterTheStep) {
  // planner -> mpc is immediate, mpc -> planner (feasibility) is delayed.
  std::vector<double> planner_saw;
  SystemBuilder b;
  b.add("planner", make({.inputs = {in("feasible", PortType::kFlag, false)},
                         .outputs = {out("plan_id", PortType::kNumber)}},
                        [&](ComponentContext& ctx) {
                          const bool* f = ctx.input_as<bool>("feasible");
                          planner_saw.push_back(f == nullptr ? -1.0 : (*f ? 1.0 : 0.0));
                          EXPECT_EQ(ctx.input_updated("feasible"), f != nullptr);
                          ctx.send("plan_id", ctx.time_s());
                        }));
  b.add("mpc", make({.inputs = {in("plan_id", PortType::kNumber)},
                     .outputs = {out("feasible", PortType::kFlag)}},
                    [](ComponentContext& ctx) {
                      ctx.send("feasible", *ctx.input_as<double>("plan_id") >= 2.0);
                    }));
  b.connect("planner", "plan_id", "mpc", "plan_id", "plan");
  b.connect({.id = "feedback",
             .from = {"mpc", "feasible"},
             .to = {"planner", "feasible"},
             .delayed = true});
  System system = b.build();
  EXPECT_EQ(system.step_order(), (Strings{"planner", "mpc"}));
  for (double t : {1.0, 2.0, 3.0}) system.step(t);
  // Step 1: nothing yet; step 2: mpc's answer to plan 1 (false); step 3: to plan 2 (true).
  EXPECT_EQ(planner_saw, (std::vector<double>{-1.0, 0.0, 1.0}));
}

TEST(System, InputHoldsTheLastMessageAndReportsUpdates) {
  std::vector<bool> updated;
  std::vector<double> values;
  SystemBuilder b;
  b.add("src", make(number_source(), [](ComponentContext& ctx) {
          if (ctx.time_s() == 1.0) ctx.send("value", 5.0);  // sends only once
        }));
  b.add("sink", make(number_sink(), [&](ComponentContext& ctx) {
          updated.push_back(ctx.input_updated("value"));
          values.push_back(*ctx.input_as<double>("value"));
        }));
  b.connect("src", "value", "sink", "value", "link");
  System system = b.build();
  system.step(1.0);
  system.step(2.0);
  EXPECT_EQ(updated, (std::vector<bool>{true, false}));
  EXPECT_EQ(values, (std::vector<double>{5.0, 5.0}));
}

TEST(System, WrongUseOfPortsIsALogicError) {
  SystemBuilder b;
  b.add("src", make(number_source(), [](ComponentContext& ctx) { ctx.send("value", true); }));
  System system = b.build();
  try {
    system.step(0.0);
    FAIL() << "no error";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "component 'src' sent flag on output 'value' of type number");
  }
  SystemBuilder b2;
  b2.add("src", make(number_source(), [](ComponentContext& ctx) { ctx.send("nope", 1.0); }));
  System system2 = b2.build();
  EXPECT_THROW(system2.step(0.0), std::logic_error);
}

// The building block of a mode switch: change the active set while running.
TEST(System, ConfigureChangesActiveComponentsAndChannels) {
  Strings planner_log, holder_log;
  SystemBuilder b;
  b.add("sensor", make({.outputs = {out("pose", PortType::kPose)}}, [](ComponentContext& ctx) {
          ctx.send("pose", Pose2{ctx.time_s(), 0, 0});
        }));
  b.add("planner",
        make(
            {.inputs = {in("pose", PortType::kPose)}, .outputs = {out("plan", PortType::kPlan)}},
            [](ComponentContext& ctx) {
              ctx.send("plan", PlanMessage{.feasible = ctx.algorithm() == "sarsa"});
            },
            &planner_log),
        {.algorithm = "sarsa"});
  b.add("mpc", make({.inputs = {in("pose", PortType::kPose), in("plan", PortType::kPlan, false)},
                     .outputs = {out("result", PortType::kMpcResult)}},
                    [](ComponentContext& ctx) {
                      ctx.send("result",
                               MpcResultMessage{.feasible = ctx.input("plan") != nullptr});
                    }));
  b.add("holder", make({.inputs = {in("pose", PortType::kPose)}}, {}, &holder_log));
  b.connect("sensor", "pose", "planner", "pose", "pose_planner");
  b.connect("sensor", "pose", "mpc", "pose", "pose_mpc");
  b.connect("sensor", "pose", "holder", "pose", "pose_holder");
  b.connect("planner", "plan", "mpc", "plan", "plan");
  System system = b.build();
  EXPECT_EQ(system.active_components(), (Strings{"sensor", "planner", "mpc", "holder"}));
  EXPECT_EQ(planner_log, (Strings{"activate sarsa"}));

  system.configure({{{"sensor", ""}, {"planner", "sarsa"}, {"mpc", "native"}}});
  EXPECT_EQ(system.active_components(), (Strings{"sensor", "planner", "mpc"}));
  EXPECT_EQ(system.active_channels(), (Strings{"plan", "pose_mpc", "pose_planner"}));
  EXPECT_EQ(holder_log, (Strings{"activate ", "deactivate"}));
  system.step(1.0);
  EXPECT_EQ(system.variables().at("plan_feasible"), 1.0);
  EXPECT_EQ(system.variables().at("result_feasible"), 1.0);

  // Planner out: its channel to the MPC goes inactive and the MPC's input is cleared.
  system.configure({{{"sensor", ""}, {"mpc", "native"}, {"holder", ""}}});
  EXPECT_EQ(system.active_components(), (Strings{"sensor", "mpc", "holder"}));
  EXPECT_EQ(system.active_channels(), (Strings{"pose_holder", "pose_mpc"}));
  EXPECT_EQ(system.variables().count("plan_feasible"), 0u);
  system.step(2.0);
  EXPECT_EQ(system.variables().at("result_feasible"), 0.0);
  EXPECT_EQ(planner_log.back(), "deactivate");
  const auto planner_steps = system.component("planner")->step_count();
  system.step(3.0);
  EXPECT_EQ(system.component("planner")->step_count(), planner_steps);

  // Back with another algorithm; the same component object resumes.
  system.configure({{{"sensor", ""}, {"planner", "q_learning"}, {"mpc", "native"}}});
  EXPECT_EQ(planner_log.back(), "activate q_learning");
  system.step(4.0);
  EXPECT_EQ(system.variables().at("plan_feasible"), 0.0);
  EXPECT_EQ(system.variables().at("result_feasible"), 1.0);
  // The same set with a new algorithm re-activates only the changed component.
  const auto before = planner_log.size();
  system.configure({{{"sensor", ""}, {"planner", "sarsa"}, {"mpc", "native"}}});
  EXPECT_EQ(planner_log.size(), before + 1);
  EXPECT_EQ(planner_log.back(), "activate sarsa");
}

TEST(System, ConfigureRejectsUnknownOrUndrivenAndKeepsTheSystem) {
  SystemBuilder b;
  b.add("sensor", make({.outputs = {out("pose", PortType::kPose)}}));
  b.add("planner", make({.inputs = {in("pose", PortType::kPose)}}));
  b.connect("sensor", "pose", "planner", "pose", "pose");
  System system = b.build();
  try {
    system.configure({{{"planner", ""}}});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "planner.pose: required input is driven by channel 'pose' from 'sensor', which "
                 "is not active");
  }
  try {
    system.configure({{{"tracker", ""}}});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "components.tracker: unknown component 'tracker'");
  }
  EXPECT_EQ(system.active_components(), (Strings{"sensor", "planner"}));
}

// An actuator that returns early sends nothing: the tick's command must not
// be the previous tick's message, which output() still holds.
TEST(System, FreshOutputIsOnlyWhatTheLatestStepSent) {
  int tick = 0;
  SystemBuilder b;
  b.add("actuator", make(number_source(), [&tick](ComponentContext& c) {
          if (tick == 1) return;  // e.g. no pose this tick
          c.send("value", Message{static_cast<double>(tick)});
        }));
  System system = b.build();
  EXPECT_EQ(system.fresh_output("actuator", "value"), nullptr);
  system.step(0.0);
  ASSERT_NE(system.fresh_output("actuator", "value"), nullptr);
  EXPECT_EQ(std::get<double>(*system.fresh_output("actuator", "value")), 0.0);
  tick = 1;
  system.step(0.1);
  EXPECT_EQ(system.fresh_output("actuator", "value"), nullptr);
  ASSERT_NE(system.output("actuator", "value"), nullptr);  // held, but stale
  EXPECT_EQ(system.component("actuator")->step_count(), 2);
  tick = 2;
  system.step(0.2);
  ASSERT_NE(system.fresh_output("actuator", "value"), nullptr);
  EXPECT_EQ(std::get<double>(*system.fresh_output("actuator", "value")), 2.0);
  EXPECT_EQ(system.fresh_output("actuator", "nonexistent"), nullptr);
}

// A step that throws did not complete and is not counted.
TEST(Component, StepCountCountsCompletedSteps) {
  SystemBuilder b;
  b.add("failing", make(number_source(), [](ComponentContext&) { throw std::runtime_error("x"); }));
  System system = b.build();
  EXPECT_THROW(system.step(0.0), std::runtime_error);
  EXPECT_EQ(system.component("failing")->step_count(), 0);
}

}  // namespace
}  // namespace strata
