#ifndef SEXTANT_PLANNER_PDDL_OPTIONS_H_
#define SEXTANT_PLANNER_PDDL_OPTIONS_H_

// Options of the PDDL front end and the statistics it reports.

#include <cstdint>

#include "stn/time.h"

namespace sextant::planner::pddl {

// What to do with a duration that is not a whole number of ticks (e.g. 10/3 time units).
enum class InexactDuration {
  kRefuse,  // the load fails with an error naming the action, the value and the place
  kRound,   // (= ?duration e): nearest tick; (<= ...): floor; (>= ...): ceiling. Counted in stats.
};

struct LoadOptions {
  // Ticks per PDDL time unit. 1000 makes the usual PDDL epsilon 0.001 exactly one tick.
  stn::Time resolution = 1000;
  InexactDuration inexact_durations = InexactDuration::kRefuse;
  // Bounds that make hostile or accidental blow-ups fail with ResourceExhausted instead of
  // exhausting memory or time.
  int64_t max_ground_actions = 5'000'000;
  int64_t max_facts = 5'000'000;
  int64_t max_binding_steps = 200'000'000;  // candidate bindings tried by the grounder
};

struct GroundStats {
  int64_t lifted_actions = 0;        // durative-action schemas in the domain
  int64_t ground_actions = 0;        // in the task
  int64_t facts = 0;                 // in the task
  int64_t static_facts = 0;          // true facts of static predicates, compiled away
  int64_t static_predicates = 0;
  int64_t relaxed_rounds = 0;        // rounds of the reachability fixpoint
  int64_t binding_steps = 0;         // candidate bindings tried
  int64_t dropped_missing_function = 0;     // duration needs a function value :init lacks
  int64_t dropped_negative_duration = 0;    // computed duration < 0
  int64_t dropped_invalid_duration = 0;     // division by zero, overflow, min > max
  int64_t rounded_durations = 0;     // with InexactDuration::kRound
  int64_t unreachable_goals = 0;     // goal facts no action can make true
  double parse_seconds = 0;
  double ground_seconds = 0;
};

}  // namespace sextant::planner::pddl

#endif  // SEXTANT_PLANNER_PDDL_OPTIONS_H_
