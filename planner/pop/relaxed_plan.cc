#include "planner/pop/relaxed_plan.h"

#include <algorithm>

namespace sextant::planner::pop {

RelaxedPlanner::RelaxedPlanner(const CompiledTask* task) : task_(task) {
  num_world_facts_ = task->num_facts();
  num_rfacts_ = num_world_facts_ + task->num_runnables();
  const int32_t na = task->num_actions();
  snaps_.resize(task->num_ops());
  for (int32_t id = 0; id < task->num_ops(); ++id) {
    const Op op = task->OpAt(id);
    const Snap& s = task->snap(id);
    RSnap& r = snaps_[id];
    r.op_id = id;
    r.pre = s.read_pos;  // relaxed: negative conditions hold
    r.eff = s.add;
    switch (op.kind) {
      case OpKind::kStart:
        r.eff.push_back(RunFact(op.index));
        break;
      case OpKind::kEnd:
        r.pre.push_back(RunFact(op.index));
        break;
      case OpKind::kGoalStart:
        r.eff.push_back(RunFact(na + op.index));
        break;
      case OpKind::kGoalEnd:
        r.pre.push_back(RunFact(na + op.index));
        break;
      case OpKind::kTimedLiteral:
        break;
    }
    std::sort(r.pre.begin(), r.pre.end());
    r.pre.erase(std::unique(r.pre.begin(), r.pre.end()), r.pre.end());
  }
  users_.resize(num_rfacts_);
  for (int32_t id = 0; id < task->num_ops(); ++id) {
    for (int32_t f : snaps_[id].pre) users_[f].push_back(id);
  }
  goals_ = task->task().goal_pos;
  for (int32_t g = 0; g < task->num_window_goals(); ++g) goals_.push_back(task->done_fact(g));
  level_.resize(num_rfacts_);
  achiever_.resize(num_rfacts_);
  marked_.resize(num_rfacts_);
  counter_.resize(snaps_.size());
  snap_level_.resize(snaps_.size());
  selected_.resize(snaps_.size());
}

RelaxedPlanner::Result RelaxedPlanner::Evaluate(const std::vector<uint64_t>& facts,
                                                const std::vector<int32_t>& running,
                                                int32_t next_til) {
  Result result;
  constexpr int32_t kUnreached = INT32_MAX;
  std::fill(level_.begin(), level_.end(), kUnreached);
  std::fill(achiever_.begin(), achiever_.end(), -1);
  std::fill(snap_level_.begin(), snap_level_.end(), kUnreached);
  const int32_t na = task_->num_actions();
  const int32_t til_base = 2 * na;
  layer_.clear();
  for (int32_t f = 0; f < num_world_facts_; ++f) {
    if (facts[f >> 6] >> (f & 63) & 1) {
      level_[f] = 0;
      layer_.push_back(f);
    }
  }
  for (int32_t r : running) {
    level_[RunFact(r)] = 0;
    layer_.push_back(RunFact(r));
  }
  // Targets: the goals, and the end of everything running (the plan must close them).
  std::vector<int32_t> targets = goals_;
  for (int32_t r : running) {
    targets.push_back(-1 - (r < na ? na + r : 2 * na + task_->num_tils() +
                                                  task_->num_window_goals() + (r - na)));
  }
  int32_t open_targets = 0;
  auto target_reached = [&](int32_t t) {
    return t >= 0 ? level_[t] != kUnreached : snap_level_[-1 - t] != kUnreached;
  };
  for (int32_t t : targets) open_targets += target_reached(t) ? 0 : 1;

  for (size_t id = 0; id < snaps_.size(); ++id) {
    counter_[id] = static_cast<int32_t>(snaps_[id].pre.size());
  }
  auto fire = [&](int32_t id, int32_t lvl) {
    if (snap_level_[id] != kUnreached) return;
    if (static_cast<int32_t>(id) >= til_base && static_cast<int32_t>(id) < til_base +
        task_->num_tils() && id - til_base < next_til) {
      return;  // already happened
    }
    snap_level_[id] = lvl;
    for (int32_t f : snaps_[id].eff) {
      if (level_[f] == kUnreached) {
        level_[f] = lvl + 1;
        achiever_[f] = id;
        next_layer_.push_back(f);
      }
    }
  };
  int32_t lvl = 0;
  next_layer_.clear();
  for (size_t id = 0; id < snaps_.size(); ++id) {
    if (counter_[id] == 0) fire(static_cast<int32_t>(id), 0);
  }
  while (true) {
    for (int32_t f : layer_) {
      for (int32_t id : users_[f]) {
        if (--counter_[id] == 0) fire(id, lvl);
      }
    }
    open_targets = 0;
    for (int32_t t : targets) open_targets += target_reached(t) ? 0 : 1;
    if (open_targets == 0 || next_layer_.empty()) break;
    layer_.swap(next_layer_);
    next_layer_.clear();
    ++lvl;
  }
  if (open_targets > 0) {
    for (int32_t t : targets) {
      if (!target_reached(t)) {
        result.unreachable = t >= 0 && t < task_->num_task_facts() ? t : -1;
        break;
      }
    }
    return result;
  }
  // Extract the relaxed plan backwards from the targets.
  std::fill(marked_.begin(), marked_.end(), 0);
  std::fill(selected_.begin(), selected_.end(), 0);
  std::vector<std::vector<int32_t>> agenda(lvl + 2);
  int32_t count = 0;
  auto select = [&](int32_t id, auto&& self_fact) -> void {
    if (selected_[id]) return;
    selected_[id] = 1;
    ++count;
    for (int32_t p : snaps_[id].pre) self_fact(p);
  };
  auto want_fact = [&](int32_t f) {
    if (marked_[f] || level_[f] == 0) return;
    marked_[f] = 1;
    agenda[level_[f]].push_back(f);
  };
  for (int32_t t : targets) {
    if (t >= 0) {
      want_fact(t);
    } else {
      select(-1 - t, want_fact);
    }
  }
  for (int32_t l = static_cast<int32_t>(agenda.size()) - 1; l > 0; --l) {
    for (size_t i = 0; i < agenda[l].size(); ++i) {
      select(achiever_[agenda[l][i]], want_fact);
    }
  }
  result.h = count;
  for (size_t id = 0; id < snaps_.size(); ++id) {
    if (selected_[id] && snap_level_[id] == 0) {
      result.helpful.push_back(task_->OpAt(static_cast<int32_t>(id)));
    }
  }
  return result;
}

}  // namespace sextant::planner::pop
