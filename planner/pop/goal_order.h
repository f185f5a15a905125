#ifndef SEXTANT_PLANNER_POP_GOAL_ORDER_H_
#define SEXTANT_PLANNER_POP_GOAL_ORDER_H_

// Dead ends from the order in which permanent goals can be reached (issue 25 section 4, the
// floor-tile shape). A fact nothing deletes (a painted tile) stays true once reached; it is
// "committed" from the moment it holds or an action runs whose end adds it (that action must
// end before the goals count, and the fact then holds for good): committed stays committed.
// Some facts can never hold again with a committed one (mutex.h: nobody stands on a tile
// being painted, nor on a painted one). Of the goals not yet committed, some is committed
// last, by a start (or a timed literal) whose conditions hold while all the others are
// committed already: so that goal has an achiever whose conditions are mutex with none of
// them; take it out and repeat with the rest. If no goal can be taken out, no plan exists
// from the state (sound: a proof for every plan, whatever the order it commits the goals in;
// a goal only gets easier to take out as others leave, so the order taken out does not
// matter). Painting a tile of a column before the one above it leaves the column's gap
// unpaintable once it is two tiles deep, where the relaxed plan (deletes ignored, so a painted
// tile is still walked on) sees nothing.
//
// An achiever of goal g: the start of an action whose start or end adds g (it needs its
// at-start conditions just before it, its over-all conditions and itself running just after),
// or a timed literal adding g (needs nothing). It is blocked by
// another goal a need of it is mutex with in every committed form (unless it commits that
// goal too), and gone for good once a fact nothing deletes is committed that a need of it is
// mutex with in every committed form (a tile below painted, or being painted).

#include <cstdint>
#include <vector>

#include "planner/pop/compiled_task.h"

namespace sextant::planner::pop {

class GoalOrder {
 public:
  explicit GoalOrder(const CompiledTask& task);

  // False when the test cannot prune anything on this task (fewer than two goals nothing
  // deletes, no mutex between an achiever and such a fact, or a task too large for mutex.h).
  bool enabled() const { return enabled_; }
  // Whether no plan reaches the goals from the state: `facts` (a bitset of CompiledTask
  // facts) and `running` (the actions and goal steps running, sorted runnable ids), a state
  // the search reached from the task's initial state. Only when enabled().
  bool Trapped(const uint64_t* facts, const std::vector<int32_t>& running) const;

 private:
  // Whether fact f (nothing deletes it) is committed in the state.
  bool Committed(FactId f, const uint64_t* facts, const std::vector<int32_t>& running) const;

  struct Achiever {
    uint64_t blockers = 0;        // goal indices (goals_) that block it
    std::vector<FactId> killers;  // lasting facts whose commitment rules it out
  };
  std::vector<FactId> goals_;  // goal facts nothing deletes, at most 64
  std::vector<std::vector<Achiever>> achievers_;  // per goal
  // Per fact nothing deletes: the runnable items whose end adds it.
  std::vector<std::vector<int32_t>> enders_;
  bool enabled_ = false;
  mutable std::vector<uint64_t> live_;  // scratch of Trapped: blockers of live achievers
  mutable std::vector<int32_t> live_begin_;
};

}  // namespace sextant::planner::pop

#endif  // SEXTANT_PLANNER_POP_GOAL_ORDER_H_
