#include "strata/executive/mission_experience.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "strata/core/error.h"
#include "strata/core/little_endian.h"
#include "strata/knowledge/experience_store.h"
#include "strata/knowledge/knowledge_base.h"
#include "strata/knowledge/knowledge_store.h"
#include "strata/planning/abstraction.h"
#include "strata/planning/planner.h"
#include "strata/planning/q_experience.h"
#include "strata/scenario/scenario.h"

namespace strata {
namespace {

constexpr std::uint32_t kSituationsMagic = 0x314b5453;  // "STK1"
constexpr std::uint32_t kDelayMagic = 0x31445453;       // "STD1"

}  // namespace

MissionExperience::MissionExperience(ExperienceStore* store, bool writable,
                                     const Scenario& scenario)
    : store_(store),
      writable_(writable && store != nullptr),
      scope_(scenario.name),
      step_s_(scenario.planning.primitive_time_s),
      cap_(scenario.planning.person_penalty),
      cell_m_(std::max(scenario.robot.slow_radius_m, 0.1)) {
  const OccupancyGrid& g = scenario.grid;
  origin_ = Vec2(g.origin().x, g.origin().y);
  cols_ = std::max(1, static_cast<int>(std::ceil(g.width() * g.resolution() / cell_m_)));
  rows_ = std::max(1, static_cast<int>(std::ceil(g.height() * g.resolution() / cell_m_)));
  visit_s_.assign(static_cast<std::size_t>(cols_) * rows_, 0.0);
  held_s_ = visit_s_;
  if (store_ == nullptr) return;
  // The map and robot's key: q_table_key of the default abstraction and no goals.
  map_key_ = scope_ + "/" + q_table_key(g, scenario.robot, AbstractionParams{}, {}, {});
  if (const auto flow = store_->get_blob(kFlowMapKind, map_key_)) {
    flow_ = FlowMap::deserialise(*flow, store_->path());
  }
  const auto blob = store_->get_blob(kDelayMapKind, map_key_);
  if (!blob) return;
  const std::vector<std::uint8_t>& b = *blob;
  const std::size_t cells = visit_s_.size();
  if (b.size() != 12 + 16 * cells || get_u32_le(b.data()) != kDelayMagic ||
      static_cast<int>(get_u32_le(b.data() + 4)) != cols_ ||
      static_cast<int>(get_u32_le(b.data() + 8)) != rows_) {
    throw InputError({store_->path(), 0, 0}, kDelayMapKind,
                     "corrupt delay map of scenario '" + scope_ + "'");
  }
  for (std::size_t i = 0; i < cells; ++i) {
    visit_s_[i] = get_f64_le(b.data() + 12 + 16 * i);
    held_s_[i] = get_f64_le(b.data() + 20 + 16 * i);
    if (!(visit_s_[i] >= 0.0) || !(held_s_[i] >= 0.0) || held_s_[i] > visit_s_[i] + 1e-9 ||
        !std::isfinite(visit_s_[i])) {
      throw InputError({store_->path(), 0, 0}, kDelayMapKind,
                       "corrupt delay map of scenario '" + scope_ + "'");
    }
  }
}

MissionExperience::~MissionExperience() = default;

int MissionExperience::cell_index(const Vec2& p) const {
  const int cx = static_cast<int>(std::floor((p.x() - origin_.x()) / cell_m_));
  const int cy = static_cast<int>(std::floor((p.y() - origin_.y()) / cell_m_));
  if (cx < 0 || cy < 0 || cx >= cols_ || cy >= rows_) return -1;
  return cy * cols_ + cx;
}

std::vector<double> MissionExperience::q_table(const std::string& key, int num_states,
                                               int num_actions) {
  if (auto it = tables_.find(key); it != tables_.end()) return it->second->q;
  std::optional<std::vector<double>> stored;
  if (store_ != nullptr) stored = load_q_table(*store_, key, num_states, num_actions);
  if (!stored) return {};
  ++tables_loaded_;
  return std::move(*stored);
}

void MissionExperience::keep_q_table(const std::string& key, int num_states, int num_actions,
                                     std::span<const double> q) {
  auto t = std::make_unique<Table>();
  t->num_states = num_states;
  t->num_actions = num_actions;
  t->q.assign(q.begin(), q.end());
  tables_[key] = std::move(t);
}

void MissionExperience::observe(const Vec2& position, double dt_s, bool held) {
  const int i = cell_index(position);
  if (i < 0 || !(dt_s > 0.0)) return;
  visit_s_[static_cast<std::size_t>(i)] += dt_s;
  if (held) held_s_[static_cast<std::size_t>(i)] += dt_s;
  observed_s_ += dt_s;
}

double MissionExperience::cost_at(const Vec2& position) const {
  const int i = cell_index(position);
  if (i < 0) return 0.0;
  const double held = held_s_[static_cast<std::size_t>(i)];
  if (held <= 0.0) return 0.0;
  const double f = held / (visit_s_[static_cast<std::size_t>(i)] + step_s_);
  return f >= 1.0 ? cap_ : std::min(cap_, f / (1.0 - f));
}

void MissionExperience::add_costs(const Abstraction& abstraction, int steps,
                                  StepPenalties& penalties) const {
  const int n = abstraction.system().num_states();
  std::vector<double> cost(static_cast<std::size_t>(n), 0.0);
  bool any = false;
  for (StateId s = 0; s < n; ++s) {
    cost[static_cast<std::size_t>(s)] = cost_at(abstraction.state_center(s));
    any = any || cost[static_cast<std::size_t>(s)] > 0.0;
  }
  if (!any) return;
  if (penalties.empty()) penalties = StepPenalties(steps, n);
  for (int k = 0; k < penalties.steps(); ++k) {
    for (StateId s = 0; s < n; ++s) {
      if (cost[static_cast<std::size_t>(s)] > 0.0)
        penalties.add(k, s, cost[static_cast<std::size_t>(s)]);
    }
  }
}

std::size_t MissionExperience::load_situations(KnowledgeBase& kb) const {
  if (store_ == nullptr) return 0;
  const auto blob = store_->get_blob(kMissionSituationsKind, scope_);
  if (!blob) return 0;
  const std::vector<std::uint8_t>& b = *blob;
  const auto corrupt = [&] {
    return InputError({store_->path(), 0, 0}, kMissionSituationsKind,
                      "corrupt situations of scenario '" + scope_ + "'");
  };
  if (b.size() < 8 || get_u32_le(b.data()) != kSituationsMagic) throw corrupt();
  const std::uint32_t n = get_u32_le(b.data() + 4);
  std::size_t at = 8;
  std::vector<Situation> all;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (at + 4 > b.size()) throw corrupt();
    const std::uint32_t len = get_u32_le(b.data() + at);
    at += 4;
    if (len > b.size() - at) throw corrupt();
    Situation s;
    if (!decode_situation({b.data() + at, len}, s)) throw corrupt();
    at += len;
    all.push_back(std::move(s));
  }
  if (at != b.size()) throw corrupt();
  for (Situation& s : all) kb.insert(std::move(s));
  return all.size();
}

