// A campaign (campaign.h): the CLI's `strata campaign` and the Python
// module's `strata.campaign` both run it.

#include "strata/experiment/campaign.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tbb/concurrent_queue.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <tuple>

#include "strata/core/error.h"
#include "strata/core/rng.h"
#include "strata/executive/faults.h"
#include "strata/executive/mission.h"
#include "strata/executive/planning_layer.h"
#include "strata/experiment/campaign_json.h"
#include "strata/experiment/experience.h"
#include "strata/experiment/mission_output.h"
#include "strata/hybrid/person_model.h"
#include "strata/knowledge/experience_store.h"
#include "strata/report/campaign_report.h"

namespace strata {
namespace {

// The scenario of one episode: every waypoint moved by up to 0.3 m in each
// axis (kept where the person's disc stays clear of obstacles), the route
// started at a random waypoint, walking speeds and dwell ranges scaled by
// factors in [0.8, 1.25].
Scenario randomise(const Scenario& base, Rng rng) {
  Scenario sc = base;
  for (PersonSpec& p : sc.persons) {
    for (Vec2& w : p.route) {
      const Vec2 moved = w + Vec2(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3));
      if (sc.distance_field.distance(moved) > p.radius_m + 0.05 &&
          sc.distance_field.distance(w) > p.radius_m) {
        w = moved;
      }
    }
    if (p.loop && p.route.size() > 1) {
      const auto k = rng.uniform_index(p.route.size());
      std::rotate(p.route.begin(), p.route.begin() + static_cast<std::ptrdiff_t>(k), p.route.end());
    }
    const double speed = rng.uniform(0.8, 1.25);
    p.speed_min_m_s *= speed;
    p.speed_max_m_s *= speed;
    const double dwell = rng.uniform(0.8, 1.25);
    p.dwell_min_s *= dwell;
    p.dwell_max_s *= dwell;
  }
  return sc;
}

// How a scenario's missions are ordered. With an experience store that the
// missions write, each mission learns from the ones before it, so the
// order is part of the result: the missions run in seed order (scenarios in
// parallel). Without one, missions are independent and spread over the
// jobs. Either way the results do not depend on the number of jobs.
enum class MissionOrder { kSeedOrder, kSpread };

// The learning block's bootstrap stream of the scenario's seed.
constexpr std::uint64_t kLearningBootstrapStream = 999;

MissionOrder mission_order(bool writable_experience) {
  return writable_experience ? MissionOrder::kSeedOrder : MissionOrder::kSpread;
}

// A campaign's scenario: the loaded file and a pool of planning layers. A
// PlanningLayer caches the static solutions it computes (pure functions of
// the map and the goal), so it may serve many missions but one at a time;
// each concurrent mission takes one from the pool, or builds one.
struct CampaignScenario {
  std::string file;
  Scenario base;
  ExecutiveConfig exec;
  std::string person_model;
  tbb::concurrent_queue<std::unique_ptr<PlanningLayer>> planning;
};

class PlanningLease {
 public:
  explicit PlanningLease(CampaignScenario& s) : s_(s) {
    if (!s_.planning.try_pop(layer_)) layer_ = std::make_unique<PlanningLayer>(s_.base);
  }
  ~PlanningLease() { s_.planning.push(std::move(layer_)); }
  PlanningLease(const PlanningLease&) = delete;
  PlanningLease& operator=(const PlanningLease&) = delete;
  PlanningLayer* get() { return layer_.get(); }

 private:
  CampaignScenario& s_;
  std::unique_ptr<PlanningLayer> layer_;
};

struct MissionSlot {
  MissionSummary summary{};
};

std::pair<int, int> parse_shard(const std::string& text) {
  int a = 0, b = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &a, &slash, &b, &extra) != 3 || slash != '/' || b < 1 ||
      a < 1 || a > b) {
    throw InputError({}, "--shard", "must be I/N with 1 <= I <= N, got '" + text + "'");
  }
  return {a, b};
}

std::string models_of(const Scenario& sc) {
  std::set<std::string> names;
  for (const PersonSpec& p : sc.persons) names.insert(p.model);
  if (sc.crowd) names.insert(kRecordedPersonModel);
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : "+") + n;
  return out.empty() ? "none" : out;
}

// The experience a mission runs with: none, the campaign's store (borrowed,
// one connection per thread), or a private empty one (the learning block's
// fresh runs: the mission learns as it drives, and nothing is kept).
struct MissionStore {
  ExperienceStore* store = nullptr;
  bool read_only = false;
};

