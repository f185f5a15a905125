#ifndef SEXTANT_PLANNER_POP_TOKEN_GROUPS_H_
#define SEXTANT_PLANNER_POP_TOKEN_GROUPS_H_

// Token groups: sets of facts of which at most one holds at any time and that change only by
// moving one token along transitions of known least durations, such as where a truck is
// ((at tr0 l0) ... (at tr0 l7): a drive's start takes the truck from its place, the drive's
// end puts it at the other; nothing else puts a truck anywhere).
//
// A group is a set of facts G, found by joining what an action's start takes away (an at-start
// condition it deletes) with what the action adds, and kept when it is a token:
// - at most one fact of G holds initially, and no timed literal adds one;
// - every action that adds a fact of G adds exactly one, and its start needs and deletes
//   exactly one fact of G (a transition from that fact to the added one).
// Then, in every plan, the facts of G that hold plus the transitions of G running number at
// most one: a transition's start swaps its fact for a running transition, its end the running
// transition for a fact (two happenings taking the same fact at one instant are a mutex), and
// nothing else adds. So once a fact u of G holds at time t, a later fact w of G holds no
// earlier than t + Distance(u, w): the least sum of durations of a chain of transitions from
// u to w (a transition adding at its end takes its shortest duration, one adding at its start
// no time). TimedReach (timed_reach.h) uses this where the relaxation lets a truck be in two
// places at once: it loads a package at one place and unloads it at another no sooner than the
// drive between them after the load.

#include <cstdint>
#include <vector>

#include "planner/pop/compiled_task.h"

namespace sextant::planner::pop {

class TokenGroups {
 public:
  // Groups whose distance tables would hold more than `max_entries` entries in all are left
  // out (largest first), as are groups of one fact.
  explicit TokenGroups(const CompiledTask* task, int64_t max_entries = int64_t{1} << 20);

  int32_t num_groups() const { return static_cast<int32_t>(size_.size()); }
  // The group fact `f` belongs to (-1: none) and its index within it.
  int32_t group_of(FactId f) const { return group_[f]; }
  int32_t value_of(FactId f) const { return value_[f]; }
  // The least time from fact `from` of a group holding to fact `to` of the same group holding
  // (0 when equal; kInfinity when no chain of transitions leads there).
  Time Distance(FactId from, FactId to) const {
    const int32_t g = group_[from];
    return dist_[offset_[g] + static_cast<int64_t>(value_[from]) * size_[g] + value_[to]];
  }

 private:
  std::vector<int32_t> group_, value_;  // per fact
  std::vector<int32_t> size_;           // per group
  std::vector<int64_t> offset_;         // per group: where its table starts in dist_
  std::vector<Time> dist_;
};

}  // namespace sextant::planner::pop

#endif  // SEXTANT_PLANNER_POP_TOKEN_GROUPS_H_
