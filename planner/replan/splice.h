#ifndef SEXTANT_PLANNER_REPLAN_SPLICE_H_
#define SEXTANT_PLANNER_REPLAN_SPLICE_H_

// The plan-editing moves of the replanner, each on a plan the caller may throw away (the
// mission editor works on a copy and commits only what succeeds):
//  - reuse: support a goal from a happening already in the plan (a causal link, protected);
//  - splice: plan from the state at a cut with the forward search for the goals and for the
//    facts that later steps need from before the cut, and weave the sub-plan in (its steps,
//    links, orderings), protecting every link against every new threat, keeping interfering
//    happenings epsilon apart, and re-linking a later consumer to the sub-plan's achiever when
//    a link cannot be protected;
//  - remove steps (and the constraints and links that touch them).

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "planner/plan.h"
#include "planner/replan/state.h"

namespace sextant::planner::replan {

struct SpliceOptions {
  int64_t max_expansions = 20000;   // per sub-search
  double time_limit_seconds = 2.0;  // per sub-search
};

// A goal step for plans.goals[goal] (which has none): start in its window, end min_duration
// later. FAILED_PRECONDITION when the window does not fit.
absl::Status AttachGoalStep(Plan& plan, GoalId goal);

// Links goal's step to an existing happening that produces its fact, trying producers in order
// of their scheduled time, and protects the link. FAILED_PRECONDITION when none fits.
absl::Status ReuseProducer(Plan& plan, GoalId goal);

// Times at or after `now` where no action is under way in the earliest schedule: now (when
// quiescent) and the ends of actions, ascending.
std::vector<Time> QuiescentCuts(const Plan& plan, Time now);

// Orders cuts for a goal: first those where an achiever of the goal's fact has the most of its
// start conditions already true (in the earliest schedule), earliest first among equals. One
// sweep over the schedule; a heuristic only: every cut is still checked by SpliceAt.
std::vector<Time> RankCuts(const Plan& plan, const std::vector<Time>& cuts, const Goal& goal);

// A step that the current edit took out of the plan (RemoveSteps) to plan that part again,
// with the time it was scheduled to start just before: the sub-plan that replaces it may take
// it back (SpliceAt), so that a step which stays keeps its id (a vehicle bridge names steps by
// id in what it reports).
struct TakenOut {
  StepId step = -1;
  Time start = 0;
};

// `steps` with their scheduled starts; call it before removing them (their bounds go then).
std::vector<TakenOut> WithScheduledStarts(const Plan& plan, const std::vector<StepId>& steps);

// Plans from the state at `cut` for `goals` (entries of plan.goals without a goal step, given
// steps here) and splices the sub-plan in. FAILED_PRECONDITION with the reason on failure (the
// plan is then partly edited: discard it). `expanded` (optional): incremented by the search
// expansions made (also on failure), so a caller can share one budget across several calls.
// `reusable` (optional): steps taken out by this edit, still inactive. A sub-plan action step
// takes back, instead of a new id, the first of them (in the order they were scheduled) for
// the same ground action not yet taken, sub-plan steps taken in the order of their start (the
// k-th step of an action in the new rest is the k-th one of the old rest); a goal's new step
// takes back that goal's old one. A step taken back is active again with new timepoints (its
// old ones stay unconstrained and unused) and its old links stay removed.
absl::Status SpliceAt(Plan& plan, const std::vector<FactObservation>& observations, Time cut,
                      const std::vector<GoalId>& goals, const SpliceOptions& options,
                      int64_t* expanded = nullptr,
                      const std::vector<TakenOut>* reusable = nullptr);

// Deactivates the steps, their links, and every STN constraint on their timepoints. Executed
// happenings are never removed: INVALID_ARGUMENT.
absl::Status RemoveSteps(Plan& plan, const std::vector<StepId>& steps);

// Action steps not yet started that no goal in `keep` depends on through causal links.
std::vector<StepId> StepsServingNone(const Plan& plan);

// Goals with status kAdmitted that an edit must keep meeting (not settled).
std::vector<GoalId> OpenGoals(const Plan& plan);

// Whether a goal holds "at the end" (no deadline): its link may not be protected by moving a
// threat after it.
bool IsEndGoal(const Goal& goal);

}  // namespace sextant::planner::replan

#endif  // SEXTANT_PLANNER_REPLAN_SPLICE_H_
