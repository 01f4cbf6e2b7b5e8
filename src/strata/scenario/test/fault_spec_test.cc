// Fault descriptions (issue 16): the compact form KIND@T[:A[:B]] shared by
// `run --fault` and a scenario's `faults:`, the YAML form, and their errors.

#include "strata/scenario/fault_spec.h"

#include <gtest/gtest.h>

#include <string>

#include "strata/scenario/scenario.h"
#include "strata/scenario/yaml_field.h"

namespace strata {
namespace {

FaultSpec parse_ok(const std::string& text) {
  std::string error;
  const std::optional<FaultSpec> f = parse_fault_text(text, error);
  EXPECT_TRUE(f.has_value()) << text << ": " << error;
  return f.value_or(FaultSpec{});
}

std::string parse_error(const std::string& text) {
  std::string error;
  EXPECT_FALSE(parse_fault_text(text, error).has_value()) << text;
  return error;
}

TEST(FaultSpec, CompactFormWithTheIssuesExamplesAndDefaults) {
  const FaultSpec d = parse_ok("sensor_dropout@20:3");
  EXPECT_EQ(d.kind, FaultKind::kSensorDropout);
  EXPECT_DOUBLE_EQ(d.at_s, 20.0);
  EXPECT_DOUBLE_EQ(d.duration_s, 3.0);
  const FaultSpec j = parse_ok("person_jump@60:2");
  EXPECT_EQ(j.kind, FaultKind::kPersonJump);
  EXPECT_DOUBLE_EQ(j.offset_m, 2.0);
  EXPECT_DOUBLE_EQ(j.duration_s, 0.0);
  const FaultSpec n = parse_ok("nan_measurement@40");
  EXPECT_EQ(n.kind, FaultKind::kNanMeasurement);
  EXPECT_DOUBLE_EQ(n.at_s, 40.0);
  const FaultSpec s = parse_ok("slow_tick@50:2:3");
  EXPECT_EQ(s.kind, FaultKind::kSlowTick);
  EXPECT_DOUBLE_EQ(s.duration_s, 2.0);
  EXPECT_DOUBLE_EQ(s.factor, 3.0);
  const FaultSpec t = parse_ok("solver_timeout@12.5");
  EXPECT_EQ(t.kind, FaultKind::kSolverTimeout);
  EXPECT_DOUBLE_EQ(t.duration_s, 2.0);  // the default
  EXPECT_DOUBLE_EQ(parse_ok("slow_tick@1:4").factor, 3.0);
  EXPECT_DOUBLE_EQ(parse_ok("sensor_dropout@1").duration_s, 3.0);
  EXPECT_DOUBLE_EQ(parse_ok("person_jump@1").offset_m, 2.0);
}

TEST(FaultSpec, TextRoundTrips) {
  for (const char* text : {"sensor_dropout@20:3", "person_jump@60.5:0.75", "nan_measurement@40",
                           "solver_timeout@0:1.5", "slow_tick@50:2:2.5"}) {
    EXPECT_EQ(parse_ok(text).text(), text);
  }
  EXPECT_EQ(parse_ok("slow_tick@5").text(), "slow_tick@5:2:3");
  EXPECT_EQ(fault_kind_names().size(), 5u);
}

TEST(FaultSpec, CompactFormErrorsSayWhatIsWrong) {
  EXPECT_EQ(parse_error("sensor_dropout"),
            "expected KIND@T[:A[:B]] (e.g. sensor_dropout@20:3), got 'sensor_dropout'");
  EXPECT_EQ(parse_error("sensor_dropuot@20:3"),
            "unknown fault kind 'sensor_dropuot' (did you mean 'sensor_dropout'?) (one of: "
            "sensor_dropout, person_jump, nan_measurement, solver_timeout, slow_tick)");
  EXPECT_EQ(parse_error("nan_measurement@4:1"),
            "nan_measurement takes no argument after T (got 2 numbers after '@' in "
            "'nan_measurement@4:1')");
  EXPECT_EQ(parse_error("person_jump@4:1:2"),
            "person_jump takes at most T:offset_m (got 3 numbers after '@' in "
            "'person_jump@4:1:2')");
  EXPECT_EQ(parse_error("slow_tick@1:2:3:4"),
            "slow_tick takes at most T:duration_s:factor (got 4 numbers after '@' in "
            "'slow_tick@1:2:3:4')");
  EXPECT_EQ(parse_error("sensor_dropout@-1:3"),
            "T must be a number of seconds in [0, 86400], got '-1'");
  EXPECT_EQ(parse_error("sensor_dropout@nan:3"),
            "T must be a number of seconds in [0, 86400], got 'nan'");
  EXPECT_EQ(parse_error("sensor_dropout@20:"),
            "sensor_dropout: duration_s must be a number in (0, 3600], got ''");
  EXPECT_EQ(parse_error("sensor_dropout@20:0"),
            "sensor_dropout: duration_s must be a number in (0, 3600], got '0'");
  EXPECT_EQ(parse_error("slow_tick@20:2:1"),
            "slow_tick: factor must be a number in (1, 100], got '1'");
  EXPECT_EQ(parse_error("person_jump@20:2m"),
            "person_jump: offset_m must be a number in (0, 100], got '2m'");
  EXPECT_EQ(parse_error("person_jump@ 20"),
            "T must be a number of seconds in [0, 86400], got ' 20'");
}

FaultSpec read_yaml(const std::string& text) {
  const YamlField root(parse_yaml_document(text, "f.yaml"), "f.yaml");
  return read_fault(root);
}

std::string yaml_error(const std::string& text) {
  try {
    read_yaml(text);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for " << text;
  return "";
}

TEST(FaultSpec, YamlMapAndStringForms) {
  const FaultSpec d = read_yaml("{kind: sensor_dropout, at_s: 20, duration_s: 3}");
  EXPECT_EQ(d.text(), "sensor_dropout@20:3");
  EXPECT_EQ(read_yaml("{kind: slow_tick, at_s: 5, factor: 4}").text(), "slow_tick@5:2:4");
  EXPECT_EQ(read_yaml("{kind: person_jump, at_s: 1, offset_m: 0.5}").text(), "person_jump@1:0.5");
  EXPECT_EQ(read_yaml("nan_measurement@40").text(), "nan_measurement@40");
}

TEST(FaultSpec, YamlErrorsNameTheLineColumnAndField) {
  EXPECT_EQ(yaml_error("{kind: sensor_dropout, at_s: 20, duration_s: 0}"),
            "f.yaml:1:46: duration_s: must be in (0, 3600], got 0");
  EXPECT_EQ(yaml_error("{kind: nan_measurement, at_s: 20, duration_s: 2}"),
            "f.yaml:1:35: duration_s: not used by a nan_measurement fault");
  EXPECT_EQ(yaml_error("{kind: jump, at_s: 20}"),
            "f.yaml:1:8: kind: unknown fault kind 'jump' (one of: sensor_dropout, person_jump, "
            "nan_measurement, solver_timeout, slow_tick)");
  EXPECT_EQ(yaml_error("{kind: person_jump}"), "f.yaml:1:1: at_s: required key is missing");
  EXPECT_EQ(yaml_error("{kind: person_jump, at_ss: 3}"),
            "f.yaml:1:21: at_ss: unknown key (did you mean 'at_s'?)");
  // The document root is named `scenario` in messages.
  EXPECT_EQ(yaml_error("slow_tick@1:2:0.5"),
            "f.yaml:1:1: scenario: slow_tick: factor must be a number in (1, 100], got '0.5'");
}

TEST(FaultSpec, AScenarioReadsItsFaultsList) {
  std::string text(builtin_kitchen_yaml());
  text += "faults:\n  - {kind: sensor_dropout, at_s: 20, duration_s: 3}\n  - person_jump@60:2\n";
  const Scenario sc = load_scenario_text(text, "kitchen_faults.yaml");
  ASSERT_EQ(sc.faults.size(), 2u);
  EXPECT_EQ(sc.faults[0].text(), "sensor_dropout@20:3");
  EXPECT_EQ(sc.faults[1].text(), "person_jump@60:2");
  EXPECT_TRUE(builtin_kitchen().faults.empty());
}

}  // namespace
}  // namespace strata
