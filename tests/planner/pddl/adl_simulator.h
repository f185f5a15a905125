#ifndef SEXTANT_TESTS_PLANNER_PDDL_ADL_SIMULATOR_H_
#define SEXTANT_TESTS_PLANNER_PDDL_ADL_SIMULATOR_H_

// An independent check of a temporal plan against the lifted ADL semantics (not the ground
// Task the front end compiles): actions are read by name only, formulas are evaluated
// directly on the state (quantifiers over the problem's objects), conditional effects are
// decided at their happenings. Happenings at one time are simultaneous: all their conditions
// are checked on the state before them, then deletes and adds apply (adds win). Over-all
// conditions are checked after every happening inside the action's interval, goals at the end.
// Two happenings at one time must not be mutex by VAL's rule, decided on the written formulas:
// one reads (every literal its condition mentions, quantifiers expanded, nothing decided away;
// a conditional effect's condition where it fires, or always for an at-start condition of an
// at-end effect) what the other adds or deletes, or adds what the other deletes.
// Timed initial literals are not simulated (the ADL examples have none).

#include <string>
#include <vector>

#include "planner/pddl/ast.h"
#include "planner/task.h"

namespace sextant::planner::pddl::testing {

struct NamedStep {
  Time start = 0;
  Time duration = 0;
  std::string schema;
  std::vector<std::string> args;
};

// "" if the plan is valid, else what fails first and when.
std::string SimulateAdlPlan(const Domain& domain, const Problem& problem, const std::vector<NamedStep>& plan);

}  // namespace sextant::planner::pddl::testing

#endif  // SEXTANT_TESTS_PLANNER_PDDL_ADL_SIMULATOR_H_
