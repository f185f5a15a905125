#ifndef SEXTANT_PLANNER_POP_PLANNER_H_
#define SEXTANT_PLANNER_POP_PLANNER_H_

// The planner's front door: plan a task (and optional goals with time windows) from its initial
// state into a partial-order plan, with the outcome as a value.

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "planner/plan.h"
#include "planner/pop/compiled_task.h"
#include "planner/pop/search.h"

namespace sextant::planner::pop {

enum class Outcome { kSolved, kUnsolvable, kBudgetExhausted, kCancelled };
std::string OutcomeName(Outcome outcome);

struct SolveOptions {
  SearchOptions search;
  std::vector<WindowGoal> window_goals;  // besides the task's own (end-of-plan) goals
  // How the plan's labels, reasons and explanations write times (Plan::time_text): a
  // mission's clock; unset, PDDL time units.
  TimeText time_text;
};

struct SolveResult {
  Outcome outcome = Outcome::kUnsolvable;
  std::string reason;  // why not solved
  Plan plan;           // kSolved: the partial-order plan
  Time makespan = 0;   // kSolved: end of the last action in the earliest schedule
  SearchStats stats;
};

// Errors (INVALID_ARGUMENT) only for malformed input; "no plan" is an outcome.
absl::StatusOr<SolveResult> Solve(std::shared_ptr<const Task> task, const SolveOptions& options);

}  // namespace sextant::planner::pop

#endif  // SEXTANT_PLANNER_POP_PLANNER_H_
