#ifndef SEXTANT_PLANNER_REPLAN_STATE_H_
#define SEXTANT_PLANNER_REPLAN_STATE_H_

// The execution state of a partly executed plan, derived from the plan itself: executed
// timepoints sit at their observed times (the STN fixes them), every other timepoint at its
// earliest consistent time. From that schedule: the facts that hold at a time, which fact each
// of them came from (the causal-link producer a new step would use), and the steps under way.

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "planner/plan.h"
#include "planner/plan/validator.h"

namespace sextant::planner::replan {

// A fact observed true or false at a time; it overrides what the plan predicted from then on.
struct FactObservation {
  Time time = 0;
  FactId fact = -1;
  bool value = true;
};

// Where a fact's current value came from: a step's happening (the initial step for the initial
// state and for observed facts).
struct FactSource {
  StepId step = 0;
  Happening at = Happening::kStart;
};

struct PlanState {
  Time time = 0;
  std::vector<uint8_t> holds;         // per task fact
  std::vector<FactSource> source;     // per task fact: last adder if it holds, else last deleter
  std::vector<StepId> running;        // action steps started before `time` and not ended by it
  // Per task fluent: its value (Task::fluent_init, then every effect and level observation in
  // the schedule up to `time`); empty in a task without numbers.
  std::vector<double> values;
};

// The scheduled time of a timepoint: its observed time when executed, else its lower bound.
inline Time ScheduledTime(const Plan& plan, stn::TimepointId t) { return plan.stn.lb(t); }

// The state just after every happening scheduled at or before `time` (inclusive) or strictly
// before it (!inclusive), with the observations up to then applied after the happenings of the
// same time. Failed steps have no end effects.
PlanState StateAt(const Plan& plan, const std::vector<FactObservation>& observations, Time time,
                  bool inclusive);

// What the happenings executed exactly at `at` did to `fluent` (their numeric effects from the
// levels just before `at`); `ends_only`: the action ends only. A level reported at `at`
// includes the ends at `at`, not the starts (dispatched by the round that applies the report,
// after it).
double ExecutedChangeAt(const Plan& plan, FluentId fluent, Time at, bool ends_only);

// The validator's view of "now": the facts on the interval just before `now`, and the actions
// that started before `now` and have not ended (their end at its scheduled time). A step that
// failed at `now`, the moment it started, counts with its start effects (and no end).
ExecutionState CurrentExecutionState(const Plan& plan,
                                     const std::vector<FactObservation>& observations, Time now);

// The part of the plan still to start at `now` (action steps whose start is not before now,
// failed steps never), at its earliest schedule.
IpcPlan RemainingPlan(const Plan& plan, Time now);

// Validates the rest of the plan from the current state with the plan validator (its from-state
// mode), then checks every admitted goal: a goal without a deadline must hold at the end; a
// goal with one must hold at its goal step's scheduled time. "" when valid, else why.
absl::StatusOr<std::string> ValidateFromNow(const Plan& plan,
                                            const std::vector<FactObservation>& observations,
                                            Time now);

// A canonical text of everything in the plan (steps, links, goals, orderings, every timepoint's
// bounds and execution, every constraint, now, version): equal dumps, equal plans.
std::string CanonicalDump(const Plan& plan);

// Whether a goal is settled (achieved or its goal step executed): nothing can change it.
bool GoalSettled(const Plan& plan, const Goal& goal);

}  // namespace sextant::planner::replan

#endif  // SEXTANT_PLANNER_REPLAN_STATE_H_
