#include "planner/plan.h"

#include <algorithm>
#include <string>

#include "absl/strings/str_cat.h"

namespace sextant::planner {

void MarkAchieved(Plan& plan, GoalId goal, Time at) {
  if (goal < 0 || goal >= static_cast<GoalId>(plan.goals.size())) return;
  Goal& g = plan.goals[goal];
  if (g.status == GoalStatus::kAchieved) return;
  g.status = GoalStatus::kAchieved;
  if (g.missed_deadline >= stn::kInfinity) return;
  // When its fact was established: the latest executed producer linked into its goal step (a
  // goal without a deadline is settled only at the mission's end, long after).
  Time reached = -stn::kInfinity;
  for (const CausalLink& l : plan.links) {
    if (!l.active || l.consumer != g.step || l.producer < 0) continue;
    const Step& p = plan.steps[l.producer];
    const stn::TimepointId t = l.produced_at == Happening::kStart ? p.start : p.end;
    if (plan.stn.IsExecuted(t)) reached = std::max(reached, plan.stn.lb(t));
  }
  if (reached <= -stn::kInfinity) reached = at;
  if (reached <= g.missed_deadline) return;
  const TimeText text = TimeTextOf(plan);
  g.reason = absl::StrCat("achieved late: at ", text.Time(reached), ", ",
                          text.Duration(reached - g.missed_deadline), " after its deadline ",
                          text.Time(g.missed_deadline),
                          g.reason.empty() ? "" : absl::StrCat(" (", g.reason, ")"));
}

}  // namespace sextant::planner
