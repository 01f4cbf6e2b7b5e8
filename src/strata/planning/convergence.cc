#include "strata/planning/convergence.h"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <vector>

namespace strata {

int convergence_episode(double initial_greedy_return, std::span<const EpisodeStats> episodes,
                        int window, double tolerance) {
  const int n = static_cast<int>(episodes.size());
  auto g = [&](int e) { return e == 0 ? initial_greedy_return : episodes[e - 1].greedy_return; };
  const double final_g = g(n);
  if (!std::isfinite(final_g)) return -1;
  const double band = tolerance * std::max(std::abs(final_g), 1.0);
  const int w = std::max(window, 1);
  // Moving means m_e over g_{max(0, e-w+1)} .. g_e.
  std::vector<double> mean(n + 1);
  double sum = 0.0;
  for (int e = 0; e <= n; ++e) {
    sum += g(e);
    if (e >= w) sum -= g(e - w);
    mean[e] = sum / std::min(e + 1, w);
  }
  int e = n + 1;
  while (e > 0 && std::isfinite(mean[e - 1]) && std::abs(mean[e - 1] - final_g) <= band) --e;
  if (e > n) return -1;
  if (e == 0) return 0;
  return n - e >= window ? e : -1;
}

int episodes_to_optimum(double initial_greedy_return, std::span<const EpisodeStats> episodes,
                        double optimal, int window, double tolerance) {
  if (!std::isfinite(optimal)) return -1;
  const int n = static_cast<int>(episodes.size());
  const int w = std::max(window, 1);
  const double band = tolerance * std::max(std::abs(optimal), 1.0);
  int run = 0;  // consecutive episodes within the band, ending at e
  for (int e = 0; e <= n; ++e) {
    const double g = e == 0 ? initial_greedy_return : episodes[e - 1].greedy_return;
    run = std::isfinite(g) && std::abs(g - optimal) <= band ? run + 1 : 0;
    if (run >= w) return e - w + 1;
  }
  return -1;
}

int explore_converge_episode(std::span<const EpisodeStats> episodes, double optimal, int window,
                             double factor) {
  if (!std::isfinite(optimal)) return -1;
  const int w = std::max(window, 1);
  double sum = 0.0;
  for (int r = 1; r <= static_cast<int>(episodes.size()); ++r) {
    sum += episodes[r - 1].total_reward;
    if (r > w) sum -= episodes[r - 1 - w].total_reward;
    if (r >= w && sum / w >= factor * optimal - 1e-9 * std::abs(optimal)) return r;
  }
  return -1;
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
