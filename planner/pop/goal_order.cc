#include "planner/pop/goal_order.h"

#include <algorithm>
#include <optional>

#include "planner/pop/mutex.h"

namespace sextant::planner::pop {
namespace {

bool HasFact(const uint64_t* facts, FactId f) { return facts[f >> 6] >> (f & 63) & 1; }

}  // namespace

GoalOrder::GoalOrder(const CompiledTask& task) {
  const int32_t nf = task.num_facts();
  const int32_t na = task.num_actions();
  std::vector<uint8_t> lasting(nf, 1);
  for (int32_t id = 0; id < task.num_ops(); ++id) {
    for (FactId f : task.snap(id).del) lasting[f] = 0;
  }
  std::vector<FactId> goals = task.task().goal_pos;
  for (int32_t g = 0; g < task.num_window_goals(); ++g) goals.push_back(task.done_fact(g));
  std::sort(goals.begin(), goals.end());
  goals.erase(std::unique(goals.begin(), goals.end()), goals.end());
  for (FactId g : goals) {
    if (lasting[g] && goals_.size() < 64) goals_.push_back(g);
  }
  if (goals_.size() < 2) {
    goals_.clear();
    return;
  }
  const std::optional<SnapMutexes> mutex = SnapMutexes::Compute(task);
  if (!mutex.has_value()) {
    goals_.clear();
    return;
  }
  // The start and end snaps of runnable item r (an action, then the goal steps).
  const auto start_of = [&](int32_t r) {
    return r < na ? Op{OpKind::kStart, r} : Op{OpKind::kGoalStart, r - na};
  };
  const auto end_of = [&](int32_t r) {
    return r < na ? Op{OpKind::kEnd, r} : Op{OpKind::kGoalEnd, r - na};
  };
  enders_.resize(nf);
  for (int32_t r = 0; r < task.num_runnables(); ++r) {
    for (FactId f : task.snap(end_of(r)).add) {
      if (lasting[f]) enders_[f].push_back(r);
    }
  }
  // Whether atom c never holds with fact f (lasting) committed.
  const auto excludes = [&](int32_t c, FactId f) {
    return mutex->Mutex(c, f) && std::all_of(enders_[f].begin(), enders_[f].end(), [&](int32_t r) {
             return mutex->Mutex(c, mutex->RunningAtom(r));
           });
  };
  std::vector<FactId> lasting_facts;
  for (FactId f = 0; f < nf; ++f) {
    if (lasting[f]) lasting_facts.push_back(f);
  }
  achievers_.resize(goals_.size());
  const auto in = [](const std::vector<FactId>& v, FactId f) {
    return std::binary_search(v.begin(), v.end(), f);
  };
  // Starts of actions and goal steps.
  for (int32_t r = 0; r < task.num_runnables(); ++r) {
    const Snap& start = task.snap(start_of(r));
    const Snap& end = task.snap(end_of(r));
    // What holds just before the start (its conditions) and just after it (its over-all
    // conditions, the item running): all of it with every goal committed before.
    std::vector<int32_t> needs = start.pre_pos;
    needs.insert(needs.end(), start.inv_pos.begin(), start.inv_pos.end());
    needs.push_back(mutex->RunningAtom(r));
    const auto commits = [&](FactId g) { return in(start.add, g) || in(end.add, g); };
    const auto rules_out = [&](FactId f) {
      return std::any_of(needs.begin(), needs.end(), [&](int32_t c) { return excludes(c, f); });
    };
    bool possible = true;  // no need unreachable on its own
    for (int32_t c : needs) possible &= !mutex->Mutex(c, c);
    for (size_t i = 0; i < goals_.size() && possible; ++i) {
      if (!commits(goals_[i])) continue;
      Achiever a;
      for (size_t j = 0; j < goals_.size(); ++j) {
        if (j != i && !commits(goals_[j]) && rules_out(goals_[j])) a.blockers |= uint64_t{1} << j;
      }
      for (FactId f : lasting_facts) {
        if (rules_out(f)) a.killers.push_back(f);
      }
      enabled_ |= a.blockers != 0 || !a.killers.empty();
      achievers_[i].push_back(std::move(a));
    }
  }
  // Timed literals: never blocked (they happen when they are due, whatever holds).
  for (int32_t l = 0; l < task.num_tils(); ++l) {
    const Snap& s = task.snap(Op{OpKind::kTimedLiteral, l});
    for (size_t i = 0; i < goals_.size(); ++i) {
      if (in(s.add, goals_[i])) achievers_[i].push_back(Achiever{});
    }
  }
}

bool GoalOrder::Committed(FactId f, const uint64_t* facts,
                          const std::vector<int32_t>& running) const {
  if (HasFact(facts, f)) return true;
  return std::any_of(enders_[f].begin(), enders_[f].end(), [&](int32_t r) {
    return std::binary_search(running.begin(), running.end(), r);
  });
}

bool GoalOrder::Trapped(const uint64_t* facts, const std::vector<int32_t>& running) const {
  const int32_t k = static_cast<int32_t>(goals_.size());
  uint64_t remaining = 0;
  for (int32_t i = 0; i < k; ++i) {
    if (!Committed(goals_[i], facts, running)) remaining |= uint64_t{1} << i;
  }
  if (remaining == 0) return false;
  // The blockers of each goal's achievers that are not ruled out for good.
  live_.clear();
  live_begin_.assign(k + 1, 0);
  for (int32_t i = 0; i < k; ++i) {
    live_begin_[i] = static_cast<int32_t>(live_.size());
    if (!(remaining >> i & 1)) continue;
    for (const Achiever& a : achievers_[i]) {
      if (std::none_of(a.killers.begin(), a.killers.end(),
                       [&](FactId f) { return Committed(f, facts, running); })) {
        live_.push_back(a.blockers);
      }
    }
  }
  live_begin_[k] = static_cast<int32_t>(live_.size());
  // Take out a goal that can be committed last among those left, until none can.
  for (bool progress = true; progress && remaining != 0;) {
    progress = false;
    for (uint64_t left = remaining; left != 0; left &= left - 1) {
      const int32_t i = __builtin_ctzll(left);
      const uint64_t others = remaining & ~(uint64_t{1} << i);
      for (int32_t x = live_begin_[i]; x < live_begin_[i + 1]; ++x) {
        if ((live_[x] & others) == 0) {
          remaining = others;
          progress = true;
          break;
        }
      }
    }
  }
  return remaining != 0;
}

}  // namespace sextant::planner::pop
