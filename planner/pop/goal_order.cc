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
  std::vector<uint8_t> permanent(nf, 1);
  for (int32_t id = 0; id < task.num_ops(); ++id) {
    for (FactId f : task.snap(id).del) permanent[f] = 0;
  }
  std::vector<FactId> goals = task.task().goal_pos;
  for (int32_t g = 0; g < task.num_window_goals(); ++g) goals.push_back(task.done_fact(g));
  std::sort(goals.begin(), goals.end());
  goals.erase(std::unique(goals.begin(), goals.end()), goals.end());
  for (FactId g : goals) {
    if (permanent[g] && goals_.size() < 64) goals_.push_back(g);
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
  std::vector<FactId> lasting;  // facts nothing deletes
  for (FactId f = 0; f < nf; ++f) {
    if (permanent[f]) lasting.push_back(f);
  }
  achievers_.resize(goals_.size());
  for (int32_t id = 0; id < task.num_ops(); ++id) {
    const Op op = task.OpAt(id);
    const Snap& s = task.snap(id);
    // What the snap needs in the state just before it.
    std::vector<int32_t> needs = s.pre_pos;
    if (op.kind == OpKind::kEnd || op.kind == OpKind::kGoalEnd) {
      const bool action = op.kind == OpKind::kEnd;
      const Snap& start = task.snap(Op{action ? OpKind::kStart : OpKind::kGoalStart, op.index});
      needs.insert(needs.end(), start.inv_pos.begin(), start.inv_pos.end());
      needs.push_back(mutex->RunningAtom(action ? op.index : na + op.index));
    }
    const auto adds = [&](FactId f) { return std::binary_search(s.add.begin(), s.add.end(), f); };
    const auto rules_out = [&](FactId f) {
      return std::any_of(needs.begin(), needs.end(),
                         [&](int32_t c) { return mutex->Mutex(f, c); });
    };
    for (size_t i = 0; i < goals_.size(); ++i) {
      if (!adds(goals_[i])) continue;
      // Never applicable at all: not an achiever.
      if (std::any_of(needs.begin(), needs.end(), [&](int32_t c) { return mutex->Mutex(c, c); })) {
        continue;
      }
      Achiever a;
      for (size_t j = 0; j < goals_.size(); ++j) {
        if (j != i && !adds(goals_[j]) && rules_out(goals_[j])) a.blockers |= uint64_t{1} << j;
      }
      for (FactId f : lasting) {
        if (rules_out(f)) a.killers.push_back(f);
      }
      enabled_ |= a.blockers != 0 || !a.killers.empty();
      achievers_[i].push_back(std::move(a));
    }
  }
}

bool GoalOrder::Trapped(const uint64_t* facts) const {
  const int32_t k = static_cast<int32_t>(goals_.size());
  uint64_t remaining = 0;
  for (int32_t i = 0; i < k; ++i) {
    if (!HasFact(facts, goals_[i])) remaining |= uint64_t{1} << i;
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
                       [&](FactId f) { return HasFact(facts, f); })) {
        live_.push_back(a.blockers);
      }
    }
  }
  live_begin_[k] = static_cast<int32_t>(live_.size());
  // Take out a goal that can be reached last among those left, until none can.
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
