// Scenario text → validated scenario, then `--set` overrides. Input: lines
// "#set key=value" (any number, first), then the YAML text.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "strata/core/error.h"
#include "strata/executive/executive_config.h"
#include "strata/executive/settings.h"
#include "strata/scenario/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> settings;
  while (text.rfind("#set ", 0) == 0) {
    const std::size_t end = text.find('\n');
    settings.push_back(text.substr(5, end == std::string::npos ? std::string::npos : end - 5));
    text = end == std::string::npos ? std::string() : text.substr(end + 1);
  }
  try {
    // A relative map_yaml resolves against a folder that does not exist, so
    // the fuzzer cannot make the loader read this machine's files.
    strata::Scenario scenario = strata::load_scenario_text(text, "/nonexistent/fuzz.yaml");
    strata::ExecutiveConfig executive;
    for (const std::string& s : settings) strata::apply_setting(s, scenario, executive);
    (void)strata::scenario_summary(scenario);
  } catch (const strata::InputError&) {
    // The one acceptable outcome of bad input.
  }
  return 0;
}