MissionSummary run_one(CampaignScenario& cs, std::uint64_t seed, const std::string& out_dir,
                       bool random_fault, MissionStore experience = {}) {
  const Scenario sc = randomise_persons(cs.base, seed);
  PlanningLease planning(cs);
  MissionOptions mo{
      .seed = seed, .executive = cs.exec, .planning = planning.get(), .record_samples = false};
  mo.experience = experience.store;
  mo.experience_read_only = experience.read_only;
  if (random_fault) mo.faults.push_back(draw_random_fault(seed));
  std::filesystem::path dir;
  std::ofstream csv;
  if (!out_dir.empty()) {
    dir = std::filesystem::path(out_dir) / cs.base.name / fmt::format("seed-{}", seed);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
      throw InputError({dir.string(), 0, 0}, "--out", "cannot create folder: " + ec.message());
    }
    csv.open(dir / "trajectory.csv", std::ios::binary | std::ios::trunc);
    if (!csv)
      throw InputError({(dir / "trajectory.csv").string(), 0, 0}, "--out", "cannot write file");
    mo.record_samples = true;
    mo.trajectory_csv = &csv;
  }
  const MissionResult r = run_mission(sc, mo);
  if (!out_dir.empty()) {
    csv.close();
    if (!csv) throw InputError({(dir / "trajectory.csv").string(), 0, 0}, "--out", "write failed");
    write_run_folder(sc, r, dir.string());
  }
  return r.summary;
}

}  // namespace

Scenario randomise_persons(const Scenario& base, std::uint64_t seed) {
  return randomise(base, Rng(base.seed).derive(1000 + seed));
}

