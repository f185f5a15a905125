#include "planner/pop/schedule.h"

#include <algorithm>


namespace sextant::planner::pop {

std::vector<ScheduledAction> EarliestSchedule(const Plan& plan) {
  std::vector<ScheduledAction> out;
  for (const Step& s : plan.steps) {
    if (!s.active || s.kind != StepKind::kAction) continue;
    const Time start = plan.stn.lb(s.start);
    out.push_back({s.id, s.action, start, plan.stn.lb(s.end) - start});
  }
  std::stable_sort(out.begin(), out.end(), [](const ScheduledAction& a, const ScheduledAction& b) {
    return a.start != b.start ? a.start < b.start : a.step < b.step;
  });
  return out;
}

Time Makespan(const Plan& plan) {
  Time m = 0;
  for (const ScheduledAction& a : EarliestSchedule(plan)) m = std::max(m, a.start + a.duration);
  return m;
}

IpcPlan ToIpcPlan(const Plan& plan) {
  IpcPlan out;
  for (const ScheduledAction& a : EarliestSchedule(plan)) {
    out.actions.push_back({a.start, a.action, a.duration});
  }
  SortPlan(out);
  return out;
}

std::string FormatIpcPlan(const Plan& plan) { return WritePlan(*plan.task, ToIpcPlan(plan)); }

}  // namespace sextant::planner::pop
