#ifndef SEXTANT_PLANNER_POP_GOAL_ORDER_H_
#define SEXTANT_PLANNER_POP_GOAL_ORDER_H_

// Dead ends from the order in which permanent goals can be reached (issue 25 section 4, the
// floor-tile shape): a goal fact nothing ever deletes (a painted tile) stays true once reached,
// and some facts can never hold with it again (a robot standing on the tile, the tile clear:
// mutex.h). If every achiever of goal h still possible needs such a fact of goal g, h must be
// reached before g. The test: of the goals still to reach, some is reached last, with all the
// others already true, so one of its achievers must be blocked by none of them; take it out
// and repeat with the rest. If no goal can be taken out, no plan exists from the state (sound:
// a proof for every plan, whatever the order it reaches the goals in). Painting a tile of a
// column before the one above it leaves the column's gap unpaintable two or more tiles deep,
// where the relaxed plan (deletes ignored, so a painted tile is still walked on) sees nothing.
//
// An achiever is a snap adding the goal; what it needs in the state just before it: a start's
// at-start conditions, an end's at-end conditions, its item running and its over-all
// conditions. It is blocked by another goal one of those needs is mutex with (unless it adds
// that goal too), and gone for good once a fact nothing deletes holds that one of them is
// mutex with (a tile below painted: nobody will stand there again). A timed literal achiever
// is never blocked.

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
  // Whether no plan reaches the goals from the state `facts` (a bitset of CompiledTask facts;
  // a state the search reached from the task's initial state). Only when enabled().
  bool Trapped(const uint64_t* facts) const;

 private:
  struct Achiever {
    uint64_t blockers = 0;        // goal indices (goals_) that block it
    std::vector<FactId> killers;  // facts nothing deletes, any of which holding rules it out
  };
  std::vector<FactId> goals_;  // goal facts nothing deletes, at most 64
  std::vector<std::vector<Achiever>> achievers_;  // per goal
  bool enabled_ = false;
  mutable std::vector<uint64_t> live_;  // scratch of Trapped: blockers of live achievers
  mutable std::vector<int32_t> live_begin_;
};

}  // namespace sextant::planner::pop

#endif  // SEXTANT_PLANNER_POP_GOAL_ORDER_H_
