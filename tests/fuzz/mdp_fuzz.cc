// Finite-MDP files, YAML and JSON. The first byte picks the format (even:
// YAML, odd: JSON); the rest is the text.

#include <cstddef>
#include <cstdint>
#include <string>

#include "strata/core/error.h"
#include "strata/planning/mdp_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string name = (data[0] % 2 == 0) ? "fuzz.yaml" : "fuzz.json";
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const strata::TransitionSystem system = strata::load_mdp_text(text, name);
    (void)system.num_states();
  } catch (const strata::InputError&) {
  }
  return 0;
}
