#include "planner/pop/relaxed_plan.h"

#include <algorithm>

namespace sextant::planner::pop {

RelaxedPlanner::RelaxedPlanner(const CompiledTask* task) : task_(task) {
  num_world_facts_ = task->num_facts();
  num_rfacts_ = num_world_facts_ + task->num_runnables();
  num_snaps_ = task->num_ops();
  const int32_t na = task->num_actions();
  pre_off_.reserve(num_snaps_ + 1);
  eff_off_.reserve(num_snaps_ + 1);
  pre_off_.push_back(0);
  eff_off_.push_back(0);
  std::vector<int32_t> pre, eff;
  for (int32_t id = 0; id < num_snaps_; ++id) {
    const Op op = task->OpAt(id);
    const Snap& s = task->snap(id);
    pre = s.read_pos;  // relaxed: negative conditions hold
    eff = s.add;
    switch (op.kind) {
      case OpKind::kStart:
        eff.push_back(RunFact(op.index));
        break;
      case OpKind::kEnd:
        pre.push_back(RunFact(op.index));
        break;
      case OpKind::kGoalStart:
        eff.push_back(RunFact(na + op.index));
        break;
      case OpKind::kGoalEnd:
        pre.push_back(RunFact(na + op.index));
        break;
      case OpKind::kTimedLiteral:
        break;
    }
    std::sort(pre.begin(), pre.end());
    pre.erase(std::unique(pre.begin(), pre.end()), pre.end());
    pre_.insert(pre_.end(), pre.begin(), pre.end());
    eff_.insert(eff_.end(), eff.begin(), eff.end());
    pre_off_.push_back(static_cast<int32_t>(pre_.size()));
    eff_off_.push_back(static_cast<int32_t>(eff_.size()));
    pre_count_.push_back(static_cast<int32_t>(pre.size()));
    if (pre.empty()) no_pre_.push_back(id);
  }
  // users_ by counting sort: for each fact, its users in increasing snap id.
  users_off_.assign(num_rfacts_ + 1, 0);
  for (int32_t f : pre_) ++users_off_[f + 1];
  for (int32_t f = 0; f < num_rfacts_; ++f) users_off_[f + 1] += users_off_[f];
  users_.resize(pre_.size());
  std::vector<int32_t> fill(users_off_.begin(), users_off_.end() - 1);
  for (int32_t id = 0; id < num_snaps_; ++id) {
    for (const int32_t* p = PreBegin(id); p != PreEnd(id); ++p) users_[fill[*p]++] = id;
  }
  goals_ = task->task().goal_pos;
  for (int32_t g = 0; g < task->num_window_goals(); ++g) goals_.push_back(task->done_fact(g));
  constexpr int32_t kUnreached = INT32_MAX;
  level_.assign(num_rfacts_, kUnreached);
  achiever_.resize(num_rfacts_);
  marked_.assign(num_rfacts_, 0);
  counter_.resize(num_snaps_);
  snap_level_.assign(num_snaps_, kUnreached);
  selected_.assign(num_snaps_, 0);
}

RelaxedPlanner::Result RelaxedPlanner::Evaluate(const std::vector<uint64_t>& facts,
                                                const std::vector<int32_t>& running,
                                                int32_t next_til) {
  Result result;
  constexpr int32_t kUnreached = INT32_MAX;
  // Plain fills: cheaper than tracking what the last call touched, since an evaluation
  // reaches most facts and snaps anyway.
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
  std::copy(pre_count_.begin(), pre_count_.end(), counter_.begin());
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
    // Bounds and bases in locals: the stores below (int32 too) could alias them.
    const int32_t* eff = eff_.data();
    for (int32_t k = eff_off_[id], end = eff_off_[id + 1]; k < end; ++k) {
      const int32_t f = eff[k];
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
    const int32_t* users = users_.data();
    const int32_t* users_off = users_off_.data();
    int32_t* counter = counter_.data();
    for (int32_t f : layer_) {
      for (int32_t k = users_off[f], end = users_off[f + 1]; k < end; ++k) {
        const int32_t id = users[k];
        if (--counter[id] == 0) fire(id, lvl);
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
    for (const int32_t *p = PreBegin(id), *end = PreEnd(id); p != end; ++p) want_fact(*p);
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
