#ifndef SEXTANT_PLANNER_PDDL_PDDL3_SPEC_H_
#define SEXTANT_PLANNER_PDDL_PDDL3_SPEC_H_

// PDDL3 goal preferences and trajectory constraints of a problem, resolved against its ground
// Task: what planner/pddl3 compiles into the Task and checks plans against
// (planner/pddl3/README.md). Filled by LoadTaskWithPddl3 (planner/pddl/load.h).

#include <string>
#include <vector>

#include "planner/task.h"

namespace sextant::planner::pddl {

enum class Pddl3Kind {
  kGoal,            // (preference p φ) in :goal, (at end φ) in :constraints
  kAlways,
  kSometime,
  kAtMostOnce,
  kSometimeBefore,  // (sometime-before a b): a holds only once b has held before
  kSometimeAfter,   // (sometime-after a b): every state with a is followed by (or is) one with b
  kWithin,          // (within t a)
  kHoldDuring,      // (hold-during t1 t2 a)
  kHoldAfter,       // (hold-after t a)
};

// A ground literal. fact < 0: a fact that never changes (static, or never reachable), whose
// truth, sign applied, is `value`.
struct Pddl3Literal {
  FactId fact = -1;
  bool positive = true;
  bool value = false;
};

struct Pddl3Constraint {
  Pddl3Kind kind = Pddl3Kind::kGoal;
  std::vector<Pddl3Literal> a, b;  // conjunctions
  Time t1 = 0;                     // ticks: within, hold-during, hold-after
  Time t2 = 0;                     // ticks: hold-during
  std::string preference;          // empty: hard
  double weight = 0;               // a preference's weight in the metric (1 if it has none)
  std::string text;                // "(sometime (at r b))"
  std::string where;               // "problem.pddl:12:5"
  bool hard() const { return preference.empty(); }
};

struct Pddl3Spec {
  std::vector<Pddl3Constraint> constraints;
  bool empty() const { return constraints.empty(); }
};

}  // namespace sextant::planner::pddl

#endif  // SEXTANT_PLANNER_PDDL_PDDL3_SPEC_H_
