#ifndef SEXTANT_PLANNER_REPLAN_LATE_GOALS_H_
#define SEXTANT_PLANNER_REPLAN_LATE_GOALS_H_

// Goals reached too late (issue 26, section 3). A goal is achieved only within its window and
// before the deadlines its plan keeps, the mission's close among them. An action's end that is
// recorded after such a deadline had already passed (a return under way when the mission
// closed at 20:00 that ends at 20:05: Mission::ObserveStep lets the constraints it breaks give
// way) did not achieve in time the goals it was to achieve: they are FAILED, saying when they
// were reached and how late.

#include <string>
#include <vector>

#include "planner/plan.h"

namespace sextant::planner::replan {

class LateEnd {
 public:
  // For the end of `step` observed at `at`: the goals linked from it into their goal steps
  // (read before the plan's rest is taken out).
  LateEnd(const Plan& plan, StepId step, Time at);

  // A constraint between the end and `other`, a timepoint that has happened (executed, or a
  // timed literal whose time is past) and that gives way: the latest time it allowed the end,
  // when that is before `at`, is a deadline the end ran past (the earliest one is kept).
  void GivesWay(const Plan& plan, const stn::Constraint& k, stn::TimepointId other);

  // Fails the goals the end was to achieve that are still admitted (when it ran past a
  // deadline): status kFailed with the reason. Returns them.
  std::vector<GoalId> FailGoals(Plan& plan) const;

 private:
  StepId step_;
  stn::TimepointId end_;
  Time at_;
  std::vector<GoalId> served_;
  Time deadline_ = stn::kInfinity;
  stn::TimepointId deadline_of_ = stn::kOrigin;
};

}  // namespace sextant::planner::replan

#endif  // SEXTANT_PLANNER_REPLAN_LATE_GOALS_H_
