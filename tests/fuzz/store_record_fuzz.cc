// The experience store's records: a knowledge-base situation, and a Q-table
// blob read back through the store.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "strata/knowledge/experience_store.h"
#include "strata/knowledge/knowledge_store.h"
#include "strata/planning/q_experience.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  strata::Situation s;
  if (strata::decode_situation(std::span<const std::uint8_t>(data, size), s)) {
    // What decodes must encode back to the same record.
    const auto again = strata::encode_situation(s);
    if (again.size() != size || !std::equal(again.begin(), again.end(), data)) __builtin_trap();
  }
  static strata::ExperienceStore store(":memory:");
  store.put_blob(strata::kQTableKind, "fuzz", std::vector<std::uint8_t>(data, data + size));
  const int states = size >= 8 ? static_cast<int>(data[4] | (data[5] << 8)) : 1;
  const int actions = size >= 12 ? static_cast<int>(data[8]) : 1;
  if (const auto q = strata::load_q_table(store, "fuzz", states, actions)) {
    if (q->size() != static_cast<std::size_t>(states) * actions) __builtin_trap();
    for (const double v : *q) {
      // A poisoned table must be refused (−∞ marks a refused action).
      if (std::isnan(v) || v == std::numeric_limits<double>::infinity()) __builtin_trap();
    }
  }
  return 0;
}