void MissionExperience::observe_person(const Vec2& position, const Vec2& velocity, double dt_s) {
  // Kept without a store too: the run's figure shows what the mission saw.
  flow_.observe(position, velocity, dt_s);
  flow_delta_.observe(position, velocity, dt_s);
}

void MissionExperience::add_person_observation_time(double dt_s) {
  flow_.add_observed_time(dt_s);
  flow_delta_.add_observed_time(dt_s);
}

void MissionExperience::save(const KnowledgeBase* kb) {
  if (!writable_) return;
  if (!flow_delta_.empty() || flow_delta_.observed_s() > 0.0) {
    // What the store holds now (another writer may have added to it since
    // this mission read it) plus this mission's own observations.
    FlowMap now;
    if (const auto blob = store_->get_blob(kFlowMapKind, map_key_)) {
      now = FlowMap::deserialise(*blob, store_->path());
    }
    now.merge(flow_delta_);
    store_->put_blob(kFlowMapKind, map_key_, now.serialise());
  }
  // Each put is its own transaction (the store's put_blob opens one).
  for (const auto& [key, t] : tables_)
    store_q_table(*store_, key, t->num_states, t->num_actions, t->q);
  {
    std::vector<std::uint8_t> out;
    put_u32_le(out, kDelayMagic);
    put_u32_le(out, static_cast<std::uint32_t>(cols_));
    put_u32_le(out, static_cast<std::uint32_t>(rows_));
    for (std::size_t i = 0; i < visit_s_.size(); ++i) {
      put_f64_le(out, visit_s_[i]);
      put_f64_le(out, held_s_[i]);
    }
    store_->put_blob(kDelayMapKind, map_key_, out);
  }
  if (kb != nullptr) {
    std::vector<std::uint8_t> out;
    put_u32_le(out, kSituationsMagic);
    put_u32_le(out, 0);
    std::uint32_t n = 0;
    for (std::uint64_t id : kb->order()) {
      const Situation* s = kb->find(id);
      if (s == nullptr) continue;
      const std::vector<std::uint8_t> rec = encode_situation(*s);
      put_u32_le(out, static_cast<std::uint32_t>(rec.size()));
      out.insert(out.end(), rec.begin(), rec.end());
      ++n;
    }
    for (int i = 0; i < 4; ++i) {
      out[4 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(n >> (8 * i));
    }
    store_->put_blob(kMissionSituationsKind, scope_, out);
  }
}

}  // namespace strata
