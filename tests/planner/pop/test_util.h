#ifndef SEXTANT_TESTS_PLANNER_POP_TEST_UTIL_H_
#define SEXTANT_TESTS_PLANNER_POP_TEST_UTIL_H_

#include <memory>
#include <string>

#include "planner/plan.h"
#include "planner/pop/planner.h"
#include "planner/task.h"

namespace sextant::planner::pop::testing {

// The examples' time unit in STN units.
inline constexpr stn::Time kMinute = 1000;

// Loads examples/<dir>/<domain> and <problem> from the source tree; fails the test if it cannot.
std::shared_ptr<const Task> LoadExample(const std::string& dir, const std::string& problem,
                                        const std::string& domain = "domain.pddl");

// Solves, and when solved checks the plan: validated by the plan validator, every causal link
// protected in the STN, no inactive or dangling ids. Returns the result.
SolveResult SolveChecked(std::shared_ptr<const Task> task, SolveOptions options = {});

// The validator's verdict on the plan's earliest schedule ("" when valid).
std::string ValidationError(const Plan& plan);

// Fact id by its printed name, e.g. "(at auv1 vent2)"; -1 if none.
FactId FindFact(const Task& task, const std::string& name);
// The first active action step whose printed action starts with `prefix`; -1 if none.
StepId FindStep(const Plan& plan, const std::string& prefix, int skip = 0);

}  // namespace sextant::planner::pop::testing

#endif  // SEXTANT_TESTS_PLANNER_POP_TEST_UTIL_H_
