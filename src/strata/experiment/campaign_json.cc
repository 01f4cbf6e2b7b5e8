#include "strata/experiment/campaign_json.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>

#include "strata/core/error.h"
#include "strata/experiment/json_number.h"

namespace strata {
namespace {

double campaign_rate(std::int64_t count, std::size_t n) {
  return n > 0 ? static_cast<double>(count) / static_cast<double>(n) : 0.0;
}

// The keys every block and the totals have, in this order; the top level
// repeats them (the first round's campaign keys are among them).
void put_campaign_keys(nlohmann::json& out, const nlohmann::json& agg) {
  for (auto it = agg.begin(); it != agg.end(); ++it) out[it.key()] = it.value();
}

}  // namespace

nlohmann::json mission_row(std::uint64_t seed, const MissionSummary& s) {
  const bool blameless = s.deliveries_done == s.deliveries_total && s.collisions_static == 0 &&
                         s.collisions_person_moving == 0;
  nlohmann::json row = {{"seed", seed},
                        {"success", s.success},
                        {"blameless", blameless},
                        {"timeout", s.timeout},
                        {"deliveries_done", s.deliveries_done},
                        {"deliveries_total", s.deliveries_total},
                        {"collisions", s.collisions_person + s.collisions_static},
                        {"collisions_static", s.collisions_static},
                        {"collisions_robot_moving", s.collisions_person_moving},
                        {"contacts_robot_on_person", s.contacts_robot_on_person},
                        {"contacts_person_on_robot", s.contacts_person_on_robot},
                        {"min_clearance_m", number_or_null(s.min_person_clearance_m)},
                        {"sim_time_s", s.sim_time_s},
                        {"time_to_complete_s", number_or_null(s.time_to_complete_s)},
                        {"path_length_m", s.distance_m},
                        {"intimate_intrusion_s", s.intimate_intrusion_s},
                        {"personal_intrusion_s", s.personal_intrusion_s},
                        {"freezing_s", s.freezing_s},
                        {"freezing_fraction", s.freezing_fraction},
                        {"stalled_s", s.stalled_s},
                        {"stalled_fraction", s.stalled_fraction},
                        {"robot_accel_limit", number_or_null(s.robot_accel_limit_m_s2)},
                        {"robot_turn_accel_limit", number_or_null(s.robot_turn_accel_limit_rad_s2)},
                        {"replans", s.replans},
                        {"infeasible_solves", s.infeasible_solves},
                        {"braking_ticks", s.braking_ticks},
                        {"braking_ics_entered", s.braking_ics_entered},
                        {"kb_hits", s.kb_hits},
                        {"kb_lookups", s.kb_lookups},
                        {"planning_episodes", s.planning_episodes}};
  if (!s.faults.empty()) row["faults"] = s.faults;
  return row;
}

// The missions with injected faults (rows with "faults"), by the kind of
// their first fault: missions, successes, timeouts and contacts.
nlohmann::json faults_summary(const nlohmann::json& rows) {
  nlohmann::json by_kind = nlohmann::json::object();
  std::int64_t missions = 0, successes = 0, contacts = 0;
  for (const nlohmann::json& r : rows) {
    if (!r.contains("faults") || r.at("faults").empty()) continue;
    const std::string text = r.at("faults").at(0).get<std::string>();
    nlohmann::json& k = by_kind[text.substr(0, text.find('@'))];
    if (k.is_null()) k = {{"missions", 0}, {"successes", 0}, {"timeouts", 0}, {"contacts", 0}};
    const bool ok = r.at("success").get<bool>();
    const std::int64_t c = r.at("contacts_robot_on_person").get<std::int64_t>() +
                           r.at("contacts_person_on_robot").get<std::int64_t>();
    k["missions"] = k["missions"].get<std::int64_t>() + 1;
    k["successes"] = k["successes"].get<std::int64_t>() + (ok ? 1 : 0);
    k["timeouts"] = k["timeouts"].get<std::int64_t>() + (r.at("timeout").get<bool>() ? 1 : 0);
    k["contacts"] = k["contacts"].get<std::int64_t>() + c;
    ++missions;
    successes += ok ? 1 : 0;
    contacts += c;
  }
  for (auto it = by_kind.begin(); it != by_kind.end(); ++it) {
    nlohmann::json& k = it.value();
    k["success_rate"] = campaign_rate(k["successes"].get<std::int64_t>(),
                                      static_cast<std::size_t>(k["missions"].get<std::int64_t>()));
  }
  return {{"missions", missions},
          {"successes", successes},
          {"success_rate", campaign_rate(successes, static_cast<std::size_t>(missions))},
          {"contacts", contacts},
          {"by_kind", by_kind}};
}

nlohmann::json aggregate_rows(const nlohmann::json& rows) {
  const std::size_t n = rows.size();
  std::int64_t successes = 0, blameless = 0, timeouts = 0, collisions = 0, moving = 0;
  std::int64_t robot_on = 0, person_on = 0, statics = 0, replans = 0, infeasible = 0;
  std::int64_t braking = 0, ics = 0;
  double mission_time = 0.0, path = 0.0, intimate = 0.0, personal = 0.0, freezing = 0.0;
  double stalled = 0.0;
  double complete_sum = 0.0;
  std::int64_t completed = 0;
  double min_clearance = std::numeric_limits<double>::infinity();
  std::vector<double> clearances;
  for (const nlohmann::json& r : rows) {
    successes += r.at("success").get<bool>() ? 1 : 0;
    blameless += r.at("blameless").get<bool>() ? 1 : 0;
    timeouts += r.at("timeout").get<bool>() ? 1 : 0;
    collisions += r.at("collisions").get<std::int64_t>();
    statics += r.at("collisions_static").get<std::int64_t>();
    moving += r.at("collisions_robot_moving").get<std::int64_t>();
    robot_on += r.at("contacts_robot_on_person").get<std::int64_t>();
    person_on += r.at("contacts_person_on_robot").get<std::int64_t>();
    replans += r.at("replans").get<std::int64_t>();
    infeasible += r.at("infeasible_solves").get<std::int64_t>();
    // Rows merged from an older campaign's shards may lack the braking counts.
    braking += r.value("braking_ticks", std::int64_t{0});
    ics += r.value("braking_ics_entered", std::int64_t{0});
    mission_time += r.at("sim_time_s").get<double>();
    path += r.at("path_length_m").get<double>();
    intimate += r.at("intimate_intrusion_s").get<double>();
    personal += r.at("personal_intrusion_s").get<double>();
    freezing += r.at("freezing_s").get<double>();
    // Rows merged from an older campaign's shards may lack it.
    stalled += r.value("stalled_s", 0.0);
    if (!r.at("time_to_complete_s").is_null()) {
      complete_sum += r.at("time_to_complete_s").get<double>();
      ++completed;
    }
    const nlohmann::json& c = r.at("min_clearance_m");
    const double clearance =
        c.is_null() ? std::numeric_limits<double>::infinity() : c.get<double>();
    min_clearance = std::min(min_clearance, clearance);
    clearances.push_back(clearance);
  }
  std::sort(clearances.begin(), clearances.end());
  const double p5 = clearances.empty() ? 0.0
                                       : clearances[static_cast<std::size_t>(std::floor(
                                             0.05 * static_cast<double>(clearances.size() - 1)))];
  nlohmann::json j;
  j["episodes"] = n;
  j["success_rate"] = campaign_rate(successes, n);
  // Every delivery done without a contact the robot is to blame for (a
  // static obstacle, or a person while the robot moved faster than 0.05 m/s).
  j["blameless_success_rate"] = campaign_rate(blameless, n);
  j["timeouts"] = timeouts;
  j["collisions"] = collisions;
  j["collisions_static"] = statics;
  j["collisions_robot_moving"] = moving;
  j["contacts_robot_on_person"] = robot_on;
  j["contacts_person_on_robot"] = person_on;
  j["min_clearance_m"] = number_or_null(min_clearance);
  j["p5_clearance_m"] = number_or_null(p5);
  j["mean_mission_time_s"] = n > 0 ? mission_time / static_cast<double>(n) : 0.0;
  j["time_to_complete_s"] = completed > 0
                                ? nlohmann::json(complete_sum / static_cast<double>(completed))
                                : nlohmann::json();
  j["path_length_m"] = path;
  j["intimate_intrusion_s"] = intimate;
  j["personal_intrusion_s"] = personal;
  j["freezing_s"] = freezing;
  j["freezing_fraction"] = mission_time > 0.0 ? freezing / mission_time : 0.0;
  j["stalled_s"] = stalled;
  j["stalled_fraction"] = mission_time > 0.0 ? stalled / mission_time : 0.0;
  j["replans"] = replans;
  j["infeasible_solves"] = infeasible;
  j["braking_ticks"] = braking;
  j["braking_ics_entered"] = ics;
  const bool faulty = std::any_of(rows.begin(), rows.end(),
                                  [](const nlohmann::json& r) { return r.contains("faults"); });
  if (faulty) j["faults"] = faults_summary(rows);
  return j;
}

std::pair<double, double> bootstrap_mean_interval(const std::vector<double>& x, int resamples,
                                                  double level, Rng& rng) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (x.empty() || resamples < 1) return {nan, nan};
  std::vector<double> means(static_cast<std::size_t>(resamples));
  for (double& m : means) {
    double sum = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) sum += x[rng.uniform_index(x.size())];
    m = sum / static_cast<double>(x.size());
  }
  std::sort(means.begin(), means.end());
  // The ⌈q·B⌉-th smallest; the tolerance keeps q·B = 250 (0.025 · 10 000,
  // not exact in binary) from rounding up to the 251st.
  const auto rank = [&](double q) {
    const double r = std::ceil(q * static_cast<double>(resamples) - 1e-9);
    return means[static_cast<std::size_t>(std::clamp(r, 1.0, static_cast<double>(resamples))) - 1];
  };
  return {rank((1.0 - level) / 2.0), rank((1.0 + level) / 2.0)};
}

