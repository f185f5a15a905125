#include "planner/plan.h"

#include <string>

#include "absl/strings/str_cat.h"

namespace sextant::planner {

void MarkAchieved(Plan& plan, GoalId goal, Time at) {
  if (goal < 0 || goal >= static_cast<GoalId>(plan.goals.size())) return;
  Goal& g = plan.goals[goal];
  if (g.status == GoalStatus::kAchieved) return;
  g.status = GoalStatus::kAchieved;
  if (g.missed_deadline < stn::kInfinity && at > g.missed_deadline) {
    const TimeText text = TimeTextOf(plan);
    g.reason = absl::StrCat("achieved late: at ", text.Time(at), ", ",
                            text.Duration(at - g.missed_deadline), " after its deadline ",
                            text.Time(g.missed_deadline),
                            g.reason.empty() ? "" : absl::StrCat(" (", g.reason, ")"));
  }
}

}  // namespace sextant::planner
