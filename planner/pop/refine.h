#ifndef SEXTANT_PLANNER_POP_REFINE_H_
#define SEXTANT_PLANNER_POP_REFINE_H_

// Adding one goal to an existing plan by refinement, keeping every step, link and ordering:
//  1. reuse a producer already in the plan: a happening that makes the goal's fact true, linked
//     to a new goal step in the goal's window, with every threat promoted or demoted in the STN;
//  2. else insert steps: a forward search from the state the plan leaves (its happenings in
//     earliest-schedule order as the search's prefix), whose new happenings are added as steps
//     ordered only after the old happenings they interfere with.
// Transactional: on any outcome but kSolved the plan is exactly as it was.

#include <string>

#include "absl/status/statusor.h"
#include "planner/plan.h"
#include "planner/pop/planner.h"
#include "planner/pop/search.h"

namespace sextant::planner::pop {

struct RefineResult {
  Outcome outcome = Outcome::kUnsolvable;
  std::string reason;           // why not admitted
  GoalId goal = -1;             // the admitted goal
  bool reused_producer = false;  // no step added: an existing happening provides the fact
  int32_t steps_added = 0;
  SearchStats stats;            // of the insertion search, when it ran
};

// INVALID_ARGUMENT for a malformed goal (unknown fact, empty window) or a plan that is not
// one this planner can extend.
absl::StatusOr<RefineResult> AddGoalByRefinement(Plan& plan, Goal goal,
                                                 const SearchOptions& options = {});

}  // namespace sextant::planner::pop

#endif  // SEXTANT_PLANNER_POP_REFINE_H_