nlohmann::json learning_block(const nlohmann::json& rows, const nlohmann::json& fresh,
                              std::uint64_t bootstrap_seed) {
  if (fresh.size() != rows.size()) {
    throw std::invalid_argument("learning_block: fresh runs do not pair with the sequence");
  }
  struct Sums {
    double time_s = 0.0;
    std::int64_t contacts = 0, hits = 0, lookups = 0, episodes = 0, successes = 0;
    std::int64_t robot_on = 0, person_on = 0;
    int n = 0;
  };
  const auto contacts = [](const nlohmann::json& r) {
    return r.at("contacts_robot_on_person").get<std::int64_t>() +
           r.at("contacts_person_on_robot").get<std::int64_t>();
  };
  const auto sums = [&](const nlohmann::json& rs, std::size_t from) {
    Sums s;
    for (std::size_t i = from; i < rs.size(); ++i) {
      const nlohmann::json& r = rs[i];
      s.time_s += r.at("sim_time_s").get<double>();
      s.contacts += contacts(r);
      s.robot_on += r.at("contacts_robot_on_person").get<std::int64_t>();
      s.person_on += r.at("contacts_person_on_robot").get<std::int64_t>();
      s.hits += r.at("kb_hits").get<std::int64_t>();
      s.lookups += r.at("kb_lookups").get<std::int64_t>();
      s.episodes += r.at("planning_episodes").get<std::int64_t>();
      s.successes += r.at("success").get<bool>() ? 1 : 0;
      ++s.n;
    }
    return s;
  };
  const std::size_t n = std::min<std::size_t>(10, rows.size());
  const std::size_t from = rows.size() - n;
  const Sums a = sums(rows, from), f = sums(fresh, from);
  const Sums all_a = sums(rows, 0), all_f = sums(fresh, 0);
  const auto mean = [](double v, int k) { return k > 0 ? v / k : 0.0; };
  const auto rate = [](std::int64_t h, std::int64_t l) {
    return l > 0 ? static_cast<double>(h) / static_cast<double>(l) : 0.0;
  };
  nlohmann::json seeds = nlohmann::json::array();
  for (std::size_t i = from; i < rows.size(); ++i) seeds.push_back(rows[i].at("seed"));
  std::vector<double> diff;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].at("seed") != fresh[i].at("seed")) {
      throw std::invalid_argument("learning_block: fresh runs do not pair with the sequence");
    }
    diff.push_back(rows[i].at("sim_time_s").get<double>() -
                   fresh[i].at("sim_time_s").get<double>());
  }
  nlohmann::json fresh_times = nlohmann::json::array();
  for (const nlohmann::json& r : fresh) fresh_times.push_back(r.at("sim_time_s"));
  double diff_sum = 0.0;
  for (double d : diff) diff_sum += d;
  Rng rng(bootstrap_seed);
  const auto [lo, hi] = bootstrap_mean_interval(diff, kBootstrapResamples, 0.95, rng);
  return {
      {"missions", rows.size()},
      {"last10_seeds", seeds},
      {"mean_mission_time_last10_s", mean(a.time_s, a.n)},
      {"mean_mission_time_last10_fresh_s", mean(f.time_s, f.n)},
      {"contacts_last10", a.contacts},
      {"contacts_last10_fresh", f.contacts},
      {"kb_hit_rate_last10", rate(a.hits, a.lookups)},
      {"kb_hit_rate_last10_fresh", rate(f.hits, f.lookups)},
      {"planning_episodes_last10", a.episodes},
      {"planning_episodes_last10_fresh", f.episodes},
      {"paired_time_diff_s", mean(diff_sum, static_cast<int>(diff.size()))},
      {"paired_time_diff_ci95_s", nlohmann::json::array({number_or_null(lo), number_or_null(hi)})},
      {"fresh_sim_time_s", fresh_times},
      {"mean_mission_time_with_s", mean(all_a.time_s, all_a.n)},
      {"mean_mission_time_fresh_s", mean(all_f.time_s, all_f.n)},
      {"success_with", rate(all_a.successes, all_a.n)},
      {"success_fresh", rate(all_f.successes, all_f.n)},
      {"contacts_with", all_a.contacts},
      {"contacts_fresh", all_f.contacts},
      {"contacts_robot_on_person_with", all_a.robot_on},
      {"contacts_robot_on_person_fresh", all_f.robot_on},
      {"contacts_person_on_robot_with", all_a.person_on},
      {"contacts_person_on_robot_fresh", all_f.person_on}};
}

