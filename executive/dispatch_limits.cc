#include "executive/dispatch_limits.h"

#include <algorithm>
#include <utility>

#include "planner/uncertainty.h"

namespace sextant::executive {

void DispatchLimits::Reset(const planner::Plan& plan, stn::Time observation_delay,
                           bool fold_executed, bool incremental) {
  links_ = planner::ContingentLinks(plan);
  observation_delay_ = observation_delay;
  fold_executed_ = fold_executed;
  incremental_ = incremental;
  // memo_ is kept: the new version's first check takes what the change left as it was.
  dirty_ = true;
  controllable_ = false;
  problem_.clear();
}

bool DispatchLimits::Active(const planner::Plan& plan) {
  if (links_.empty()) return false;
  if (dirty_) Refresh(plan);
  return controllable_;
}

void DispatchLimits::Refresh(const planner::Plan& plan) {
  dirty_ = false;
  // From the plan as it stands: ends observed since are facts now, and a step running past
  // its bounds is checked as ending now (planner::ContingentLinks).
  links_ = planner::ContingentLinks(plan);
  controllable_ = false;
  if (links_.empty()) return;
  ++checks_;
  stn::DcOptions options;
  options.reaction_delay = observation_delay_;
  options.fold_executed = fold_executed_;
  absl::StatusOr<stn::DcResult> r = stn::CheckDynamicControllability(
      plan.stn, links_, options, incremental_ ? &memo_ : nullptr);
  reused_ += memo_.reused;
  rerun_ += memo_.rerun;
  if (!r.ok()) {
    problem_ = std::string(r.status().message());
    return;
  }
  if (!r->controllable) {
    problem_ = r->message;
    return;
  }
  problem_.clear();
  result_ = *std::move(r);
  controllable_ = true;
  const int32_t n = plan.stn.num_timepoints();
  wait_begin_.assign(static_cast<size_t>(n) + 1, 0);
  for (const stn::Wait& w : result_.waits) {
    if (w.waiter >= 0 && w.waiter < n) ++wait_begin_[w.waiter + 1];
  }
  for (int32_t i = 0; i < n; ++i) wait_begin_[i + 1] += wait_begin_[i];
}

stn::Time DispatchLimits::Earliest(stn::TimepointId t) const {
  if (!controllable_ || t < 0 || t >= static_cast<stn::TimepointId>(result_.earliest.size())) {
    return -stn::kInfinity;
  }
  return result_.earliest[t];
}

stn::Time DispatchLimits::Latest(stn::TimepointId t) const {
  if (!controllable_ || t < 0 || t >= static_cast<stn::TimepointId>(result_.latest.size())) {
    return stn::kInfinity;
  }
  return result_.latest[t];
}

DispatchLimits::Hold DispatchLimits::WaitOf(const planner::Plan& plan,
                                            stn::TimepointId t) const {
  Hold hold;
  if (!controllable_ || t < 0 || t + 1 >= static_cast<stn::TimepointId>(wait_begin_.size())) {
    return hold;
  }
  for (int32_t i = wait_begin_[t]; i < wait_begin_[t + 1]; ++i) {
    const stn::Wait& w = result_.waits[i];
    if (w.link < 0 || w.link >= static_cast<int32_t>(links_.size())) continue;
    const stn::ContingentLink& l = links_[w.link];
    if (plan.stn.IsExecuted(l.contingent)) continue;  // observed: the wait is over
    const stn::Time until = plan.stn.IsExecuted(l.activation)
                                ? stn::AddTime(plan.stn.lb(l.activation), w.delay)
                                : stn::kInfinity;
    if (until > hold.until) {
      hold.until = until;
      hold.contingent = l.contingent;
    }
  }
  return hold;
}

DispatchLimits::State DispatchLimits::ExportState() const {
  State s;
  s.links = links_;
  s.observation_delay = observation_delay_;
  s.dirty = dirty_;
  s.controllable = controllable_;
  s.problem = problem_;
  s.earliest = result_.earliest;
  s.latest = result_.latest;
  s.waits = result_.waits;
  s.wait_begin = wait_begin_;
  s.checks = checks_;
  return s;
}

void DispatchLimits::ImportState(State s) {
  memo_ = stn::DcMemo{};
  links_ = std::move(s.links);
  observation_delay_ = s.observation_delay;
  dirty_ = s.dirty;
  controllable_ = s.controllable;
  problem_ = std::move(s.problem);
  result_ = stn::DcResult{};
  result_.controllable = controllable_;
  result_.earliest = std::move(s.earliest);
  result_.latest = std::move(s.latest);
  result_.waits = std::move(s.waits);
  wait_begin_ = std::move(s.wait_begin);
  checks_ = s.checks;
}

}  // namespace sextant::executive
