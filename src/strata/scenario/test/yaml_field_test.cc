#include "strata/scenario/yaml_field.h"

#include <gtest/gtest.h>

#include <string>

#include "strata/core/params.h"

namespace strata {
namespace {

std::string error_of(auto&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

YamlField doc(const std::string& text) {
  return YamlField(parse_yaml_document(text, "t.yaml"), "t.yaml");
}

TEST(EditDistance, CountsEdits) {
  EXPECT_EQ(edit_distance("radius", "radius"), 0u);
  EXPECT_EQ(edit_distance("radiu", "radius"), 1u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(closest_match("slow_radious", {"radius", "slow_radius", "speed"}), "slow_radius");
  EXPECT_EQ(closest_match("xyz", {"radius", "speed"}), "");
}

TEST(YamlField, NumbersAreStrict) {
  const YamlField root = doc("a: 1.5\nb: .nan\nc: '2'\nd: [1, 2]\ne: -.inf\nf: 3x\ng: 7\nh:\n");
  EXPECT_DOUBLE_EQ(root["a"].as_double(), 1.5);
  EXPECT_EQ(error_of([&] { root["b"].as_double(); }),
            "t.yaml:2:4: b: must be a finite number, got '.nan'");
  EXPECT_EQ(error_of([&] { root["c"].as_double(); }),
            "t.yaml:3:4: c: expected a number, got the string \"2\"");
  EXPECT_EQ(error_of([&] { root["d"].as_double(); }),
            "t.yaml:4:4: d: expected a number, got a list");
  EXPECT_EQ(error_of([&] { root["e"].as_double(); }),
            "t.yaml:5:4: e: must be a finite number, got '-.inf'");
  EXPECT_EQ(error_of([&] { root["f"].as_double(); }), "t.yaml:6:4: f: expected a number, got '3x'");
  EXPECT_EQ(error_of([&] { root["a"].as_int(); }), "t.yaml:1:4: a: expected an integer, got '1.5'");
  EXPECT_EQ(root["g"].as_int({.min = 0, .max = 10}), 7);
  EXPECT_EQ(error_of([&] { root["g"].as_int({.min = 0, .max = 5}); }),
            "t.yaml:7:4: g: must be in [0, 5], got 7");
  EXPECT_FALSE(root["h"].present());
  EXPECT_FALSE(root["zzz"].present());
  EXPECT_EQ(error_of([&] { root.required("zzz"); }), "t.yaml:1:1: zzz: required key is missing");
}

TEST(YamlField, KeysAreCheckedWithSuggestions) {
  const YamlField root = doc("robot:\n  radius: 1\n  radiu: 2\n");
  EXPECT_EQ(error_of([&] {
              root["robot"].check_keys({"radius", "speed"});
            }),
            "t.yaml:3:3: robot.radiu: unknown key (did you mean 'radius'?)");
  const YamlField dup = doc("a: 1\nb: 2\na: 3\n");
  EXPECT_EQ(error_of([&] { dup.check_keys({"a", "b"}); }), "t.yaml:3:1: a: duplicate key");
}

TEST(YamlField, SequencesNameTheirElements) {
  const YamlField root = doc("persons:\n  - route: [[1, 2], [3, oops]]\n");
  const YamlField route = root["persons"].at(0)["route"];
  EXPECT_EQ(route.at(0).as_vec2(), Vec2(1, 2));
  EXPECT_EQ(error_of([&] { route.at(1).as_vec2(); }),
            "t.yaml:2:25: persons[0].route[1][1]: expected a number, got 'oops'");
}

TEST(YamlField, AKeptBlockIsReadUnderItsOwnPath) {
  const YAML::Node block =
      parse_yaml_document("x: 1\nadaptation:\n  modes: 3\n", "k.yaml")["adaptation"];
  const YamlField f(block, "k.yaml", "adaptation");
  EXPECT_EQ(error_of([&] { f.check_keys({"mode"}); }),
            "k.yaml:3:3: adaptation.modes: unknown key (did you mean 'mode'?)");
}

TEST(YamlField, SyntaxErrorsHaveAPosition) {
  EXPECT_EQ(error_of([] { parse_yaml_document("a: [1, 2\n", "s.yaml"); }).rfind("s.yaml:", 0), 0u);
}

struct Inner {
  double gain = 1.0;
  void visit_params(ParamVisitor& v) { v.field("gain", gain, "a gain", {.min = 0.0, .max = 10.0}); }
};

struct Config {
  double dt_s = 0.1;
  int horizon = 10;
  bool enabled = true;
  std::string solver = "native";
  Inner inner;
  void visit_params(ParamVisitor& v) {
    v.field("dt_s", dt_s, "step", {.min = 1e-4, .max = 10.0});
    v.field("horizon", horizon, "steps", {.min = 1, .max = 500});
    v.field("enabled", enabled, "switch");
    v.choice("solver", solver, "solver", {"native", "mppi", "ipopt"});
    v.block("inner", inner, "nested");
  }
};

TEST(YamlParamReader, ReadsChecksAndKeepsDefaults) {
  Config c;
  read_params(doc("control:\n  horizon: 20\n  solver: mppi\n  inner: {gain: 2.5}\n")["control"], c);
  EXPECT_EQ(c.horizon, 20);
  EXPECT_EQ(c.solver, "mppi");
  EXPECT_DOUBLE_EQ(c.inner.gain, 2.5);
  EXPECT_DOUBLE_EQ(c.dt_s, 0.1);
  EXPECT_TRUE(c.enabled);
  const auto err = [](const std::string& text) {
    Config cfg;
    return error_of([&] { read_params(doc(text)["control"], cfg); });
  };
  EXPECT_EQ(err("control:\n  horizn: 3\n"),
            "t.yaml:2:3: control.horizn: unknown key (did you mean 'horizon'?)");
  EXPECT_EQ(err("control:\n  dt_s: -1\n"),
            "t.yaml:2:9: control.dt_s: must be in [0.0001, 10], got -1");
  EXPECT_EQ(err("control:\n  enabled: yes\n"),
            "t.yaml:2:12: control.enabled: expected true or false, got 'yes'");
  EXPECT_EQ(err("control:\n  solver: ipop\n"),
            "t.yaml:2:11: control.solver: unknown choice 'ipop' (did you mean 'ipopt'?)");
  EXPECT_EQ(err("control:\n  inner: {gain: 11}\n"),
            "t.yaml:2:17: control.inner.gain: must be in [0, 10], got 11");
  EXPECT_EQ(err("control:\n  inner: {gan: 1}\n"),
            "t.yaml:2:11: control.inner.gan: unknown key (did you mean 'gain'?)");
  EXPECT_EQ(err("control: 5\n"), "t.yaml:1:10: control: expected a map, got '5'");
}

}  // namespace
}  // namespace strata