nlohmann::json campaign_json(const std::vector<ScenarioBlock>& blocks, const CampaignMeta& meta) {
  nlohmann::json scenarios = nlohmann::json::array();
  nlohmann::json all_rows = nlohmann::json::array();
  nlohmann::json top_rows = nlohmann::json::array();
  double wall = 0.0;
  for (const ScenarioBlock& b : blocks) {
    nlohmann::json s;
    s["name"] = b.name;
    s["file"] = b.file;
    s["person_model"] = b.person_model;
    s["scenario_seed"] = b.scenario_seed;
    put_campaign_keys(s, aggregate_rows(b.rows));
    // Which base ran: a block's missions share the scenario's robot.
    for (const char* key : {"robot_accel_limit", "robot_turn_accel_limit"}) {
      s[key] = b.rows.empty() ? nlohmann::json() : b.rows.front().value(key, nlohmann::json());
    }
    s["wall_time_s"] = b.wall_time_s;
    s["per_seed"] = b.rows;
    if (!b.learning.is_null()) s["learning"] = b.learning;
    scenarios.push_back(std::move(s));
    wall += b.wall_time_s;
    for (const nlohmann::json& r : b.rows) {
      all_rows.push_back(r);
      nlohmann::json t = r;
      t["scenario"] = b.name;
      top_rows.push_back(std::move(t));
    }
  }
  nlohmann::json totals = aggregate_rows(all_rows);
  totals["wall_time_s"] = wall;
  nlohmann::json j;
  put_campaign_keys(j, totals);
  // The root of every episode's randomisation (`--set seed=N` changes it):
  // an episode is re-run by this and its per_seed seed together. One value
  // only when the campaign has one scenario; each block has its own.
  j["scenario_seed"] =
      blocks.size() == 1 ? nlohmann::json(blocks.front().scenario_seed) : nlohmann::json();
  j["seeds"] = meta.seeds;
  j["first_seed"] = meta.first_seed;
  if (meta.shard) j["shard"] = fmt::format("{}/{}", meta.shard->first, meta.shard->second);
  j["scenarios"] = std::move(scenarios);
  j["totals"] = std::move(totals);
  j["per_seed"] = std::move(top_rows);
  return j;
}

