#ifndef SEXTANT_PLANNER_POP_LIFT_H_
#define SEXTANT_PLANNER_POP_LIFT_H_

// Lifting a sequence of happenings (what the forward search finds) into a partial-order plan:
// a step per action, goal and timed literal; for every condition a causal link from the latest
// earlier achiever; and only the orderings the sequence needs (those between happenings that
// touch a fact in conflicting ways: threat resolutions and mutual exclusions), plus durations,
// timed-literal times and goal windows. Goals of the task (at the end of the plan) become goal
// steps with the default window.

#include <vector>

#include "absl/status/statusor.h"
#include "planner/plan.h"
#include "planner/pop/compiled_task.h"

namespace sextant::planner::pop {

// INVALID_ARGUMENT when the sequence is not executable (a condition does not hold, an end
// without its start); FAILED_PRECONDITION when its timing is inconsistent.
// `text`: how the plan writes times (Plan::time_text).
absl::StatusOr<Plan> LiftToPlan(const CompiledTask& task, const std::vector<Op>& happenings,
                                const TimeText& text = {});

// A happening of an existing plan's step.
struct PlanHappening {
  StepId step = -1;
  Happening at = Happening::kStart;
};

// Adds the happenings `added` to `plan`, which already holds the happenings `prefix` (as the
// steps prefix_where): new steps, causal links from the latest achievers (old or new), the
// orderings the new happenings need, and end goals re-linked to their new last achievers. The
// task's window goals index the plan's goals as the caller compiled them. On error the plan may
// be partly changed: callers work on a copy.
absl::Status ExtendPlan(Plan& plan, const CompiledTask& task, const std::vector<Op>& prefix,
                        const std::vector<PlanHappening>& prefix_where,
                        const std::vector<Op>& added);

}  // namespace sextant::planner::pop

#endif  // SEXTANT_PLANNER_POP_LIFT_H_
