#include "planner/replan/late_goals.h"

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "planner/pop/plan_builder.h"

namespace sextant::planner::replan {
namespace {

// The time of the timed literal whose step has timepoint `t` (its fixed time), else lb(t).
Time HappenedAt(const Plan& plan, stn::TimepointId t) {
  if (plan.stn.IsExecuted(t)) return plan.stn.lb(t);
  for (const Step& s : plan.steps) {
    if (s.active && s.kind == StepKind::kTimedLiteral && s.start == t) {
      return plan.task->timed_literals[s.timed_literal].time;
    }
  }
  return plan.stn.lb(t);
}

// "at 20:00: (not (mission-open))", "the end of (go auv1 vent1 surface)": the step a timepoint
// belongs to; "" for the origin or a timepoint of no step.
std::string NameOf(const Plan& plan, stn::TimepointId t) {
  if (t == stn::kOrigin) return "";
  for (const Step& s : plan.steps) {
    if (!s.active || (s.start != t && s.end != t)) continue;
    const std::string n = pop::StepName(plan, s.id);
    if (s.kind != StepKind::kAction) return n;
    return absl::StrCat(s.start == t ? "the start of " : "the end of ", n);
  }
  return "";
}

}  // namespace

LateEnd::LateEnd(const Plan& plan, StepId step, Time at)
    : step_(step), end_(plan.steps[step].end), at_(at) {
  for (const CausalLink& l : plan.links) {
    if (!l.active || l.producer != step || l.produced_at != Happening::kEnd) continue;
    const Step& c = plan.steps[l.consumer];
    if (c.kind == StepKind::kGoal && c.goal >= 0) served_.push_back(c.goal);
  }
}

void LateEnd::GivesWay(const Plan& plan, const stn::Constraint& k, stn::TimepointId other) {
  if (k.from != end_ && k.to != end_) return;
  const Time when = HappenedAt(plan, other);
  // end <= other + max (the end is `to`), or end <= other - min (the end is `from`).
  const Time by = k.to == end_ ? stn::AddTime(when, k.max)
                               : stn::AddTime(when, stn::NegateTime(k.min));
  if (by < at_ && by < deadline_) deadline_ = by, deadline_of_ = other;
}

std::vector<GoalId> LateEnd::FailGoals(Plan& plan) const {
  std::vector<GoalId> failed;
  if (deadline_ >= stn::kInfinity) return failed;
  const TimeText text = TimeTextOf(plan);
  const std::string name = pop::StepName(plan, step_);
  const std::string before = NameOf(plan, deadline_of_);
  for (GoalId g : served_) {
    Goal& goal = plan.goals[g];
    if (goal.status != GoalStatus::kAdmitted) continue;
    goal.status = GoalStatus::kFailed;
    goal.reason = absl::StrCat(
        "reached only at ", text.Time(at_), ", when ", name, " ended: ",
        text.Duration(at_ - deadline_), " after it had to end (by ", text.Time(deadline_),
        before.empty() ? "" : absl::StrCat(", before ", before), "); too late to count as achieved");
    failed.push_back(g);
  }
  return failed;
}

}  // namespace sextant::planner::replan