std::pair<int, int> shard_range(int seeds, int index, int count) {
  const auto at = [&](int i) {
    return static_cast<int>(static_cast<std::int64_t>(seeds) * i / count);
  };
  return {at(index - 1), at(index)};
}

nlohmann::json merge_campaigns(const std::vector<nlohmann::json>& shards,
                               const std::vector<std::string>& names) {
  if (shards.empty()) throw InputError({}, "campaign-merge", "no shard files given");
  const auto fail = [&](std::size_t i, const std::string& what) {
    throw InputError({names[i], 0, 0}, "shard", what);
  };
  const auto shard_of = [&](std::size_t i) -> std::pair<int, int> {
    const nlohmann::json& j = shards[i];
    if (!j.is_object() || !j.contains("shard") || !j["shard"].is_string()) {
      fail(i, "not a shard of a campaign (no \"shard\": \"I/N\")");
    }
    int a = 0, b = 0;
    char slash = 0;
    const std::string text = j["shard"].get<std::string>();
    if (std::sscanf(text.c_str(), "%d%c%d", &a, &slash, &b) != 3 || slash != '/' || a < 1 ||
        a > b) {
      fail(i, "bad shard '" + text + "'");
    }
    return {a, b};
  };
  const int count = shard_of(0).second;
  std::map<int, std::size_t> by_index;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const auto [a, b] = shard_of(i);
    if (b != count) fail(i, fmt::format("shard {}/{} of a campaign of {} shards", a, b, count));
    if (by_index.count(a) != 0) fail(i, fmt::format("shard {}/{} given twice", a, b));
    by_index[a] = i;
  }
  if (static_cast<int>(by_index.size()) != count) {
    std::string missing;
    for (int a = 1; a <= count; ++a) {
      if (by_index.count(a) == 0) missing += (missing.empty() ? "" : ", ") + std::to_string(a);
    }
    throw InputError({names[0], 0, 0}, "shard",
                     fmt::format("shards missing of {}: {}", count, missing));
  }
  const nlohmann::json& first = shards[by_index.begin()->second];
  CampaignMeta meta;
  try {
    meta.seeds = first.at("seeds").get<int>();
    meta.first_seed = first.at("first_seed").get<std::uint64_t>();
    std::vector<ScenarioBlock> blocks;
    for (const nlohmann::json& s : first.at("scenarios")) {
      blocks.push_back({.name = s.at("name").get<std::string>(),
                        .file = s.at("file").get<std::string>(),
                        .person_model = s.at("person_model").get<std::string>(),
                        .scenario_seed = s.at("scenario_seed").get<std::uint64_t>(),
                        .rows = nlohmann::json::array(),
                        .wall_time_s = 0.0});
    }
    for (const auto& [index, i] : by_index) {
      const nlohmann::json& j = shards[i];
      if (j.at("seeds") != first.at("seeds") || j.at("first_seed") != first.at("first_seed") ||
          j.at("scenarios").size() != blocks.size()) {
        fail(i, "seeds, first_seed or scenarios differ from the other shards");
      }
      const auto [lo, hi] = shard_range(meta.seeds, index, count);
      for (std::size_t k = 0; k < blocks.size(); ++k) {
        const nlohmann::json& s = j.at("scenarios")[k];
        ScenarioBlock& b = blocks[k];
        if (s.at("name") != b.name || s.at("file") != b.file ||
            s.at("person_model") != b.person_model || s.at("scenario_seed") != b.scenario_seed) {
          fail(i, "scenario " + std::to_string(k + 1) + " differs from the other shards");
        }
        const nlohmann::json& rows = s.at("per_seed");
        if (static_cast<int>(rows.size()) != hi - lo) {
          fail(i, fmt::format("scenario '{}' has {} rows, its shard has {} seeds", b.name,
                              rows.size(), hi - lo));
        }
        for (std::size_t r = 0; r < rows.size(); ++r) {
          const std::uint64_t want = meta.first_seed + static_cast<std::uint64_t>(lo) + r;
          if (rows[r].at("seed").get<std::uint64_t>() != want) {
            fail(i, fmt::format("scenario '{}': row {} is not seed {}", b.name, r + 1, want));
          }
          b.rows.push_back(rows[r]);
        }
        b.wall_time_s += s.at("wall_time_s").get<double>();
      }
    }
    return campaign_json(blocks, meta);
  } catch (const nlohmann::json::exception& e) {
    throw InputError({names[0], 0, 0}, "shard",
                     std::string("malformed campaign JSON: ") + e.what());
  }
}

}  // namespace strata
