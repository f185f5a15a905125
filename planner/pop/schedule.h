#ifndef SEXTANT_PLANNER_POP_SCHEDULE_H_
#define SEXTANT_PLANNER_POP_SCHEDULE_H_

// The earliest consistent schedule of a plan: every timepoint at its STN lower bound (the
// lower bounds of a consistent STN are themselves a solution), for export as an IPC plan.

#include <string>
#include <vector>

#include "planner/plan.h"
#include "planner/plan/ipc_plan.h"

namespace sextant::planner::pop {

struct ScheduledAction {
  StepId step = -1;
  ActionId action = -1;
  Time start = 0;     // ticks
  Time duration = 0;  // ticks
};

// Active action steps, by start time (then step id).
std::vector<ScheduledAction> EarliestSchedule(const Plan& plan);
// End of the last action in the earliest schedule (0 for an empty plan).
Time Makespan(const Plan& plan);

// The earliest schedule as an IPC plan (planner/plan/ipc_plan.h), sorted as the writer wants.
IpcPlan ToIpcPlan(const Plan& plan);
// "0.000: (go auv1 surface vent1) [60.000]" lines, one per scheduled action (exact times).
std::string FormatIpcPlan(const Plan& plan);

}  // namespace sextant::planner::pop

#endif  // SEXTANT_PLANNER_POP_SCHEDULE_H_
