#ifndef SEXTANT_PLANNER_REPLAN_LEVELS_H_
#define SEXTANT_PLANNER_REPLAN_LEVELS_H_

// What a plan under execution does to its resources (issue 24): for each numeric fluent, the
// level now, the envelope of its level from now on over every schedule the plan's STN allows
// (stn/resource_envelope.h), and the level the plan leaves at its end. The changes are the
// numeric effects of the happenings still to come, with the amounts they have in the earliest
// schedule (the planner orders every change of one fluent, so each amount is the same in every
// schedule; only when it happens varies).

#include <vector>

#include "planner/plan.h"
#include "stn/resource_envelope.h"

namespace sextant::planner::replan {

// One numeric effect still to come: the step's happening and what it does to the fluent.
struct LevelChange {
  StepId step = -1;
  Happening at = Happening::kStart;
  FluentId fluent = 0;
  double amount = 0;  // the level after minus the level before, in the earliest schedule
  // With consumption nature picks (Task::consumption_spread): `amount` is the most the step
  // can draw, `least` the least, `nominal` what the domain says; all equal otherwise.
  double least = 0;
  double nominal = 0;
};

struct ResourceProfile {
  FluentId fluent = 0;
  double now = 0;         // the level at `now`: what has happened, none of what is to come
  double at_end = 0;      // after every change of the plan (earliest schedule)
  // Over every schedule and every consumption in its bounds (min_level: each step drawing its
  // most, max_level: its least); `exact` false when some change may happen at no bounded time
  // (its step has no deadline at all): the envelope is then that of the earliest schedule.
  stn::Envelope envelope;
  bool exact = true;
  double reserve = 0;     // Task::reserves, when has_reserve
  bool has_reserve = false;
};

// The changes of every happening not executed and scheduled at or after `now` of the plan's active action steps
// (a failed step's end changes nothing), in schedule order.
std::vector<LevelChange> LevelChanges(const Plan& plan, Time now);

// One profile per fluent of the task, in fluent order; empty for a task without numbers.
std::vector<ResourceProfile> ResourceProfiles(const Plan& plan, Time now);

}  // namespace sextant::planner::replan

#endif  // SEXTANT_PLANNER_REPLAN_LEVELS_H_
