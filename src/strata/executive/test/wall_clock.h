#pragma once
// What differs between two runs of the same mission: the wall clock.

#include <nlohmann/json.hpp>
#include <string>

namespace strata::test {

// Removes clock fields (named *_us, wall_time_s or cpu_time_s, and the real-time factor).
inline void strip_wall_times(nlohmann::json& j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      const std::string& k = it.key();
      if (k == "wall_time_s" || k == "cpu_time_s" || k == "realtime_factor" ||
          (k.size() > 3 && k.compare(k.size() - 3, 3, "_us") == 0)) {
        it = j.erase(it);
      } else {
        strip_wall_times(*it);
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& e : j) strip_wall_times(e);
  }
}

}  // namespace strata::test
