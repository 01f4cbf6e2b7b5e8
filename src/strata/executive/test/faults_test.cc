// Faults in the loop (issue 16): the schedule, and each fault kind injected
// into a short kitchen mission with its trace events and the loop's
// guarantees: no command that is not finite is ever applied, the robot
// brakes to rest while it cannot see, and it resumes and delivers after.

#include "strata/executive/faults.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "strata/executive/mission.h"
#include "strata/executive/run_json.h"
#include "strata/executive/run_trace.h"

namespace strata {
namespace {

FaultSpec fault(const std::string& text) {
  std::string error;
  const std::optional<FaultSpec> f = parse_fault_text(text, error);
  EXPECT_TRUE(f.has_value()) << error;
  return f.value_or(FaultSpec{});
}

TEST(FaultSchedule, WindowsAndTheirEvents) {
  FaultSchedule s(
      {fault("sensor_dropout@1:0.5"), fault("person_jump@2.05:1"), fault("slow_tick@3:1:4")}, 0.1,
      1);
  RunTrace trace;
  int dropped = 0, jumps = 0;
  for (int k = 0; k < 60; ++k) {
    const double t = k * 0.1;
    s.advance(t, trace);
    dropped += s.dropout(t) ? 1 : 0;
    Pose2 pose{0.0, 0.0, 0.0};
    std::vector<Vec2> persons = {Vec2(5.0, 0.0), Vec2(1.0, 1.0)};
    const bool frame = s.corrupt(t, pose, persons);
    EXPECT_EQ(frame, !s.dropout(t));
    if (frame && (persons[1] - Vec2(1.0, 1.0)).norm() > 1e-12) {
      ++jumps;
      EXPECT_NEAR((persons[1] - Vec2(1.0, 1.0)).norm(), 1.0, 1e-12);  // the nearest, by 1 m
      EXPECT_EQ(persons[0], Vec2(5.0, 0.0));
      EXPECT_NEAR(t, 2.1, 1e-9);  // the first tick at or after at_s
    }
    EXPECT_DOUBLE_EQ(s.tick_factor(t), t >= 3.0 - 1e-9 && t < 4.0 - 1e-9 ? 4.0 : 1.0);
  }
  EXPECT_EQ(dropped, 5);
  EXPECT_EQ(jumps, 1);
  std::vector<std::string> events;
  for (const TraceEvent& e : trace.events) {
    events.push_back(e.kind + " " + e.detail + " " + std::to_string(std::lround(e.time_s * 10)));
  }
  EXPECT_EQ(events, (std::vector<std::string>{
                        "fault_start sensor_dropout@1:0.5 10", "fault_end sensor_dropout@1:0.5 15",
                        "fault_start person_jump@2.05:1 21", "fault_end person_jump@2.05:1 22",
                        "fault_start slow_tick@3:1:4 30", "fault_end slow_tick@3:1:4 40"}));
  EXPECT_EQ(s.faults()[1].person, 1);
}

TEST(FaultSchedule, NanMeasurementCorruptsThePoseAndThePersonsForOneTick) {
  FaultSchedule s({fault("nan_measurement@0.2")}, 0.1, 1);
  for (int k = 0; k < 5; ++k) {
    Pose2 pose{1.0, 2.0, 0.0};
    std::vector<Vec2> persons = {Vec2(5.0, 0.0)};
    s.corrupt(k * 0.1, pose, persons);
    EXPECT_EQ(std::isnan(pose.x), k == 2);
    EXPECT_EQ(!persons[0].allFinite(), k == 2);
  }
}

TEST(FaultSchedule, RandomFaultsAreDrawnFromTheSeed) {
  std::set<FaultKind> kinds;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const FaultSpec f = draw_random_fault(seed);
    EXPECT_EQ(f.text(), draw_random_fault(seed).text());
    EXPECT_GE(f.at_s, 5.0);
    EXPECT_LE(f.at_s, 60.0);
    std::string error;
    EXPECT_TRUE(parse_fault_text(f.text(), error).has_value()) << f.text() << ": " << error;
    kinds.insert(f.kind);
  }
  EXPECT_EQ(kinds.size(), 5u);
  EXPECT_NE(draw_random_fault(1).text(), draw_random_fault(2).text());
}

// The built-in kitchen with its first delivery only (two legs).
Scenario short_kitchen() {
  Scenario sc = builtin_kitchen();
  sc.tasks.resize(1);
  // The fault windows below lie where the robot drives under the MPC on the
  // grid Σ's plan; on the lattice's (faster, issue 12) plan it yields to a
  // person then, with no MPC solve to fault. These tests are about the
  // faults, so they keep the plan they were timed for.
  sc.planning.abstraction = "grid";
  return sc;
}

MissionResult run_with(const std::string& text) {
  MissionOptions o;
  o.faults.push_back(fault(text));
  return run_mission(short_kitchen(), o);
}

// What holds for every fault: its events, no command that is not finite,
// the delivery done without contact.
void expect_survived(const MissionResult& r, const std::string& text) {
  int starts = 0, ends = 0;
  for (const TraceEvent& e : r.trace.events) {
    starts += e.kind == "fault_start" && e.detail == text ? 1 : 0;
    ends += e.kind == "fault_end" && e.detail == text ? 1 : 0;
    EXPECT_NE(e.kind, "nonfinite_command");
  }
  EXPECT_EQ(starts, 1) << text;
  EXPECT_EQ(ends, 1) << text;
  ASSERT_EQ(r.faults.size(), 1u);
  EXPECT_GE(r.faults[0].start_s, 0.0);
  EXPECT_GT(r.faults[0].end_s, r.faults[0].start_s);
  EXPECT_EQ(r.summary.faults, std::vector<std::string>{text});
  ASSERT_FALSE(r.samples.empty());
  for (const TickSample& s : r.samples) {
    ASSERT_TRUE(s.command.allFinite()) << text << " at " << s.time_s;
    ASSERT_TRUE(std::isfinite(s.robot.x) && std::isfinite(s.robot.y)) << text << " at " << s.time_s;
  }
  EXPECT_EQ(r.summary.deliveries_done, r.summary.deliveries_total) << text;
  EXPECT_EQ(r.summary.collisions_static, 0) << text;
  EXPECT_EQ(r.summary.final_mode, "done") << text;
}

TEST(FaultsInTheLoop, SensorDropoutBrakesToRestAndResumes) {
  const std::string text = "sensor_dropout@8:5";
  const MissionResult r = run_with(text);
  expect_survived(r, text);
  // Blind after 0.3 s without measurements ...
  const ModeSwitchRecord* blind = nullptr;
  const ModeSwitchRecord* back = nullptr;
  for (const ModeSwitchRecord& m : r.trace.mode_switches) {
    if (m.to == "blind" && blind == nullptr) blind = &m;
    if (m.from == "blind" && back == nullptr) back = &m;
  }
  ASSERT_NE(blind, nullptr);
  EXPECT_NEAR(blind->time_s, 8.2, 1e-9);
  // ... at rest from the tick after until the measurements come back ...
  int still = 0;
  for (const TickSample& s : r.samples) {
    if (s.time_s < 8.3 - 1e-9 || s.time_s >= 13.0 - 1e-9) continue;
    EXPECT_EQ(s.mode, "blind") << s.time_s;
    EXPECT_EQ(s.command, RobotInput::Zero()) << s.time_s;
    ++still;
  }
  EXPECT_EQ(still, 47);
  // The robot's inputs have no acceleration limit in the kitchen: at rest
  // from the first braking tick on (its pose sampled before each tick).
  for (std::size_t i = 1; i < r.samples.size(); ++i) {
    const double t = r.samples[i].time_s;
    if (t < 8.4 - 1e-9 || t >= 13.0 - 1e-9) continue;
    EXPECT_NEAR((r.samples[i].robot.position() - r.samples[i - 1].robot.position()).norm(), 0.0,
                1e-12)
        << t;
  }
  // ... and on when they do.
  ASSERT_NE(back, nullptr);
  EXPECT_NEAR(back->time_s, 13.0, 1e-9);
  EXPECT_EQ(back->to, "wait");
  const nlohmann::json j = run_json(r);
  ASSERT_EQ(j["faults"].size(), 1u);
  EXPECT_EQ(j["faults"][0]["fault"], text);
  EXPECT_EQ(j["faults"][0]["start_s"].get<double>(), r.faults[0].start_s);
}

TEST(FaultsInTheLoop, PersonJumpMovesTheNearestPersonForOneTick) {
  const std::string text = "person_jump@8:2";
  const MissionResult r = run_with(text);
  expect_survived(r, text);
  ASSERT_GE(r.faults[0].person, 0);
  EXPECT_NEAR(r.faults[0].end_s - r.faults[0].start_s, 0.1, 1e-9);
  EXPECT_FALSE(run_json(r)["faults"][0]["person"].is_null());
}

TEST(FaultsInTheLoop, NanMeasurementIsRejectedAtTheSensorAndTheTracker) {
  const std::string text = "nan_measurement@8";
  const MissionResult r = run_with(text);
  expect_survived(r, text);
  int rejected = 0;
  for (const TraceEvent& e : r.trace.events) {
    if (e.kind == "measurement_rejected") {
      ++rejected;
      EXPECT_NEAR(e.time_s, 8.0, 1e-9);
    }
  }
  EXPECT_EQ(rejected, 1);
  for (const MpcSolveRecord& m : r.trace.mpc) EXPECT_NE(m.status, "invalid_problem") << m.time_s;
}

TEST(FaultsInTheLoop, SolverTimeoutBrakesForItsDurationOnly) {
  const std::string text = "solver_timeout@8:2";
  const MissionResult r = run_with(text);
  expect_survived(r, text);
  int timeouts = 0;
  std::set<long> answered;  // ticks (in Δt) with an answer from the knowledge base
  for (const MpcSolveRecord& m : r.trace.mpc) {
    const bool inside = m.time_s >= 8.0 - 1e-9 && m.time_s < 10.0 - 1e-9;
    // A knowledge-base hit needs no solve, so it still answers.
    if (inside && m.kb == "hit") {
      answered.insert(std::lround(m.time_s * 10));
      continue;
    }
    EXPECT_EQ(m.status == "timeout", inside) << m.time_s << " " << m.status;
    if (inside) {
      EXPECT_TRUE(m.used_fallback);
    }
    timeouts += m.status == "timeout" ? 1 : 0;
  }
  EXPECT_GE(timeouts, 10);
  int braked = 0;
  for (const TickSample& s : r.samples) {
    const bool inside = s.time_s >= 8.0 - 1e-9 && s.time_s < 10.0 - 1e-9;
    // The MPC's and the holder's answers are the braking fallback (the
    // evader plans without the MPC).
    if (inside && s.mode != "yield" && answered.count(std::lround(s.time_s * 10)) == 0) {
      EXPECT_EQ(s.command, RobotInput::Zero()) << s.time_s;
      ++braked;
    }
  }
  EXPECT_GE(braked, 10);
}

TEST(FaultsInTheLoop, SlowTickComputesACommandEveryFactorTicksAndBrakesBetween) {
  const std::string text = "slow_tick@8:2:3";
  const MissionResult r = run_with(text);
  expect_survived(r, text);
  // Within the 2 s commands come at 8.0, 8.3, .., 9.9 only (the MPC's
  // solves say when); the ticks between brake.
  std::set<long> solved;
  for (const MpcSolveRecord& m : r.trace.mpc) solved.insert(std::lround(m.time_s * 10));
  int solves_inside = 0;
  for (long k = 80; k < 100; ++k) {
    const bool control = (k - 80) % 3 == 0;
    if (!control) {
      EXPECT_EQ(solved.count(k), 0u) << k;
    }
    solves_inside += solved.count(k) != 0 ? 1 : 0;
  }
  EXPECT_LE(solves_inside, 7);
  int braked = 0;
  for (const TickSample& s : r.samples) {
    const long k = std::lround(s.time_s * 10);
    if (k >= 80 && k < 100 && (k - 80) % 3 != 0) {
      EXPECT_EQ(s.command, RobotInput::Zero()) << s.time_s;
      ++braked;
    }
  }
  EXPECT_EQ(braked, 13);
  // Before and after (the last late tick, 9.8 s, sets the next to 10.1 s),
  // the MPC solves again.
  EXPECT_EQ(solved.count(79) + solved.count(100) + solved.count(101), 2u);
}

TEST(FaultsInTheLoop, SameFaultsSameRun) {
  MissionOptions o;
  o.faults = {fault("sensor_dropout@6:1"), fault("person_jump@9:1.5")};
  o.record_samples = false;
  auto stripped = [&] {
    nlohmann::json j = run_json(run_mission(short_kitchen(), o));
    j.erase("mpc_solves");
    j["summary"].erase("wall_time_s");
    j["summary"].erase("cpu_time_s");
    j["summary"].erase("realtime_factor");
    // Clock figures (every *_us key) differ from run to run.
    std::vector<std::string> clock;
    for (const auto& [k, v] : j["summary"].items()) {
      if (k.size() > 3 && k.compare(k.size() - 3, 3, "_us") == 0) clock.push_back(k);
    }
    for (const std::string& k : clock) j["summary"].erase(k);
    for (auto& p : j["plans"]) p.erase("wall_time_s");
    return j.dump();
  };
  EXPECT_EQ(stripped(), stripped());
}

}  // namespace
}  // namespace strata
