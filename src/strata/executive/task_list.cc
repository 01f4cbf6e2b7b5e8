#include "strata/executive/task_list.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "strata/core/error.h"

namespace strata {

TaskList::TaskList(const std::vector<TaskSpec>& tasks, const std::vector<PlaceSpec>& places) {
  auto find = [&](const std::string& name, std::size_t i, const char* which) -> const PlaceSpec* {
    for (const PlaceSpec& p : places) {
      if (p.name == name) return &p;
    }
    throw InputError({}, fmt::format("tasks[{}].{}", i, which), "unknown place '" + name + "'");
  };
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    tasks_.push_back({tasks[i], find(tasks[i].from, i, "from"), find(tasks[i].to, i, "to")});
    records_.push_back({.object = tasks[i].object, .from = tasks[i].from, .to = tasks[i].to});
  }
}

void TaskList::choose_next(const Pose2& robot, const PathCost& cost, double time_s,
                           RunTrace& trace) {
  if (current_ >= 0) return;
  int best = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < tasks_.size(); ++i) {
    Entry& e = tasks_[i];
    if (e.finished) continue;
    const double c = cost(robot, e.from->approach);
    // A task whose drop-off cannot be reached from its pickup is not feasible either.
    const double c2 = std::isfinite(c) ? cost(e.from->approach, e.to->approach) : c;
    if (!std::isfinite(c) || !std::isfinite(c2)) {
      e.finished = true;
      ++unreachable_;
      trace.event(time_s, "unreachable",
                  fmt::format("{}: no way from the robot to {} and on to {}", e.spec.object,
                              e.spec.from, e.spec.to));
      continue;
    }
    if (c < best_cost) {
      best_cost = c;
      best = static_cast<int>(i);
    }
  }
  if (best < 0) return;
  current_ = best;
  carrying_ = false;
  ++leg_;
  trace.event(time_s, "task_order",
              fmt::format("{} from {} (cost {:.0f})", tasks_[best].spec.object,
                          tasks_[best].spec.from, best_cost));
}

void TaskList::handle(double time_s, RunTrace& trace) {
  if (current_ < 0) return;
  Entry& e = tasks_[static_cast<std::size_t>(current_)];
  DeliveryRecord& r = records_[static_cast<std::size_t>(current_)];
  if (!carrying_) {
    carrying_ = true;
    ++leg_;
    r.picked_s = time_s;
    trace.event(time_s, "pick", fmt::format("{} at {}", e.spec.object, e.spec.from));
    return;
  }
  r.placed_s = time_s;
  e.finished = true;
  ++delivered_;
  current_ = -1;
  trace.event(time_s, "place", fmt::format("{} at {}", e.spec.object, e.spec.to));
  trace.event(time_s, "delivery_done", e.spec.object);
}

TaskList::Phase TaskList::phase() const {
  if (current_ >= 0) return carrying_ ? Phase::kToDropoff : Phase::kToPickup;
  for (const Entry& e : tasks_) {
    if (!e.finished) return Phase::kToPickup;
  }
  return Phase::kDone;
}

const PlaceSpec* TaskList::goal() const {
  if (current_ < 0) return nullptr;
  const Entry& e = tasks_[static_cast<std::size_t>(current_)];
  return carrying_ ? e.to : e.from;
}

}  // namespace strata