nlohmann::json run_campaign(const CampaignSpec& opt) {
  // The CLI's option checks, for callers that are not the CLI.
  if (opt.seeds < 1)
    throw InputError({}, "--seeds", fmt::format("must be at least 1, got {}", opt.seeds));
  if (opt.jobs < 0 || opt.jobs > 1024) {
    throw InputError({}, "--jobs", fmt::format("must be 0 (all cores) to 1024, got {}", opt.jobs));
  }
  if (opt.first_seed > std::numeric_limits<std::uint64_t>::max() - (opt.seeds - 1)) {
    throw InputError({}, "--first-seed", "the seeds would wrap around past 2^64 - 1");
  }
  if (!opt.person_model.empty()) {
    // A recorded crowd keeps its model; the others walk routes.
    const std::vector<std::string> names = route_person_model_names();
    if (std::find(names.begin(), names.end(), opt.person_model) == names.end()) {
      throw InputError({}, "--person-model",
                       fmt::format("unknown person model '{}' (one of: {})", opt.person_model,
                                   fmt::join(names, ", ")));
    }
  }
  CampaignMeta meta{.seeds = opt.seeds, .first_seed = opt.first_seed, .shard = std::nullopt};
  int lo = 0, hi = opt.seeds;
  if (!opt.shard.empty()) {
    meta.shard = parse_shard(opt.shard);
    std::tie(lo, hi) = shard_range(opt.seeds, meta.shard->first, meta.shard->second);
  }

  const std::vector<std::string> files =
      opt.scenarios.empty() ? std::vector<std::string>{"kitchen"} : opt.scenarios;
  std::vector<std::unique_ptr<CampaignScenario>> scenarios;
  for (const std::string& file : files) {
    auto cs = std::make_unique<CampaignScenario>();
    cs->file = file;
    cs->base = load_with_settings(file, opt.settings, cs->exec);
    if (opt.on_warning) {
      for (const std::string& w : cs->base.warnings) opt.on_warning(w);
    }
    if (!opt.person_model.empty()) {
      // sees_robot keeps the file's value, else its default 0.8.
      for (PersonSpec& p : cs->base.persons) p.model = opt.person_model;
    }
    cs->person_model = models_of(cs->base);
    // Built here, so that a bad planning block fails before any mission.
    cs->planning.push(std::make_unique<PlanningLayer>(cs->base));
    scenarios.push_back(std::move(cs));
  }

  // The experience store: opened once here, so that a bad path fails before
  // any mission and the note names the file; the missions open their own
  // connections to it.
  const ExperienceChoice experience{.use = opt.use_experience,
                                    .read_only = opt.experience_read_only,
                                    .path = opt.experience_path};
  if (experience.use && !experience.read_only && meta.shard) {
    throw InputError({}, "--shard",
                     "a shard cannot write the experience store (its missions would learn "
                     "from a part of the sequence): add --no-experience or --experience-read-only");
  }
  std::string store_path;
  std::optional<std::string> reader_path;
  {
    std::string note;
    const std::unique_ptr<ExperienceStore> probe = open_experience(experience, note);
    if (!note.empty() && opt.on_note) opt.on_note(note);
    if (probe) {
      store_path = probe->path();
      // A private in-memory store cannot be shared: each connection starts empty.
      if (experience.read_only) reader_path = store_path;
    }
  }

  const int per_scenario = hi - lo;
  const int total = per_scenario * static_cast<int>(scenarios.size());
  std::vector<MissionSlot> slots(static_cast<std::size_t>(total));
  std::vector<double> wall(static_cast<std::size_t>(total), 0.0);
  // With a read-only store each mission opens its own connection; with a
  // writable one each scenario's sequence has one (`store`).
  const auto mission = [&](int index, ExperienceStore* store) {
    CampaignScenario& cs = *scenarios[static_cast<std::size_t>(index / per_scenario)];
    const std::uint64_t seed =
        opt.first_seed + static_cast<std::uint64_t>(lo + index % per_scenario);
    std::unique_ptr<ExperienceStore> own;
    if (store == nullptr && reader_path) {
      own = std::make_unique<ExperienceStore>(*reader_path);
      store = own.get();
    }
    slots[static_cast<std::size_t>(index)].summary =
        run_one(cs, seed, opt.out_dir, opt.random_faults,
                {.store = store, .read_only = experience.read_only});
    wall[static_cast<std::size_t>(index)] =
        slots[static_cast<std::size_t>(index)].summary.wall_time_s;
    if (opt.on_mission)
      opt.on_mission(total, slots[static_cast<std::size_t>(index)].summary.success);
  };
  const int jobs = opt.jobs > 0 ? opt.jobs : tbb::info::default_concurrency();
  tbb::task_arena arena(jobs);
  const bool writable = experience.use && !experience.read_only;
  const MissionOrder order = mission_order(writable);
  arena.execute([&] {
    if (order == MissionOrder::kSpread) {
      tbb::parallel_for(0, total, 1, [&](int i) { mission(i, nullptr); });
    } else {
      tbb::parallel_for(0, static_cast<int>(scenarios.size()), 1, [&](int k) {
        // One connection per scenario's sequence (SQLite serialises the writes).
        ExperienceStore store(store_path);
        for (int e = 0; e < per_scenario; ++e) mission(k * per_scenario + e, &store);
      });
    }
  });

  // The learning block: every mission of each sequence once more, each on
  // an empty store, so that the paired difference is the experience. The
  // fresh runs are independent: spread over the jobs.
  std::vector<MissionSummary> fresh;
  if (writable) {
    fresh.resize(static_cast<std::size_t>(per_scenario) * scenarios.size());
    arena.execute([&] {
      tbb::parallel_for(0, static_cast<int>(fresh.size()), 1, [&](int i) {
        const int k = i / per_scenario;
        const int e = i % per_scenario;
        ExperienceStore empty(":memory:");
        fresh[static_cast<std::size_t>(i)] =
            run_one(*scenarios[static_cast<std::size_t>(k)],
                    opt.first_seed + static_cast<std::uint64_t>(lo + e), "", opt.random_faults,
                    {.store = &empty, .read_only = false});
      });
    });
  }

  std::vector<ScenarioBlock> blocks;
  for (std::size_t k = 0; k < scenarios.size(); ++k) {
    const CampaignScenario& cs = *scenarios[k];
    ScenarioBlock b{.name = cs.base.name,
                    .file = cs.file,
                    .person_model = cs.person_model,
                    .scenario_seed = cs.base.seed,
                    .rows = nlohmann::json::array(),
                    .wall_time_s = 0.0};
    for (int e = 0; e < per_scenario; ++e) {
      const std::size_t i =
          k * static_cast<std::size_t>(per_scenario) + static_cast<std::size_t>(e);
      b.rows.push_back(
          mission_row(opt.first_seed + static_cast<std::uint64_t>(lo + e), slots[i].summary));
      b.wall_time_s += wall[i];
    }
    if (writable) {
      nlohmann::json fresh_rows = nlohmann::json::array();
      for (int e = 0; e < per_scenario; ++e) {
        fresh_rows.push_back(mission_row(
            opt.first_seed + static_cast<std::uint64_t>(lo + e),
            fresh[k * static_cast<std::size_t>(per_scenario) + static_cast<std::size_t>(e)]));
      }
      // The interval's draws: a stream of the scenario's seed of their own
      // (the episodes use 1000 + seed), so the same campaign gives the same interval.
      b.learning = learning_block(b.rows, fresh_rows,
                                  Rng(cs.base.seed).derive(kLearningBootstrapStream).seed());
    }
    blocks.push_back(std::move(b));
  }
  nlohmann::json j = campaign_json(blocks, meta);
  if (!opt.out_dir.empty()) write_campaign_report(opt.out_dir, j);
  return j;
}

}  // namespace strata
