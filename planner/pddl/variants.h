#ifndef SEXTANT_PLANNER_PDDL_VARIANTS_H_
#define SEXTANT_PLANNER_PDDL_VARIANTS_H_

// Which compiled variant of an ADL action a plan uses. The front end splits an ADL action into
// ground actions with the same name and arguments (planner/pddl/README.md, "ADL"), so a plan
// read as text (planner/plan/plan_reader.h) names the action, not the variant. ChooseVariants
// executes the plan (PDDL 2.1 happenings, as planner/plan/validator.h does) and picks, for each
// plan action, the variant whose conditions hold where it runs: at its start, then over its
// interval, then at its end. Variants that pass the start conditions have the same at-start
// effects (they differ in conditions decided there, or in at-end ones), so the choice can be
// made as the plan runs. The validator then judges the plan with these variants; where none
// fits, the first is kept and the validator reports what fails.

#include <vector>

#include "planner/task.h"

namespace sextant::planner::pddl {

struct PlannedAction {
  Time start = 0;
  Time duration = 0;
  ActionId action = -1;  // any variant of the action
};

// The variant for each plan action, in plan order; an action without variants keeps its id.
std::vector<ActionId> ChooseVariants(const Task& task, const std::vector<PlannedAction>& plan);

}  // namespace sextant::planner::pddl

#endif  // SEXTANT_PLANNER_PDDL_VARIANTS_H_
