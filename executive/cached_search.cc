#include "executive/cached_search.h"

#include <algorithm>
#include <deque>

namespace sextant::executive {

void CachedSearch::Bind(const planner::Plan* plan) {
  plan_ = plan;
  entries_.clear();
  own_next_.clear();
  version_ = -1;
  if (plan == nullptr) return;
  version_ = plan->version;
  const CausalGraph graph(*plan);  // only needed during the pass
  const int32_t n = graph.num_steps();
  entries_.assign(static_cast<size_t>(n), Entry{});
  std::vector<bool> assigned(static_cast<size_t>(n), false);

  // Steps that carry a policy answer with it ("if T has Policy then return T -> Policy").
  std::vector<std::pair<GoalId, StepId>> sources;
  for (StepId s = 0; s < n; ++s) {
    const Policy own = OwnPolicy(*plan, s);
    if (own == Policy::kNone) continue;
    entries_[s] = Entry{plan->steps[s].goal, -1, 0, own, PolicySource::kOwn};
    assigned[s] = true;
  }

  // Policy levels from the highest priority down; a step keeps the first level that reaches it.
  const Policy levels[] = {Policy::kEarliestStart, Policy::kLatestStart};
  std::vector<int32_t> dist(static_cast<size_t>(n));
  std::vector<GoalId> goal(static_cast<size_t>(n));
  std::vector<StepId> next(static_cast<size_t>(n));
  std::deque<StepId> queue;
  for (int li = 0; li < 2; ++li) {
    const Policy level = levels[li];
    std::fill(dist.begin(), dist.end(), -1);
    sources.clear();
    for (StepId s = 0; s < n; ++s) {
      if (OwnPolicy(*plan, s) == level) sources.emplace_back(plan->steps[s].goal, s);
    }
    std::sort(sources.begin(), sources.end());
    for (const auto& [g, s] : sources) {
      dist[s] = 0;
      goal[s] = g;
      next[s] = -1;
      queue.push_back(s);
    }
    while (!queue.empty()) {
      const StepId u = queue.front();
      queue.pop_front();
      ForEachTarget(graph.reverse(), u, [&](StepId v) {
        if (dist[v] < 0) {
          dist[v] = dist[u] + 1;
          goal[v] = goal[u];
          next[v] = u;
          queue.push_back(v);
        } else if (dist[v] == dist[u] + 1 && goal[u] < goal[v]) {
          goal[v] = goal[u];
          next[v] = u;
        }
      });
    }
    for (StepId s = 0; s < n; ++s) {
      if (dist[s] > 0 && entries_[s].source == PolicySource::kOwn) {
        auto [it, inserted] = own_next_.try_emplace(s, std::array<StepId, 2>{-1, -1});
        it->second[li] = next[s];
      }
      if (assigned[s] || dist[s] < 0) continue;
      entries_[s] = Entry{goal[s], next[s], dist[s], level, PolicySource::kGoal};
      assigned[s] = true;
    }
  }
}

PolicyDecision CachedSearch::PolicyFor(StepId step, Happening /*at*/) {
  PolicyDecision d;
  if (step < 0 || step >= static_cast<StepId>(entries_.size()) || !plan_->steps[step].active) {
    return d;
  }
  const Entry& e = entries_[step];
  d.policy = e.policy;
  d.source = e.source;
  if (e.source == PolicySource::kDefault) return d;
  d.goal = e.goal;
  d.goal_step = plan_->goals[e.goal].step;
  d.distance = e.distance;
  return d;
}

std::vector<StepId> CachedSearch::ExplainPath(StepId step, Happening at) {
  const PolicyDecision d = PolicyFor(step, at);
  if (d.source == PolicySource::kOwn) return {step};
  if (d.source != PolicySource::kGoal) return {};
  const int li = d.policy == Policy::kEarliestStart ? 0 : 1;
  std::vector<StepId> path;
  StepId s = step;
  while (s != -1 && static_cast<int32_t>(path.size()) <= d.distance) {
    path.push_back(s);
    if (s == d.goal_step) break;
    if (entries_[s].source == PolicySource::kOwn) {
      auto it = own_next_.find(s);
      s = it == own_next_.end() ? -1 : it->second[li];
    } else {
      s = entries_[s].next;
    }
  }
  return path;
}

size_t CachedSearch::MemoryBytes() const {
  // std::map node: the value plus about four pointers of tree bookkeeping.
  return sizeof(*this) + entries_.capacity() * sizeof(Entry) +
         own_next_.size() * (sizeof(StepId) + sizeof(std::array<StepId, 2>) + 4 * sizeof(void*));
}

}  // namespace sextant::executive
