#ifndef SEXTANT_PLANNER_PDDL_ADL_PARSER_H_
#define SEXTANT_PLANNER_PDDL_ADL_PARSER_H_

// Checking the ADL parts of a durative action: goal descriptions with and / or / not / imply /
// forall / exists (put into negation normal form here, so that the grounder only sees
// literals under and / or / forall / exists), and effects with forall and when.

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "planner/pddl/ast.h"
#include "planner/pddl/check_common.h"
#include "planner/pddl/sexpr.h"

namespace sextant::planner::pddl {

// The variables of one action: its parameters, then every quantified variable in the order
// met. A quantifier's variables leave the scope when it closes (their names become "", which
// no term matches) but keep their ids, so that ids are unique within the action. The Scope
// passed alongside must point at `names` and `types`.
struct ActionVars {
  std::vector<std::string> names;
  std::vector<TypeSet> types;
};

// A goal description; `positive` false parses its negation (not pushed inwards: and <-> or,
// forall <-> exists, imply a b = or (not a) b). Refuses what is outside ADL with the feature's
// name and place: numeric comparisons, preferences.
absl::StatusOr<Formula> ParseFormula(const Scope& scope, ActionVars* vars, const SExpr& e, bool positive);

// An effect. `time` 0 / 1: inside (at start ...) / (at end ...), where a `when` condition is
// checked at that happening; -1: at the top of :effect, where a PDDL 2.1 `forall` or
// `(when (at start c) (at end e))` may wrap timed effects.
absl::StatusOr<EffectTree> ParseEffectTree(const Scope& scope, ActionVars* vars, const SExpr& e, int time);

}  // namespace sextant::planner::pddl

#endif  // SEXTANT_PLANNER_PDDL_ADL_PARSER_H_
