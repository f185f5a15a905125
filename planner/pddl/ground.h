#ifndef SEXTANT_PLANNER_PDDL_GROUND_H_
#define SEXTANT_PLANNER_PDDL_GROUND_H_

// Grounding: the checked lifted task to a Task of dense facts and ground durative actions.
//
// Static predicates (in no action effect and no timed literal) are compiled away. Actions are
// instantiated by binding parameters incrementally, joining the positive conditions against the
// facts known so far (static facts first) and checking static conditions and equalities as soon
// as their arguments are bound, inside a relaxed-reachability fixpoint (deletes ignored) over the facts of the initial state
// and the timed literals. Each durative action is split as in temporal relaxed planning: once
// its static and at-start conditions are reachable its at-start additions are (so that an action
// can support its own over-all / at-end conditions, or those of an action that runs during it);
// it is kept as a ground action once all its positive conditions are reachable too. So memory
// and time follow what is reachable, not the cross product of the parameter types.
//
// Durations are evaluated exactly and converted to integer ticks: at the caller's resolution,
// or (LoadOptions::resolution unset) at one chosen once every duration and timed-literal time
// is known, at which they are all whole ticks when that fits (planner/pddl/options.h). A ground
// action whose
// duration needs a function value that :init lacks, or evaluates to a negative, inconsistent or
// undefined value, is not applicable: it is dropped and counted in GroundStats.

#include "absl/status/statusor.h"
#include "planner/pddl/ast.h"
#include "planner/pddl/options.h"
#include "planner/task.h"

namespace sextant::planner::pddl {

absl::StatusOr<Task> Ground(const Domain& domain, const Problem& problem, const LoadOptions& options,
                            GroundStats* stats);

}  // namespace sextant::planner::pddl

#endif  // SEXTANT_PLANNER_PDDL_GROUND_H_
