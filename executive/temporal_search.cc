#include "executive/temporal_search.h"

#include <algorithm>
#include <deque>

#include "executive/causal_graph.h"

namespace sextant::executive {

void TemporalSearch::Bind(const planner::Plan* plan) {
  plan_ = plan;
  causal_.Bind(plan);
  early_.clear();
  owner_.clear();
  label_.clear();
  seen_stamp_.clear();
  stamp_ = 0;
  ticked_ = false;
  if (plan == nullptr) return;

  const int32_t num_tp = plan->stn.num_timepoints();
  owner_.assign(static_cast<size_t>(num_tp), -1);
  for (const planner::Step& s : plan->steps) {
    if (!s.active) continue;
    if (s.start >= 0 && s.start < num_tp && s.start != stn::kOrigin) owner_[s.start] = s.id;
    if (s.end >= 0 && s.end < num_tp && s.end != stn::kOrigin) owner_[s.end] = s.id;
  }
  label_.assign(static_cast<size_t>(num_tp), -1);
  seen_stamp_.assign(static_cast<size_t>(num_tp), 0);

  const CausalGraph graph(*plan);
  const int32_t n = graph.num_steps();
  const size_t words = (static_cast<size_t>(n) + 63) / 64;
  std::vector<std::pair<GoalId, StepId>> goals;
  for (StepId s = 0; s < n; ++s) {
    if (OwnPolicy(*plan, s) == Policy::kEarliestStart) goals.emplace_back(plan->steps[s].goal, s);
  }
  std::sort(goals.begin(), goals.end());
  std::deque<StepId> queue;
  for (const auto& [g, gs] : goals) {
    EarlyGoal eg{g, gs, plan->steps[gs].start, std::vector<uint64_t>(words, 0)};
    auto mark = [&eg](StepId s) { eg.ancestors[static_cast<size_t>(s) >> 6] |= uint64_t{1} << (s & 63); };
    mark(gs);
    queue.push_back(gs);
    while (!queue.empty()) {
      const StepId u = queue.front();
      queue.pop_front();
      ForEachTarget(graph.reverse(), u, [&](StepId v) {
        if (IsAncestor(eg, v)) return;
        mark(v);
        queue.push_back(v);
      });
    }
    early_.push_back(std::move(eg));
  }
}

template <typename Visit>
void TemporalSearch::WalkTight(const EarlyGoal& g, Visit visit) {
  const stn::Network& net = plan_->stn;
  if (g.start < 0 || g.start >= net.num_timepoints() || net.IsExecuted(g.start)) return;
  ++stamp_;
  stack_.clear();
  stack_.push_back(g.start);
  seen_stamp_[g.start] = stamp_;
  visit(g.start, stn::TimepointId{-1});
  // Depth-first over supports; the order only matters for which parent an explanation shows.
  while (!stack_.empty()) {
    const stn::TimepointId t = stack_.back();
    stack_.pop_back();
    for (const stn::Support& sup : net.LowerBoundSupport(t)) {
      const stn::TimepointId u = sup.other;
      if (u == stn::kOrigin || u < 0 || u >= net.num_timepoints()) continue;
      if (seen_stamp_[u] == stamp_) continue;
      seen_stamp_[u] = stamp_;
      if (net.IsExecuted(u)) continue;  // its lb is its execution: nothing earlier waits on it
      if (!visit(u, t)) return;
      stack_.push_back(u);
    }
  }
}

void TemporalSearch::BeginTick() {
  ticked_ = true;
  if (plan_ == nullptr) return;
  std::fill(label_.begin(), label_.end(), -1);
  for (size_t i = 0; i < early_.size(); ++i) {
    const EarlyGoal& g = early_[i];
    WalkTight(g, [&](stn::TimepointId t, stn::TimepointId /*parent*/) {
      const StepId s = owner_[t];
      if (label_[t] < 0 && s >= 0 && IsAncestor(g, s)) label_[t] = static_cast<int32_t>(i);
      return true;
    });
  }
}

stn::TimepointId TemporalSearch::TimepointOf(StepId step, Happening at) const {
  const planner::Step& s = plan_->steps[step];
  return at == Happening::kStart ? s.start : s.end;
}

PolicyDecision TemporalSearch::PolicyFor(StepId step, Happening at) {
  if (plan_ == nullptr || step < 0 || step >= static_cast<StepId>(plan_->steps.size()) ||
      !plan_->steps[step].active) {
    return PolicyDecision{};
  }
  if (!ticked_) BeginTick();  // asked before the first tick: use the bounds as they are
  PolicyDecision d = causal_.PolicyFor(step, at);
  if (d.source == PolicySource::kOwn) return d;
  const stn::TimepointId tp = TimepointOf(step, at);
  if (tp >= 0 && tp < static_cast<stn::TimepointId>(label_.size()) && label_[tp] >= 0) {
    const EarlyGoal& g = early_[static_cast<size_t>(label_[tp])];
    PolicyDecision t;
    t.policy = Policy::kEarliestStart;
    t.source = PolicySource::kTight;
    t.goal = g.goal;
    t.goal_step = g.step;
    t.distance = d.goal == g.goal ? d.distance : 0;
    return t;
  }
  if (d.policy == Policy::kEarliestStart) {
    d.policy = Policy::kLatestStart;
    d.source = PolicySource::kNotTight;
  }
  return d;
}

std::vector<StepId> TemporalSearch::ExplainPath(StepId step, Happening at) {
  const PolicyDecision d = PolicyFor(step, at);
  if (d.source != PolicySource::kTight) return causal_.ExplainPath(step, at);
  // Walk again for this goal only, recording parents, and read the chain from the timepoint up
  // to the goal's start as the steps it passes through.
  const stn::TimepointId target = TimepointOf(step, at);
  std::vector<stn::TimepointId> parent(owner_.size(), -1);
  bool found = false;
  for (const EarlyGoal& g : early_) {
    if (g.goal != d.goal) continue;
    WalkTight(g, [&](stn::TimepointId t, stn::TimepointId p) {
      parent[t] = p;
      if (t == target) {
        found = true;
        return false;
      }
      return true;
    });
  }
  std::vector<StepId> path;
  if (!found) return path;
  for (stn::TimepointId t = target; t != -1; t = parent[t]) {
    const StepId s = owner_[t];
    if (s >= 0 && (path.empty() || path.back() != s)) path.push_back(s);
  }
  return path;
}

size_t TemporalSearch::MemoryBytes() const {
  size_t bytes = sizeof(*this) + causal_.MemoryBytes() + owner_.capacity() * sizeof(StepId) +
                 label_.capacity() * sizeof(int32_t) + seen_stamp_.capacity() * sizeof(int32_t) +
                 stack_.capacity() * sizeof(stn::TimepointId);
  for (const EarlyGoal& g : early_) bytes += sizeof(g) + g.ancestors.capacity() * sizeof(uint64_t);
  return bytes;
}

}  // namespace sextant::executive
