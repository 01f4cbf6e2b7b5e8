#include "strata/planning/convergence.h"

#include <algorithm>
#include <cmath>
#include <ostream>

namespace strata {

int convergence_episode(double initial_greedy_return, std::span<const EpisodeStats> episodes,
                        int window, double tolerance) {
  const int n = static_cast<int>(episodes.size());
  auto g = [&](int e) { return e == 0 ? initial_greedy_return : episodes[e - 1].greedy_return; };
  const double final_g = g(n);
  if (!std::isfinite(final_g)) return -1;
  const double band = tolerance * std::max(std::abs(final_g), 1.0);
  int e = n;
  while (e > 0) {
    const double prev = g(e - 1);
    if (!std::isfinite(prev) || std::abs(prev - final_g) > band) break;
    --e;
  }
  if (e == 0) return 0;
  return n - e >= window ? e : -1;
}

void write_learning_curve_csv(std::ostream& out, std::span<const EpisodeStats> episodes) {
  out << "episode,return,steps,reached_goal,epsilon,greedy_return\n";
  int i = 1;
  for (const EpisodeStats& st : episodes) {
    out << i++ << ',' << st.total_reward << ',' << st.steps << ',' << (st.reached_goal ? 1 : 0)
        << ',' << st.epsilon << ',';
    if (std::isfinite(st.greedy_return)) out << st.greedy_return;
    out << '\n';
  }
}

}  // namespace strata
