#include "strata/planning/mdp_file.h"

#include <gtest/gtest.h>

#include "strata/core/error.h"

namespace strata {
namespace {

constexpr const char* kGood = R"(states: [a, b, c]
actions: [go, stay]
start: a
goals: [c]
transitions:
  - {from: a, action: go, to: b, p: 0.5, reward: -1}
  - {from: a, action: go, to: c, p: 0.5, reward: -2}
  - {from: b, action: go, to: c, p: 1.0, reward: -1}
  - {from: b, action: stay, to: b, p: 1, reward: 0}
)";

std::string error_of(const std::string& text, const std::string& source = "m.yaml") {
  try {
    load_mdp_text(text, source);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(MdpFile, LoadsYaml) {
  const TransitionSystem ts = load_mdp_text(kGood, "m.yaml");
  EXPECT_EQ(ts.num_states(), 3);
  EXPECT_EQ(ts.num_actions(), 2);
  EXPECT_EQ(ts.state_name(ts.start()), "a");
  EXPECT_TRUE(ts.is_goal(2));
  EXPECT_FALSE(ts.available(0, 1));
  ASSERT_EQ(ts.successors(0, 0).size(), 2u);
  EXPECT_DOUBLE_EQ(ts.successors(0, 0)[1].reward, -2.0);
}

TEST(MdpFile, LoadsJson) {
  const TransitionSystem ts = load_mdp_text(
      R"({"states": ["x", "y"], "actions": ["a"], "start": "x", "goals": ["y"],
          "transitions": [{"from": "x", "action": "a", "to": "y", "p": 1.0, "reward": -1}]})",
      "m.json");
  EXPECT_EQ(ts.num_states(), 2);
  EXPECT_TRUE(ts.available(0, 0));
}

// A two-state MDP as JSON, with the probability of its one transition as given.
std::string json_mdp(const std::string& p) {
  return R"({"states": ["s0", "s1"], "actions": ["go"], "start": "s0", "goals": ["s1"],)"
         "\n"
         R"( "transitions": [{"from": "s0", "action": "go", "to": "s1", "p": )" +
         p + R"(, "reward": -1}]})";
}

// A .json file is strict JSON: the YAML parser that reads it (for the
// positions) would also take a trailing comma or text after the document.
TEST(MdpFile, JsonFileMustBeStrictJson) {
  const std::string good = json_mdp("1.0");
  EXPECT_EQ(load_mdp_text(good, "m.json").num_states(), 2);
  std::string trailing_comma = good;
  trailing_comma.insert(trailing_comma.rfind(']'), ",");
  const std::string comma_error = error_of(trailing_comma, "m.json");
  EXPECT_EQ(comma_error.rfind("m.json:2:85: invalid JSON: syntax error", 0), 0u) << comma_error;
  const std::string trailing_error = error_of(good + " trailing", "m.json");
  EXPECT_EQ(trailing_error.rfind("m.json:2:89: invalid JSON: ", 0), 0u) << trailing_error;
  // The same text is YAML: as a .yaml file it loads.
  EXPECT_EQ(load_mdp_text(trailing_comma, "m.yaml").num_states(), 2);
}

TEST(MdpFile, AJsonNumberTooLargeForADoubleIsReportedAtItsField) {
  EXPECT_EQ(error_of(json_mdp("1e999"), "m.JSON"),
            "m.JSON:2:66: transitions[0].p: expected a number, got '1e999'");
}

TEST(MdpFile, ADeviceIsNotReadAsAFile) {
  try {
    load_mdp_file("/dev/zero");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/dev/zero: cannot open the MDP file: not a regular file");
  }
}

TEST(MdpFile, ReportsEveryProblemWithFileLineAndColumn) {
  std::string bad = kGood;
  bad.replace(bad.find("p: 0.5, reward: -2"), 6, "p: 0.4");
  EXPECT_EQ(error_of(bad),
            "m.yaml:6:5: transitions[0].p: probabilities of (a, go) sum to 0.9, not 1");
  EXPECT_EQ(error_of(std::string(kGood) + "  - {from: a, action: fly, to: b, p: 1, reward: 0}\n"),
            "m.yaml:10:23: transitions[4].action: unknown action 'fly'");
  EXPECT_EQ(error_of(std::string(kGood) + "  - {from: b, action: go, to: c, p: 1.0, reward: -1}\n"),
            "m.yaml:10:5: transitions[4]: duplicate entry for (b, go, c)");
  EXPECT_EQ(error_of("states: [a, a]\nactions: [x]\nstart: a\ngoals: []\ntransitions: []\n"),
            "m.yaml:1:13: states[1]: duplicate name 'a'");
  EXPECT_EQ(error_of("states: [a]\nactions: [x]\ngoals: []\ntransitions: []\n"),
            "m.yaml:1:1: start: missing key");
  EXPECT_EQ(error_of("states: [a]\nactions: [x]\nstart: z\ngoals: []\ntransitions: []\n"),
            "m.yaml:3:8: start: unknown state 'z'");
  EXPECT_EQ(error_of("states: [a]\nactions: [x]\nstart: a\ngoals: []\ntransitions:\n"
                     "  - {from: a, action: x, to: a, p: high, reward: 0}\n"),
            "m.yaml:6:36: transitions[0].p: expected a number, got 'high'");
  EXPECT_EQ(error_of("states: [a]\nactions: [x]\nstart: a\ngoals: []\ntransitions:\n"
                     "  - {from: a, action: x, to: a, p: 1}\n"),
            "m.yaml:6:5: transitions[0].reward: missing key");
  EXPECT_EQ(
      error_of("states: [a]\nactions: [x]\nstart: a\ngoals: []\ntransitions: []\nrewards: 1\n"),
      "m.yaml:6:1: rewards: unknown key (expected one of: states, actions, start, goals, "
      "forbidden, transitions)");
  EXPECT_EQ(error_of("states: a\n"), "m.yaml:1:9: states: expected a list of names");
  EXPECT_NE(error_of("states: [a\n").find("m.yaml:"), std::string::npos);
}

TEST(MdpFile, MissingFileIsAnInputError) {
  EXPECT_THROW(load_mdp_file("/nonexistent/strata.yaml"), InputError);
}

}  // namespace
}  // namespace strata
