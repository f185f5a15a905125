#ifndef SEXTANT_PLANNER_PDDL3_PDDL3_H_
#define SEXTANT_PLANNER_PDDL3_PDDL3_H_

// PDDL3 preferences and trajectory constraints by compilation (planner/pddl3/README.md):
//
//   pddl::Pddl3Spec spec;
//   absl::StatusOr<Task> task = pddl::LoadTaskFromFilesWithPddl3("d.pddl", "p.pddl", &spec);
//   absl::StatusOr<SoftSolveResult> r = SolveWithPreferences(*task, spec, options);
//
// CompilePddl3 turns the hard constraints and the chosen preferences into the Task itself:
// monitoring facts, timed literals that mark the constraint's times, conditions and (through
// action variants with the same name) conditional monitoring effects, and goals; actions that
// would break an `always` are removed. Every plan of the compiled task satisfies what was
// compiled (sound, for PDDL 2.1 temporal plans); the compilation is exact for the kinds whose
// reading planner/pddl3/README.md does not call stricter.
//
// ViolatedConstraints judges a plan of the original task against the constraints on its own
// trajectory (the state after every distinct happening time), independently of the
// compilation: `sextant validate` uses it, `sextant solve` reports the preferences a plan
// violates with it.

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "planner/pddl/pddl3_spec.h"
#include "planner/plan.h"
#include "planner/plan/ipc_plan.h"
#include "planner/pop/planner.h"
#include "planner/task.h"

namespace sextant::planner::pddl3 {

struct CompiledPddl3 {
  Task task;
  // Non-empty when a compiled constraint can never be met (an `always` false at the start, a
  // `sometime` of a fact that never changes and is false, ...): the reason, with its place.
  std::string impossible;
};

// `enabled[i]`: compile spec.constraints[i] (a hard constraint is compiled whatever it says).
// kResourceExhausted when an action would need more than 256 variants.
absl::StatusOr<CompiledPddl3> CompilePddl3(const Task& task, const pddl::Pddl3Spec& spec,
                                           const std::vector<bool>& enabled);

// The indices of the constraints (hard and preferences) the plan violates. `plan` names actions
// of `task` (any ADL variant: the one that applies is chosen as the validator does).
std::vector<int> ViolatedConstraints(const Task& task, const pddl::Pddl3Spec& spec, const IpcPlan& plan);

struct SoftSolveResult {
  pop::SolveResult result;          // the plan (of `compiled`), or why not
  std::shared_ptr<const Task> compiled;
  IpcPlan plan;                     // kSolved: the plan, naming actions of the original task
  std::vector<int> violated;        // kSolved: preferences the plan violates (indices)
  double violated_weight = 0;
  int attempts = 0;                 // searches run
  std::vector<std::string> notes;   // one line per attempt: what was tried, the outcome
};

// Weighted soft goals, greedily (planner/pddl3/README.md, "Weights"): one search with every
// preference; if it finds no plan, the hard constraints alone, then each preference from the
// heaviest down kept if a plan is still found with it. Each search gets an equal share of what
// is left of the time and expansion budgets, the first a half. Outcomes are those of the last
// search that decided: kUnsolvable only when the hard part alone is proven unsolvable.
absl::StatusOr<SoftSolveResult> SolveWithPreferences(const Task& task, const pddl::Pddl3Spec& spec,
                                                     const pop::SolveOptions& options);

}  // namespace sextant::planner::pddl3

#endif  // SEXTANT_PLANNER_PDDL3_PDDL3_H_
