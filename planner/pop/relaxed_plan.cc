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
  for (int32_t id = 0; id < task->num_ops(); ++id) {
    if (snaps_[id].pre.empty()) no_pre_.push_back(id);
  }
  level_.resize(num_rfacts_);
  achiever_.resize(num_rfacts_);
  marked_.assign(num_rfacts_, 0);
  counter_.resize(snaps_.size());
  snap_level_.resize(snaps_.size());
  selected_.assign(snaps_.size(), 0);
}

RelaxedPlanner::Result RelaxedPlanner::Evaluate(const std::vector<uint64_t>& facts,
                                                const std::vector<int32_t>& running,
                                                int32_t next_til) {
  Result result;
  constexpr int32_t kUnreached = INT32_MAX;
  std::fill(level_.begin(), level_.end(), kUnreached);
  std::fill(snap_level_.begin(), snap_level_.end(), kUnreached);
  const int32_t na = task_->num_actions();
  const int32_t til_base = 2 * na;
  const int32_t goal_end_base = 2 * na + task_->num_tils() + task_->num_window_goals();
  layer_.clear();
  for (size_t w = 0; w < facts.size(); ++w) {
    for (uint64_t bits = facts[w]; bits != 0; bits &= bits - 1) {
      const int32_t f = static_cast<int32_t>(w * 64 + __builtin_ctzll(bits));
      if (f >= num_world_facts_) break;
      level_[f] = 0;
      layer_.push_back(f);
    }
  }
  for (int32_t r : running) {
    level_[RunFact(r)] = 0;
    layer_.push_back(RunFact(r));
  }
  // Targets: the goals, and the end of everything running (the plan must close them).
  // target_fact_/target_snap_ count how many targets name each fact / snap.
  int32_t open_targets = 0;
  for (int32_t g : goals_) {
    if (level_[g] == kUnreached && marked_[g]++ == 0) ++open_targets;
  }
  std::vector<int32_t>& end_targets = end_targets_;
  end_targets.clear();
  for (int32_t r : running) {
    const int32_t id = r < na ? na + r : goal_end_base + (r - na);
    end_targets.push_back(id);
    if (selected_[id]++ == 0) ++open_targets;
  }
  for (size_t id = 0; id < snaps_.size(); ++id) {
    counter_[id] = static_cast<int32_t>(snaps_[id].pre.size());
  }
  next_layer_.clear();
  auto fire = [&](int32_t id, int32_t lvl) {
    if (id >= til_base && id < til_base + task_->num_tils() && id - til_base < next_til) {
      return;  // already happened
    }
    snap_level_[id] = lvl;
    if (selected_[id]) {
      selected_[id] = 0;
      --open_targets;
    }
    for (int32_t f : snaps_[id].eff) {
      if (level_[f] == kUnreached) {
        level_[f] = lvl + 1;
        achiever_[f] = id;
        next_layer_.push_back(f);
        if (marked_[f]) {
          marked_[f] = 0;
          --open_targets;
        }
      }
    }
  };
  for (int32_t id : no_pre_) fire(id, 0);
  int32_t lvl = 0;
  while (open_targets > 0) {
    for (int32_t f : layer_) {
      for (int32_t id : users_[f]) {
        if (--counter_[id] == 0) fire(id, lvl);
      }
    }
    if (open_targets == 0 || next_layer_.empty()) break;
    layer_.swap(next_layer_);
    next_layer_.clear();
    ++lvl;
  }
  if (open_targets > 0) {
    for (int32_t g : goals_) {
      if (level_[g] == kUnreached && result.unreachable < 0 && g < task_->num_task_facts()) {
        result.unreachable = g;
      }
      marked_[g] = 0;
    }
    for (int32_t id : end_targets) selected_[id] = 0;
    return result;
  }
  // Extract the relaxed plan backwards from the targets, highest level first. marked_ and
  // selected_ are all clear here.
  agenda_.clear();
  touched_facts_.clear();
  touched_snaps_.clear();
  int32_t count = 0;
  auto want_fact = [&](int32_t f) {
    if (marked_[f] || level_[f] == 0) return;
    marked_[f] = 1;
    touched_facts_.push_back(f);
    agenda_.push_back({level_[f], f});
    std::push_heap(agenda_.begin(), agenda_.end());
  };
  auto select = [&](int32_t id) {
    if (selected_[id]) return;
    selected_[id] = 1;
    touched_snaps_.push_back(id);
    ++count;
    for (int32_t p : snaps_[id].pre) want_fact(p);
  };
  for (int32_t g : goals_) want_fact(g);
  for (int32_t id : end_targets) select(id);
  while (!agenda_.empty()) {
    std::pop_heap(agenda_.begin(), agenda_.end());
    const int32_t f = agenda_.back().second;
    agenda_.pop_back();
    select(achiever_[f]);
  }
  result.h = count;
  std::vector<int32_t>& helpful = end_targets_;  // reused: no longer needed
  helpful.clear();
  for (int32_t id : touched_snaps_) {
    if (snap_level_[id] == 0) helpful.push_back(id);
    selected_[id] = 0;
  }
  std::sort(helpful.begin(), helpful.end());
  for (int32_t id : helpful) result.helpful.push_back(task_->OpAt(id));
  for (int32_t f : touched_facts_) marked_[f] = 0;
  return result;
}

}  // namespace sextant::planner::pop
